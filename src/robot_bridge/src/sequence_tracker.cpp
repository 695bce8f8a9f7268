#include "robot_bridge/sequence_tracker.hpp"

namespace robot_bridge {

SequenceTracker::Verdict SequenceTracker::check(std::uint32_t sequence) {
  if (!started_) {
    started_ = true;
    last_ = sequence;
    return Verdict::kFresh;
  }
  const auto ahead = static_cast<std::int32_t>(sequence - last_);
  if (ahead > 0) {
    lost_ += static_cast<std::uint64_t>(ahead - 1);
    last_ = sequence;
    refused_in_row_ = 0;
    return Verdict::kFresh;
  }
  if (++refused_in_row_ >= resync_after_) {
    ++resyncs_;
    refused_in_row_ = 0;
    last_ = sequence;
    return Verdict::kFresh;
  }
  return ahead == 0 ? Verdict::kReplayed : Verdict::kOld;
}

}  // namespace robot_bridge
