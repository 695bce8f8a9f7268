#include "herding_control/fault_schedule.hpp"

#include <algorithm>

#include "herding_control/perception_model.hpp"

namespace herding_control {

FaultSchedule::FaultSchedule(const PerceptionConfig& base, std::vector<FaultWindow> windows,
                             std::uint64_t seed)
    : base_(base), windows_(std::move(windows)), seed_(seed) {
  std::stable_sort(
      windows_.begin(), windows_.end(),
      [](const FaultWindow& a, const FaultWindow& b) { return a.start_s < b.start_s; });
}

PerceptionConfig FaultSchedule::perception_at(double time_s) const {
  PerceptionConfig p = base_;
  for (const FaultWindow& w : windows_) {
    if (time_s < w.start_s || time_s >= w.end_s) continue;
    if (w.has_detection_range) p.detection_range_m = w.perception.detection_range_m;
    if (w.has_bearing_noise) p.bearing_noise_std_rad = w.perception.bearing_noise_std_rad;
    if (w.has_distance_noise) p.distance_noise_std_m = w.perception.distance_noise_std_m;
    if (w.has_dropout) p.dropout_probability = w.perception.dropout_probability;
  }
  return p;
}

double FaultSchedule::signal_drop_rate_at(double time_s) const {
  double rate = 0.0;
  for (const FaultWindow& w : windows_) {
    if (time_s >= w.start_s && time_s < w.end_s) rate = std::max(rate, w.signal_drop_rate);
  }
  return rate;
}

bool FaultSchedule::drop_signal(std::uint32_t sender, std::uint8_t level, std::uint64_t tick,
                                double time_s) const {
  const double rate = signal_drop_rate_at(time_s);
  if (rate <= 0.0) return false;
  if (rate >= 1.0) return true;
  const std::uint64_t h = mix_seed(seed_ ^ 0x5157A1ULL, sender, level, tick);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0) < rate;
}

}  // namespace herding_control
