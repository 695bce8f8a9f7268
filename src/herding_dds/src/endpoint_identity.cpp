#include "herding_dds/endpoint_identity.hpp"

#include <cstdio>

#include "herding_dds/error.hpp"

namespace herding_dds {
namespace {
std::string hex(const dds_guid_t& guid) {
  std::string out;
  char byte[3];
  for (unsigned char b : guid.v) {
    std::snprintf(byte, sizeof byte, "%02x", b);
    out += byte;
  }
  return out;
}
}  // namespace

std::string participant_guid(const Participant& participant) {
  dds_guid_t guid;
  check(dds_get_guid(participant.handle(), &guid), "dds_get_guid(participant)");
  return hex(guid);
}

std::optional<std::string> writer_participant_guid(dds_entity_t reader,
                                                   dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, writer);
  if (!e) return std::nullopt;
  std::string guid = hex(e->participant_key);
  dds_builtintopic_free_endpoint(e);
  return guid;
}

std::optional<std::vector<std::string>> writer_partitions(dds_entity_t reader,
                                                          dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, writer);
  if (!e) return std::nullopt;
  std::vector<std::string> names;
  uint32_t n = 0;
  char** ps = nullptr;
  if (e->qos && dds_qget_partition(e->qos, &n, &ps)) {
    for (uint32_t i = 0; i < n; ++i) {
      names.emplace_back(ps[i]);
      dds_free(ps[i]);
    }
    dds_free(ps);
  }
  dds_builtintopic_free_endpoint(e);
  if (names.empty()) names.emplace_back();  // no partition QoS: the default partition
  return names;
}

std::vector<dds_instance_handle_t> matched_writers(dds_entity_t reader) {
  // The call returns how many match, filling at most the room given; writers can match
  // between two calls, so ask again until all fit.
  std::vector<dds_instance_handle_t> handles(16);
  for (;;) {
    const dds_return_t n =
        check(dds_get_matched_publications(reader, handles.data(), handles.size()),
              "dds_get_matched_publications");
    if (static_cast<std::size_t>(n) <= handles.size()) {
      handles.resize(static_cast<std::size_t>(n));
      return handles;
    }
    handles.resize(static_cast<std::size_t>(n) + 16);
  }
}

bool matches_writer(dds_entity_t reader, dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, writer);
  if (!e) return false;
  dds_builtintopic_free_endpoint(e);
  return true;
}

std::vector<dds_instance_handle_t> matched_readers_of(dds_entity_t writer,
                                                      const std::string& guid) {
  std::vector<dds_instance_handle_t> readers(16);
  for (;;) {
    const dds_return_t n = dds_get_matched_subscriptions(writer, readers.data(), readers.size());
    check(n, "dds_get_matched_subscriptions");
    if (static_cast<std::size_t>(n) <= readers.size()) {
      readers.resize(static_cast<std::size_t>(n));
      break;
    }
    readers.resize(static_cast<std::size_t>(n));  // more matched than room: ask again
  }
  std::vector<dds_instance_handle_t> of_guid;
  for (dds_instance_handle_t r : readers) {
    dds_builtintopic_endpoint_t* e = dds_get_matched_subscription_data(writer, r);
    if (!e) continue;  // unmatched meanwhile
    if (hex(e->participant_key) == guid) of_guid.push_back(r);
    dds_builtintopic_free_endpoint(e);
  }
  return of_guid;
}

}  // namespace herding_dds
