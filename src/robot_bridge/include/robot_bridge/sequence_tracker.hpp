// Accepts a sender's sequence numbers only when they move forward (serial-number arithmetic,
// so the 32-bit counter may wrap). Replayed and older numbers are refused. A sender that
// restarts from a low number would be refused forever, so after `resync_after` consecutive
// refusals the tracker accepts the new numbering (counted as a resync).
#pragma once

#include <cstdint>

namespace robot_bridge {

class SequenceTracker {
 public:
  enum class Verdict { kFresh, kReplayed, kOld };

  explicit SequenceTracker(int resync_after = 50) : resync_after_(resync_after) {}

  Verdict check(std::uint32_t sequence);
  std::uint64_t resyncs() const { return resyncs_; }
  std::uint64_t lost() const { return lost_; }  // numbers skipped between fresh ones

 private:
  int resync_after_;
  bool started_ = false;
  std::uint32_t last_ = 0;
  int refused_in_row_ = 0;
  std::uint64_t resyncs_ = 0;
  std::uint64_t lost_ = 0;
};

}  // namespace robot_bridge
