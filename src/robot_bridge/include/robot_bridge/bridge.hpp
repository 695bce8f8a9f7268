// The bridge process's core: stands where ode_world stands on the bus (same topics and QoS),
// in real time. Fleet measurements become WorldState (and Clock, and a latched ArenaInfo);
// agents' VelocityCommands go through the SafetyFilter to the fleet's transports.
//
// Threads: a camera thread waits on the vision socket and publishes a WorldState for every
// fresh vision frame (so the latency it adds is one decode and one DDS write), at most
// bridge.world_state_max_rate_hz (a faster sender's frames are coalesced); a control thread
// waits on the DDS readers (commands, e-stop, ROS 2 poses) and on a rate_hz timer. Each fresh
// command triggers a radio frame at once; the timer refreshes radio frames (robot firmware
// stops without them), applies the watchdog and staleness, and publishes WorldState itself when
// the camera produced none for 1.5 periods (ROS 2-only fleets, or a dead camera).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "herding_live/listen_address.hpp"
#include "robot_bridge/fleet_config.hpp"
#include "robot_bridge/fleet_tracker.hpp"
#include "robot_bridge/safety_filter.hpp"
#include "robot_bridge/udp_fleet_link.hpp"

namespace robot_bridge {

struct BridgeOptions {
  std::optional<std::uint32_t> domain_id;  // default: ROS_DOMAIN_ID
  // Warnings and state changes; default: stderr.
  std::function<void(const std::string&)> log;
  // Non-empty: records bridge_topics() to this MCAP file from construction to stop(), written
  // as `record_path`.partial and renamed when stop() closes it.
  std::string record_path;
  // Set: serves the same topics live to Foxglove there (herding_live, docs/live_view.md).
  std::optional<herding_live::ListenAddress> live;
};

struct BridgeStats {
  std::uint64_t world_states = 0;
  // Camera frames folded into a later WorldState (world_state_max_rate_hz).
  std::uint64_t frames_coalesced = 0;
  std::uint64_t commands = 0;  // VelocityCommand samples received
  // Commands for a robot from a writer not of its identity (dog_<id>, sheep), dropped
  // (docs/reliability.md, "One identity per robot").
  std::uint64_t wrong_identity_commands = 0;
  std::uint64_t estop_messages = 0;
  std::uint64_t ros2_measurements = 0;
  std::uint64_t twists_sent = 0;
  LinkCounters link;  // zero when the fleet has no udp robots
  TrackerCounters tracker;
  SafetyCounters safety;
  bool estop_engaged = false;
  std::uint64_t recorded_messages = 0;  // with record_path
};

class Bridge {
 public:
  // Opens the UDP link (udp robots) and the DDS entities; throws on a bind or DDS error.
  explicit Bridge(const FleetConfig& config, BridgeOptions options = {});
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  void start();
  // Stops both threads after sending a last all-zero radio frame / Twists, then closes the
  // recording. Idempotent.
  void stop();

  BridgeStats stats() const;
  // Output of the safety filter after the last update (sorted by robot id).
  std::vector<SafeCommand> last_output() const;
  std::vector<TrackedRobot> tracked() const;
  std::uint16_t vision_port() const;  // the bound port (useful with port 0 in tests)
  // The live view's port (with options.live; 0 without).
  std::uint16_t live_port() const;
  double now_s() const;  // seconds since construction (the WorldState clock)
  // True once a thread stopped on an error (logged); the process should stop and exit non-zero.
  bool failed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robot_bridge
