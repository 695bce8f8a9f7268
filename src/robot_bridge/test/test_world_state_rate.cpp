// WorldStates per second as an agent receives them over DDS (issue 30): bridge.rate_hz when no
// camera drives the publication, the camera's rate (not the sum of both) when one does.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <thread>

#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_msgs/msgs.hpp"
#include "robot_bridge/bridge.hpp"
#include "robot_bridge/udp_socket.hpp"
#include "robot_bridge/wire_frames.hpp"

using namespace robot_bridge;
using SteadyClock = std::chrono::steady_clock;

namespace {

// Fixed ports in a gap between DDS domains' port ranges (see test_udp_fleet_link.cpp).
constexpr std::uint16_t kVisionPort = 10094;
constexpr std::uint16_t kRadioPort = 10095;

double stamp_s(const herding_msgs::WorldState& ws) {
  return static_cast<double>(ws.stamp.sec) + 1e-9 * static_cast<double>(ws.stamp.nanosec);
}

// Rates of WorldStates received over 1 s windows of the bridge's own stamps. The count of a
// window is the difference of the `tick`s (which count published states), so a sample the
// reader's history dropped on a loaded machine still counts.
struct MeasuredRate {
  double best_window_hz = 0.0;  // the fastest 1 s window: what the bridge does when it can
  double mean_hz = 0.0;         // over the whole measurement: bounds bursts
  int samples = 0;
};

// Receives WorldStates (waiting on their arrival) until a 1 s window reaches `target_hz` or
// `timeout_s` passes. A loaded machine delays ticks, which lowers a window's rate, never raises
// it: the best window of several is the bridge's own rate.
MeasuredRate measure_world_state_rate(double target_hz, double timeout_s) {
  static int measurements = 0;
  herding_dds::Participant participant;
  herding_dds::Reader<herding_msgs::WorldState> world(
      participant, herding_msgs::topics::kWorldState, herding_dds::QosProfile::kState);
  herding_dds::WaitSet arrived(participant);
  arrived.attach_reader(world.handle(), 1);
  EXPECT_TRUE(world.wait_for_writers(1, 10.0));
  struct Sample {
    std::uint64_t tick;
    double stamp_s;
  };
  std::deque<Sample> window;
  Sample first{0, 0.0};
  Sample last{0, 0.0};
  MeasuredRate rate;
  const auto deadline = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
  while (SteadyClock::now() < deadline && rate.best_window_hz < target_hz) {
    arrived.wait(0.1);
    world.take_valid([&](const herding_msgs::WorldState& ws) {
      last = {ws.tick, stamp_s(ws)};
      if (rate.samples++ == 0) first = last;
      window.push_back(last);
      while (window.size() > 1 && last.stamp_s - window[1].stamp_s >= 1.0) window.pop_front();
      const double span_s = last.stamp_s - window.front().stamp_s;
      if (span_s >= 1.0) {
        const double hz = static_cast<double>(last.tick - window.front().tick) / span_s;
        rate.best_window_hz = std::max(rate.best_window_hz, hz);
      }
    });
  }
  if (last.stamp_s > first.stamp_s) {
    rate.mean_hz = static_cast<double>(last.tick - first.tick) / (last.stamp_s - first.stamp_s);
  }
  // In the test's XML report: what was measured, passing or not.
  ::testing::Test::RecordProperty("best_window_hz_" + std::to_string(++measurements),
                                  std::to_string(rate.best_window_hz));
  ::testing::Test::RecordProperty("mean_hz_" + std::to_string(measurements),
                                  std::to_string(rate.mean_hz));
  return rate;
}

FleetConfig udp_fleet(double rate_hz) {
  FleetConfig config;
  config.robots.resize(2);
  config.robots[0].id = 1;
  config.robots[0].role = Role::kDog;
  config.robots[1].id = 2;
  config.safety.geofence = {-1.0, 1.0, -0.8, 0.8};
  config.udp.vision_bind = {"127.0.0.1", kVisionPort};
  config.udp.radio_target = {"127.0.0.1", kRadioPort};
  config.bridge.rate_hz = rate_hz;
  return config;
}

}  // namespace

// Tests that a fleet whose camera is silent gets a WorldState on every control tick,
// bridge.rate_hz of them per second (at 50 Hz it got 25: the loop waited 1.5 periods after its
// own last state), for two rates, so the count follows the setting.
TEST(WorldStateRate, SilentCameraPublishesAtRateHz) {
  for (const double rate_hz : {50.0, 20.0}) {
    Bridge bridge(udp_fleet(rate_hz));
    bridge.start();
    const MeasuredRate rate = measure_world_state_rate(0.9 * rate_hz, 15.0);
    bridge.stop();
    EXPECT_GE(rate.best_window_hz, 0.9 * rate_hz) << "rate_hz " << rate_hz;
    EXPECT_LE(rate.mean_hz, 1.1 * rate_hz) << "rate_hz " << rate_hz;
    EXPECT_GT(rate.samples, 0);
  }
}

// Tests that a ROS 2-only fleet (no camera at all, no odometry yet) also publishes at rate_hz.
TEST(WorldStateRate, Ros2OnlyFleetPublishesAtRateHz) {
  FleetConfig config;
  config.robots.resize(1);
  config.robots[0].id = 5;
  config.robots[0].transport = Transport::kRos2;
  config.robots[0].ros_namespace = "sheep5";
  config.safety.geofence = {-1.0, 1.0, -0.8, 0.8};
  config.bridge.rate_hz = 50.0;
  Bridge bridge(config);
  bridge.start();
  const MeasuredRate rate = measure_world_state_rate(45.0, 15.0);
  bridge.stop();
  EXPECT_GE(rate.best_window_hz, 45.0);
  EXPECT_LE(rate.mean_hz, 55.0);
}

// Tests that a live 50 Hz camera drives the publication alone: with rate_hz 50 too, the control
// loop adds no states of its own, so an agent gets about 50 per second, not 100.
TEST(WorldStateRate, LiveCameraIsNotDoubledByTheControlLoop) {
  Bridge bridge(udp_fleet(50.0));
  UdpSocket radio{Endpoint{"127.0.0.1", kRadioPort}};  // the radio frames' sink
  bridge.start();
  std::atomic<bool> stop{false};
  std::thread camera([&] {
    UdpSocket sender{Endpoint{"127.0.0.1", 0}};
    const Endpoint vision{"127.0.0.1", bridge.vision_port()};
    std::uint32_t n = 0;
    std::vector<std::uint8_t> bytes;
    while (!stop.load()) {
      VisionFrame f;
      f.sequence = f.frame_number = ++n;
      f.capture_time_ns = static_cast<std::uint64_t>(bridge.now_s() * 1e9);
      f.detections = {{1, 0.0f, 0.0f, 0.0f}, {2, 0.2f, 0.1f, 1.0f}};
      encode(f, &bytes);
      sender.send_to(vision, bytes.data(), bytes.size());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // paces the camera: 50 Hz
    }
  });
  // Runs the whole 4 s: the mean, not a window, is what doubling would raise.
  const MeasuredRate rate = measure_world_state_rate(1e9, 4.0);
  stop = true;
  camera.join();
  bridge.stop();
  EXPECT_GT(rate.samples, 0);
  EXPECT_GE(rate.best_window_hz, 30.0);  // the camera's frames do reach WorldState
  EXPECT_LE(rate.mean_hz, 65.0);
  EXPECT_GE(bridge.stats().world_states, 1u);
}
