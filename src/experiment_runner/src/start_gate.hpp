// The runner's side of a recorded episode's start (ode_world's clock.wait_for_start): START
// once the recorder has matched every writer of the episode's start and the world's control
// reader has matched our writer, again every kResendS until tick 0 arrives (the world's reader
// may match late too); then RECORDED once the recorder has tick 0's state and every starting
// dog's tick-0 signal, answering each copy of tick 0 after that, so the world steps past tick
// 0 only once the record has it (issue 28). One gate for the runner's own DDS episodes and for
// `experiment_runner record` beside processes started by hand. Both controls are written by
// poll() on the runner's one thread, never by a tap: the recorder delivers our own WorldControl
// to its reader under its tap lock, so a tap writing RECORDED while that thread wrote START
// deadlocked (issue 30, seen with --live).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <set>

#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/bus_recorder.hpp"

namespace experiment_runner {

class StartGate {
 public:
  static constexpr double kResendS = 0.1;
  // `control`: the runner's WorldControl writer (outlives the gate); `dogs_at_start`: the ids
  // of the dogs present at tick 0, each with a command and a signal writer (all sheep share
  // one process and its command writer); `wake`: wakes the thread that polls (from a tap).
  StartGate(herding_dds::Writer<herding_msgs::WorldControl>& control,
            std::set<std::uint32_t> dogs_at_start, std::function<void()> wake = {});

  // Whether `recorder` has matched, on its side, every writer of the episode's start (a
  // volatile reader that matches a writer late never gets what it wrote before: the first
  // ticks' states, commands and dog signals were missing from records), and the world's
  // control reader our writer.
  bool ready(const herding_recording::BusRecorder& recorder) const;
  // Sends START when due (ready, `may_start`, tick 0 not arrived yet, none sent in the last
  // kResendS) and RECORDED when a tap found it due. From one thread only, holding no lock a
  // tap may take.
  void poll(const herding_recording::BusRecorder& recorder, bool tick0_arrived,
            bool may_start = true);
  // Whether a RECORDED waits for poll() (the poller's wake-up condition).
  bool recorded_due() const { return recorded_due_.load(); }
  // Writes the RECORDED a tap found due, if any (poll() does it first).
  void write_recorded_if_due();
  // A WorldState of `tick`, and a dog's ImmuneSignal of `tick`, reached the recorder. From any
  // thread. RECORDED is due for each copy of tick 0 once every starting dog's tick-0 signal
  // is here too, and when the last of them completes a tick 0 already here: a signal that
  // missed the recorder (its reader matched the dog's writer a moment late, seen with reused
  // processes under load) comes again, as the dogs answer each republished tick 0 with their
  // signals again.
  void on_world_state(std::uint64_t tick);
  void on_signal(std::uint32_t sender, std::uint64_t tick);

 private:
  void mark_recorded_due();

  herding_dds::Writer<herding_msgs::WorldControl>& control_;
  const std::set<std::uint32_t> dogs_at_start_;
  const std::function<void()> wake_;
  std::optional<std::chrono::steady_clock::time_point> start_sent_at_;
  std::atomic<bool> recorded_due_{false};
  std::mutex mutex_;  // the taps' members below
  bool tick0_state_ = false;
  std::set<std::uint32_t> tick0_signals_;  // starting dogs whose tick-0 signal is here
};

}  // namespace experiment_runner
