#include "start_gate.hpp"

namespace experiment_runner {

namespace hm = herding_msgs;

StartGate::StartGate(herding_dds::Writer<hm::WorldControl>& control, std::size_t dogs_at_start)
    : control_(control), dogs_at_start_(dogs_at_start) {}

bool StartGate::ready(const herding_recording::BusRecorder& recorder) const {
  return recorder.matched_writers(hm::topics::kWorldState) >= 1 &&
         recorder.matched_writers(hm::topics::kVelocityCommand) >= dogs_at_start_ + 1 &&
         recorder.matched_writers(hm::topics::kImmuneSignal) >= dogs_at_start_ &&
         control_.matched_readers() >= 1;
}

void StartGate::poll(const herding_recording::BusRecorder& recorder, bool tick0_arrived) {
  const auto now = std::chrono::steady_clock::now();
  if (tick0_arrived ||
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
  hm::WorldControl recorded{};
  recorded.action = hm::control::kRecorded;
  control_.write(recorded);
}

}  // namespace experiment_runner
