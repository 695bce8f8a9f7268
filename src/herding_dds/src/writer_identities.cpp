#include "herding_dds/writer_identities.hpp"

#include <algorithm>
#include <utility>

namespace herding_dds {

std::string dog_identity(std::uint32_t dog_id) { return "dog_" + std::to_string(dog_id); }

std::vector<std::string> identity_partitions(const std::string& identity) { return {"", identity}; }

bool partitions_entitle(const std::vector<std::string>& partitions, const std::string& identity,
                        bool secured) {
  if (std::find(partitions.begin(), partitions.end(), identity) != partitions.end()) return true;
  if (secured) return false;
  return std::all_of(partitions.begin(), partitions.end(),
                     [](const std::string& p) { return p.empty(); });
}

WriterIdentities::WriterIdentities(Lookup lookup, bool secured)
    : lookup_(std::move(lookup)), secured_(secured) {}

const std::vector<std::string>* WriterIdentities::partitions_of(dds_instance_handle_t writer) {
  auto it = partitions_.find(writer);
  if (it == partitions_.end()) {
    std::optional<std::vector<std::string>> found = lookup_(writer);
    if (!found) return nullptr;
    it = partitions_.emplace(writer, std::move(*found)).first;
  }
  return &it->second;
}

bool WriterIdentities::speaks_for(dds_instance_handle_t writer, const std::string& identity) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<std::string>* partitions = partitions_of(writer);
  return partitions && partitions_entitle(*partitions, identity, secured_);
}

std::optional<std::string> WriterIdentities::identity_of(dds_instance_handle_t writer) {
  if (!secured_) return std::nullopt;
  std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<std::string>* partitions = partitions_of(writer);
  if (!partitions) return std::nullopt;
  for (const std::string& p : *partitions) {
    if (!p.empty()) return p;
  }
  return std::nullopt;
}

void WriterIdentities::remember(const std::vector<dds_instance_handle_t>& writers) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (dds_instance_handle_t w : writers) partitions_of(w);
}

}  // namespace herding_dds
