// Timed fault windows keyed by sim time: communication loss (incoming peer signals withheld
// with a drop rate) and changed sensor noise.
#pragma once

#include <cstdint>
#include <vector>

#include "herding_control/agent_config.hpp"

namespace herding_control {

class FaultSchedule {
 public:
  FaultSchedule(const PerceptionConfig& base, std::vector<FaultWindow> windows, std::uint64_t seed);

  // Base perception with the fields set by every window active at `time_s` (later-starting
  // windows win).
  PerceptionConfig perception_at(double time_s) const;
  // Highest drop rate of the windows active at `time_s` (0 outside every window).
  double signal_drop_rate_at(double time_s) const;
  // Whether the signal of (sender, level, tick) is withheld at `time_s`. Deterministic in its
  // arguments, so every repetition of a run drops the same signals.
  bool drop_signal(std::uint32_t sender, std::uint8_t level, std::uint64_t tick,
                   double time_s) const;

 private:
  PerceptionConfig base_;
  std::vector<FaultWindow> windows_;
  std::uint64_t seed_;
};

}  // namespace herding_control
