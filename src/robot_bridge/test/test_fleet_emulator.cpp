#include "robot_bridge/fleet_emulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "robot_bridge/udp_fleet_link.hpp"

using namespace robot_bridge;

namespace {
FleetConfig fleet(double latency_s = 0.0, double drop = 0.0) {
  FleetConfig c = parse_fleet_config(
      "robots:\n"
      "  - {id: 1, role: dog, transport: udp}\n"
      "  - {id: 2, role: sheep, transport: udp}\n"
      "emulator:\n"
      "  noise_xy_m: 0.0\n"
      "  noise_yaw_rad: 0.0\n"
      "  start_poses: {1: [-0.5, 0.0, 0.0], 2: [0.3, 0.3, 1.57]}\n",
      "test");
  c.emulator.latency_s = latency_s;
  c.emulator.drop_probability = drop;
  return c;
}
std::vector<std::uint8_t> radio(std::uint32_t seq, std::vector<WheelCommand> cmds,
                                std::uint8_t flags = 0) {
  RadioFrame f;
  f.sequence = seq;
  f.flags = flags;
  f.commands = std::move(cmds);
  std::vector<std::uint8_t> b;
  encode(f, &b);
  return b;
}
// Steps the emulator for duration_s, sending `bytes` before every step (with fresh sequence
// numbers starting at *seq).
void drive(FleetEmulator* e, double* t, double duration_s, std::uint32_t* seq,
           const std::vector<WheelCommand>& cmds) {
  const double end = *t + duration_s;
  while (*t < end) {
    const auto b = radio((*seq)++, cmds);
    e->on_radio(b.data(), b.size(), *t);
    e->step(*t);
    *t += e->control_period_s();
  }
}
double x_of(const FleetEmulator& e, std::uint32_t id) { return e.world().robot_state(id)->x_m; }
}  // namespace

// Tests that robots spawn at their start poses and drive forward on radio wheel commands.
TEST(FleetEmulator, ObeysRadioFrames) {
  FleetEmulator e(fleet(), ode_world::WorldConfig{});
  EXPECT_NEAR(x_of(e, 1), -0.5, 1e-3);
  double t = 0.0;
  std::uint32_t seq = 1;
  drive(&e, &t, 1.0, &seq, {to_wheels(1, 0.2, 0.0, 0.06)});
  EXPECT_GT(x_of(e, 1), -0.5 + 0.1);                      // moved forward (+x)
  EXPECT_NEAR(e.world().robot_state(2)->x_m, 0.3, 0.01);  // missing from the frame: stays
  EXPECT_EQ(e.counters().radio_frames, 50u);
}

// Tests that the firmware stops a robot after the radio goes silent for firmware_timeout_s.
TEST(FleetEmulator, FirmwareTimeoutStops) {
  FleetEmulator e(fleet(), ode_world::WorldConfig{});
  double t = 0.0;
  std::uint32_t seq = 1;
  drive(&e, &t, 0.5, &seq, {to_wheels(1, 0.2, 0.0, 0.06)});
  for (int i = 0; i < 25; ++i) {  // 0.5 s of silence
    e.step(t);
    t += e.control_period_s();
  }
  EXPECT_EQ(e.counters().firmware_timeouts, 2u);  // one per robot
  const double x = x_of(e, 1);
  for (int i = 0; i < 25; ++i) {
    e.step(t);
    t += e.control_period_s();
  }
  EXPECT_NEAR(x_of(e, 1), x, 0.005);
}

// Tests that the e-stop flag, corrupt and replayed radio frames never drive a robot.
TEST(FleetEmulator, IgnoresEStopCorruptAndReplayed) {
  FleetEmulator e(fleet(), ode_world::WorldConfig{});
  double t = 0.0;
  std::vector<std::uint8_t> good = radio(5, {to_wheels(1, 0.3, 0.0, 0.06)});
  std::vector<std::uint8_t> corrupt = good;
  corrupt[22] ^= 1;
  EXPECT_EQ(e.on_radio(corrupt.data(), corrupt.size(), t), DecodeError::kBadChecksum);
  EXPECT_EQ(e.on_radio(good.data(), 3, t), DecodeError::kTooShort);
  const auto estop = radio(6, {to_wheels(1, 0.3, 0.0, 0.06)}, RadioFrame::kFlagEStop);
  e.on_radio(estop.data(), estop.size(), t);
  e.on_radio(good.data(), good.size(), t);  // older than 6: refused
  for (int i = 0; i < 25; ++i) {
    e.step(t);
    t += e.control_period_s();
  }
  EXPECT_NEAR(x_of(e, 1), -0.5, 0.005);
  EXPECT_EQ(e.counters().radio_rejected, 3u);
}

// Tests that vision frames carry every robot's pose after the configured latency.
TEST(FleetEmulator, VisionFramesWithLatency) {
  FleetEmulator e(fleet(0.03), ode_world::WorldConfig{});
  e.step(0.0);
  std::vector<std::uint8_t> datagram;
  EXPECT_FALSE(e.pop_due(0.02, &datagram));
  ASSERT_TRUE(e.pop_due(0.03, &datagram));
  VisionFrame f;
  ASSERT_EQ(decode(datagram.data(), datagram.size(), &f), DecodeError::kNone);
  ASSERT_EQ(f.detections.size(), 2u);
  EXPECT_EQ(f.frame_number, 1u);
  EXPECT_NEAR(f.detections[1].x_m, 0.3, 0.01);
  EXPECT_NEAR(f.detections[1].yaw_rad, 1.57, 0.01);
}

// Tests that detection drops and noise follow the configuration.
TEST(FleetEmulator, DropsAndNoise) {
  FleetConfig c = fleet(0.0, 1.0);
  FleetEmulator dropping(c, ode_world::WorldConfig{});
  dropping.step(0.0);
  std::vector<std::uint8_t> d;
  ASSERT_TRUE(dropping.pop_due(0.0, &d));
  VisionFrame f;
  ASSERT_EQ(decode(d.data(), d.size(), &f), DecodeError::kNone);
  EXPECT_TRUE(f.detections.empty());
  EXPECT_EQ(dropping.counters().detections_dropped, 2u);

  c = fleet();
  c.emulator.noise_xy_m = 0.01;
  FleetEmulator noisy(c, ode_world::WorldConfig{});
  double sum2 = 0.0;
  int n = 0;
  for (int i = 0; i < 50; ++i) {
    noisy.step(i * 0.02);
    ASSERT_TRUE(noisy.pop_due(i * 0.02, &d));
    ASSERT_EQ(decode(d.data(), d.size(), &f), DecodeError::kNone);
    const double err = f.detections[1].x_m - noisy.world().robot_state(2)->x_m;
    sum2 += err * err;
    ++n;
  }
  const double sd = std::sqrt(sum2 / n);
  EXPECT_GT(sd, 0.005);
  EXPECT_LT(sd, 0.02);
}
