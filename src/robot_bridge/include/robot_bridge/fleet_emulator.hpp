// A fleet emulator for tests and demonstrations: the ODE world (ode_world) speaking transport
// (b). It behaves like the overhead camera and the robots' firmware: every control period it
// steps the world and captures one vision frame of the simulated poses, with Gaussian noise,
// per-detection and whole-frame drops and a fixed latency; it obeys radio frames like small
// robot firmware does (a robot missing from a radio frame stops, every robot stops
// firmware_timeout_s after the last radio frame, the e-stop flag stops all, replayed or corrupt
// frames are ignored).
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <vector>

#include "ode_world/world.hpp"
#include "robot_bridge/fleet_config.hpp"
#include "robot_bridge/sequence_tracker.hpp"
#include "robot_bridge/wire_frames.hpp"

namespace robot_bridge {

struct EmulatorCounters {
  std::uint64_t radio_frames = 0;       // accepted
  std::uint64_t radio_rejected = 0;     // malformed, bad checksum, replayed or old
  std::uint64_t radio_unknown_id = 0;   // commands for robots not in the world
  std::uint64_t firmware_timeouts = 0;  // robot stopped because the radio went silent
  std::uint64_t vision_frames = 0;      // sent
  std::uint64_t frames_dropped = 0;
  std::uint64_t detections_dropped = 0;
  std::uint64_t steps = 0;
};

class FleetEmulator {
 public:
  // Spawns every robot of the fleet (udp and ros2 alike, all driven by radio here) at its
  // start pose. Throws ode_world errors for a bad world configuration or pose.
  FleetEmulator(const FleetConfig& fleet, const ode_world::WorldConfig& world);
  ~FleetEmulator();

  // Firmware side: one received radio datagram at now_s (emulator clock, s).
  DecodeError on_radio(const std::uint8_t* data, std::size_t size, double now_s);
  // Applies the firmware rules, steps the world one control period, captures one vision frame
  // (released latency_s after now_s unless dropped).
  void step(double now_s);
  // The next vision datagram due at now_s, if any.
  bool pop_due(double now_s, std::vector<std::uint8_t>* datagram);
  double next_due_s() const;  // +inf when none queued

  // Runs in real time on the fleet's UDP endpoints (binds udp.radio_target, sends to
  // udp.vision_bind) until `stop` is set or duration_s passed (<= 0: no limit).
  void run(const std::atomic<bool>& stop, double duration_s);

  const ode_world::World& world() const { return *world_; }
  const EmulatorCounters& counters() const { return counters_; }
  double control_period_s() const { return world_->control_period_s(); }

 private:
  struct Firmware {
    std::uint32_t id;
    double wheel_separation_m;
    double linear_mps = 0.0;
    double angular_radps = 0.0;
    double last_radio_s = -1e9;
    bool timed_out = true;
  };
  Firmware* find(std::uint32_t id);

  FleetConfig fleet_;
  std::unique_ptr<ode_world::World> world_;
  std::vector<Firmware> firmware_;
  SequenceTracker radio_sequence_;
  RadioFrame radio_;
  std::mt19937_64 rng_;
  std::uint32_t frame_number_ = 0;
  std::uint32_t vision_sequence_ = 0;
  std::deque<std::pair<double, std::vector<std::uint8_t>>> queue_;
  EmulatorCounters counters_;
};

}  // namespace robot_bridge
