// Who wrote a sample: the participant behind a matched writer, as a printable GUID. Lets a
// reader accept a topic only from the participant it expects (the runner's WorldControl, the
// world's events) on a bus without DDS Security, where any participant may write any topic.
#pragma once

#include <dds/dds.h>

#include <optional>
#include <string>
#include <vector>

#include "herding_dds/participant.hpp"

namespace herding_dds {

// "0102...0f10" (32 hex digits) of a participant of this process.
std::string participant_guid(const Participant& participant);
// The GUID of the participant of `writer` (a sample's publication_handle) as matched by
// `reader`; nullopt when that writer is not matched (any more).
std::optional<std::string> writer_participant_guid(dds_entity_t reader,
                                                   dds_instance_handle_t writer);
// The partitions of `writer` as matched by `reader` ({""} for the default partition);
// nullopt when that writer is not matched (any more). writer_identities.hpp says what for.
std::optional<std::vector<std::string>> writer_partitions(dds_entity_t reader,
                                                          dds_instance_handle_t writer);
// The writers `reader` matches now (their instance handles, as in a sample's
// publication_handle).
std::vector<dds_instance_handle_t> matched_writers(dds_entity_t reader);
// Whether `reader` still matches `writer` (a writer that went away is no longer matched).
bool matches_writer(dds_entity_t reader, dds_instance_handle_t writer);
// The readers of participant `guid` (participant_guid's form) that `writer` has matched.
// Matching is per side: a reader that has matched a writer does not mean the writer has
// matched the reader, and a writer sends only to the readers it has matched.
std::vector<dds_instance_handle_t> matched_readers_of(dds_entity_t writer, const std::string& guid);

}  // namespace herding_dds
