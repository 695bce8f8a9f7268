#include "start_gate.hpp"

#include <utility>

namespace experiment_runner {

namespace hm = herding_msgs;

StartGate::StartGate(herding_dds::Writer<hm::WorldControl>& control,
                     std::set<std::uint32_t> dogs_at_start, std::function<void()> wake)
    : control_(control), dogs_at_start_(std::move(dogs_at_start)), wake_(std::move(wake)) {}

bool StartGate::ready(const herding_recording::BusRecorder& recorder) const {
  const std::size_t dogs = dogs_at_start_.size();
  return recorder.matched_writers(hm::topics::kWorldState) >= 1 &&
         recorder.matched_writers(hm::topics::kVelocityCommand) >= dogs + 1 &&
         recorder.matched_writers(hm::topics::kImmuneSignal) >= dogs &&
         control_.matched_readers() >= 1;
}

void StartGate::poll(const herding_recording::BusRecorder& recorder, bool tick0_arrived,
                     bool may_start) {
  write_recorded_if_due();
  const auto now = std::chrono::steady_clock::now();
  if (tick0_arrived || !may_start ||
      (start_sent_at_ &&
       std::chrono::duration<double>(now - *start_sent_at_).count() <= kResendS) ||
      !ready(recorder)) {
    return;
  }
  hm::WorldControl start{};
  start.action = hm::control::kStart;
  control_.write(start);
  start_sent_at_ = now;
}

void StartGate::on_world_state(std::uint64_t tick) {
  if (tick != 0) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    tick0_state_ = true;
    if (tick0_signals_.size() < dogs_at_start_.size()) return;
  }
  mark_recorded_due();
}

void StartGate::on_signal(std::uint32_t sender, std::uint64_t tick) {
  if (tick != 0 || dogs_at_start_.count(sender) == 0) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!tick0_signals_.insert(sender).second) return;
    if (!tick0_state_ || tick0_signals_.size() < dogs_at_start_.size()) return;
  }
  mark_recorded_due();
}

void StartGate::write_recorded_if_due() {
  if (!recorded_due_.exchange(false)) return;
  hm::WorldControl recorded{};
  recorded.action = hm::control::kRecorded;
  control_.write(recorded);
}

void StartGate::mark_recorded_due() {
  recorded_due_ = true;
  if (wake_) wake_();
}

}  // namespace experiment_runner
