#include "hand_run_recorder.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "herding_dds/participant.hpp"
#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/bus_recorder.hpp"
#include "start_gate.hpp"

namespace experiment_runner {

HandRunRecording record_hand_run(const std::string& mcap_path,
                                 std::optional<std::set<std::uint32_t>> dogs_at_start,
                                 const std::function<bool()>& interrupted,
                                 const std::function<void(const std::string&)>& log) {
  std::mutex mutex;
  std::condition_variable wake;
  bool world_ended = false;              // guarded by mutex
  herding_dds::Participant participant;  // the environment's domain and identity
  herding_dds::Writer<herding_msgs::WorldControl> control{
      participant, herding_msgs::topics::kWorldControl, herding_dds::QosProfile::kEvents};
  std::optional<StartGate> gate;  // outlives the recorder, whose tap answers tick 0
  if (dogs_at_start) gate.emplace(control, *dogs_at_start, [&] { wake.notify_all(); });
  std::atomic<bool> got_state{false};
  herding_recording::RecorderTaps taps;
  taps.on_world_state = [&](const herding_msgs::WorldState& w, dds_instance_handle_t) {
    if (gate) gate->on_world_state(w.tick);
    if (!got_state.exchange(true)) wake.notify_all();
  };
  taps.on_immune_signal = [&](const herding_msgs::ImmuneSignal& sig, dds_instance_handle_t) {
    if (gate) gate->on_signal(sig.sender, sig.tick);
  };
  // The world's own ENDED (robot 0): ode_world at its max_ticks. A runner's ENDED is the same.
  taps.on_episode_event = [&](const herding_msgs::EpisodeEvent& e, dds_instance_handle_t) {
    if (e.kind != herding_msgs::event::kEnded) return;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      world_ended = true;
    }
    wake.notify_all();
  };
  herding_recording::BusRecorder recorder(
      participant, mcap_path, herding_recording::herding_topics(taps),
      herding_recording::BusRecorderOptions{"experiment_runner"});
  log("recording every herding topic to " + mcap_path + " on domain " +
      std::to_string(participant.domain_id()) +
      " until the world ends (Ctrl-C stops it too); start the world and the agents now");
  bool saw_world = false;
  bool ended = false;
  // Woken by ENDED; otherwise twice a second, to flush (a killed recorder keeps what it wrote)
  // and to notice a world that left without ENDED (killed, or robot_bridge stopped). Until
  // the first state a gated start is polled every few ms: START goes out as soon as it can.
  constexpr auto kFlushPeriod = std::chrono::milliseconds(500);
  constexpr auto kStartPollPeriod = std::chrono::milliseconds(2);
  auto last_flush = std::chrono::steady_clock::now();
  while (!ended && !interrupted()) {
    const bool starting = gate && !got_state.load();
    {
      std::unique_lock<std::mutex> lock(mutex);
      wake.wait_for(lock, starting ? kStartPollPeriod : kFlushPeriod, [&] {
        return world_ended || (starting && got_state.load()) || (gate && gate->recorded_due());
      });
      ended = world_ended;
    }
    if (gate) gate->poll(recorder, got_state.load());
    if (starting && std::chrono::steady_clock::now() - last_flush < kFlushPeriod) continue;
    last_flush = std::chrono::steady_clock::now();
    recorder.flush();
    const bool world_there = recorder.matched_writers(herding_msgs::topics::kWorldState) > 0;
    if (saw_world && !world_there) ended = true;
    saw_world = saw_world || world_there;
  }
  // The last samples in flight (the final state, the agents' last answers) reach us first.
  recorder.drain();
  recorder.stop();
  HandRunRecording result{recorder.stats().messages, ended};
  log(std::string(ended ? "the world ended" : "interrupted") + ": recorded " +
      std::to_string(result.messages) + " messages to " + mcap_path);
  return result;
}

}  // namespace experiment_runner
