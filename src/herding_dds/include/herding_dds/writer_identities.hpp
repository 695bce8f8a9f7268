// One identity per robot (docs/reliability.md, "One identity per robot"). DDS Security grants
// permissions per topic and partition, not per sample, so every writer of VelocityCommand and
// ImmuneSignal publishes in the partition named after the identity it presents ("dog_3",
// "sheep"), which only that identity's permissions allow, and a reader accepts a sample for a
// robot only from a writer in the partition of the robot's identity. Cyclone's access control
// checks a writer's partitions where it is created and again where a remote one is matched,
// so a leaked dog_2 key can publish as dog_2 only. Writers are in the default partition ""
// too, for readers that use none (the recorder, a ROS 2 node): on a secured bus that alone
// entitles a writer to nothing; on an unsecured one it is all a ROS 2 node has.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace herding_dds {

inline constexpr const char* kSheepIdentity = "sheep";
// "dog_<id>": the identity (and partition) of dog `dog_id`.
std::string dog_identity(std::uint32_t dog_id);
// The partitions a writer presenting `identity` publishes in: "" and `identity`.
std::vector<std::string> identity_partitions(const std::string& identity);
// Whether a writer in `partitions` may speak for `identity`: it publishes in that identity's
// partition, or (unsecured bus only) in no partition but the default one.
bool partitions_entitle(const std::vector<std::string>& partitions, const std::string& identity,
                        bool secured);

// Which identity each writer of one reader speaks for, looked up once per writer.
class WriterIdentities {
 public:
  // The partitions of a matched writer (writer_partitions(reader, writer)); nullopt when it
  // is not matched (any more).
  using Lookup = std::function<std::optional<std::vector<std::string>>(dds_instance_handle_t)>;
  WriterIdentities(Lookup lookup, bool secured);
  // Whether `writer` (a sample's publication_handle) may speak for `identity`. A writer that is
  // no longer matched may not. Any thread.
  bool speaks_for(dds_instance_handle_t writer, const std::string& identity);
  // Looks up the writers not yet known while they are matched. Call it when the reader
  // matches a writer (on_subscription_matched, with matched_writers(reader)): a sample taken
  // after its writer left, as from a writer that writes and exits, is then still judged by
  // who wrote it, not refused for a lookup that came too late. Any thread.
  void remember(const std::vector<dds_instance_handle_t>& writers);
  // The identity `writer` presents: its partition other than "" (secured bus only; nullopt on
  // an unsecured one, where a partition proves nothing, or for a writer not matched).
  std::optional<std::string> identity_of(dds_instance_handle_t writer);

 private:
  // The cached partitions of `writer`, looked up on first use; nullptr when it is not matched
  // (and not yet known). Caller holds mutex_.
  const std::vector<std::string>* partitions_of(dds_instance_handle_t writer);

  Lookup lookup_;
  bool secured_;
  std::mutex mutex_;
  // Instance handles are never reused within a process: an entry stays true for its writer.
  std::map<dds_instance_handle_t, std::vector<std::string>> partitions_;
};

}  // namespace herding_dds
