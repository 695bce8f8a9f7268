#include "ode_world/world.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "herding_testing/child_process.hpp"

namespace ode_world {
namespace {

const std::string kSource = ODE_WORLD_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

WorldConfig config_at(double rate_hz, RobotDynamics dynamics = RobotDynamics::kWheeled) {
  WorldConfig c;
  c.physics.rate_hz = rate_hz;
  c.physics.robot_dynamics = dynamics;
  return c;
}

WorldConfig planar() { return config_at(1000.0, RobotDynamics::kPlanar); }

double unwrap(double prev, double now) {
  double d = now - prev;
  while (d > kPi) d -= 2 * kPi;
  while (d < -kPi) d += 2 * kPi;
  return d;
}

// Runs seconds of control ticks, sending (linear, angular) to robot id every tick.
void drive(World& w, std::uint32_t id, double linear, double angular, double seconds) {
  const int ticks = static_cast<int>(std::lround(seconds / w.control_period_s()));
  for (int i = 0; i < ticks; ++i) {
    ASSERT_TRUE(applied(w.set_command(id, linear, angular)));
    w.step_control_period();
  }
}

// Driving tests run at the default 1 kHz and at the 250 Hz used for the benchmark targets,
// with wheeled and with planar robots.
class Driving : public testing::TestWithParam<std::tuple<double, RobotDynamics>> {
 protected:
  WorldConfig config() const { return config_at(std::get<0>(GetParam()), std::get<1>(GetParam())); }
};

// Tests that equal wheel speeds drive straight at the commanded speed within 2 %.
TEST_P(Driving, StraightAtCommandedSpeed) {
  World w(config());
  w.spawn(1, Role::kDog, -0.8, 0.0, 0.0);
  drive(w, 1, 0.3, 0.0, 0.5);  // accelerate
  const RobotState a = *w.robot_state(1);
  drive(w, 1, 0.3, 0.0, 2.0);
  const RobotState b = *w.robot_state(1);
  EXPECT_NEAR((b.x_m - a.x_m) / 2.0, 0.3, 0.3 * 0.02);
  EXPECT_NEAR(b.linear_mps, 0.3, 0.3 * 0.02);
  EXPECT_NEAR(b.y_m, 0.0, 0.005);
  EXPECT_NEAR(b.yaw_rad, 0.0, 0.01);
}

// Tests that opposite wheel speeds turn in place at the rate the geometry predicts (5 %).
TEST_P(Driving, TurnInPlaceAtPredictedRate) {
  World w(config());
  w.spawn(1, Role::kDog, 0.0, 0.0, 0.0);
  drive(w, 1, 0.0, 4.0, 0.5);
  double yaw = w.robot_state(1)->yaw_rad;
  double turned = 0.0;
  for (int i = 0; i < 50; ++i) {  // 1 s at 50 Hz
    drive(w, 1, 0.0, 4.0, w.control_period_s());
    const double now = w.robot_state(1)->yaw_rad;
    turned += unwrap(yaw, now);
    yaw = now;
  }
  EXPECT_NEAR(turned, 4.0, 4.0 * 0.05);
  EXPECT_NEAR(w.robot_state(1)->angular_radps, 4.0, 4.0 * 0.05);
  EXPECT_NEAR(std::hypot(w.robot_state(1)->x_m, w.robot_state(1)->y_m), 0.0, 0.01);
}

// Tests that a robot driven at full speed into a wall or a corner never passes it.
TEST_P(Driving, NeverPassesWall) {
  World w(config());
  const double half = 0.0375;
  w.spawn(1, Role::kDog, 0.7, 0.0, 0.0);
  w.spawn(2, Role::kDog, 0.0, -0.6, -kPi / 2);
  w.spawn(3, Role::kDog, -0.8, 0.6, 3 * kPi / 4);  // into the corner triangle
  const double vmax = w.model().max_linear_mps();
  for (int i = 0; i < 150; ++i) {
    for (std::uint32_t id : {1u, 2u, 3u}) w.set_command(id, vmax, 0.0);
    w.step_control_period();
    for (const RobotState& s : w.robot_states()) {
      // The chassis corner reaches half * sqrt(2) from the centre.
      ASSERT_TRUE(w.arena().inside(s.x_m, s.y_m, half - 0.005))
          << "robot " << s.id << " at " << s.x_m << ", " << s.y_m << " tick " << i;
    }
  }
  EXPECT_GT(w.robot_state(1)->x_m, 1.1 - 2 * half);  // it did reach the wall
}

INSTANTIATE_TEST_SUITE_P(RatesAndDynamics, Driving,
                         testing::Combine(testing::Values(1000.0, 250.0),
                                          testing::Values(RobotDynamics::kWheeled,
                                                          RobotDynamics::kPlanar)));

// Tests that the bodies ODE simulates carry the URDF's masses and inertia.
TEST(World, MassAndInertiaFromUrdf) {
  World w(WorldConfig{});
  w.spawn(5, Role::kSheep, 0.0, 0.0, 0.3);
  const MassReport m = w.mass_report(5);
  EXPECT_EQ(m.body_count, 3u);
  EXPECT_EQ(m.joint_count, 2u);
  EXPECT_NEAR(m.total_mass_kg, 0.5, 1e-12);
  EXPECT_NEAR(m.root_mass_kg, 0.44, 1e-12);
  const auto& expected = w.model().bodies()[0].inertia_kgm2;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(m.root_inertia_kgm2[i], expected[i], 1e-15) << i;
}

// Tests that a planar robot is one body on one joint carrying the URDF's total mass, with the
// yaw inertia of all links about their common centre of mass (parallel axes).
TEST(World, PlanarRobotIsOneBodyWithTheWholeMass) {
  World w(planar());
  w.spawn(5, Role::kSheep, 0.0, 0.0, 0.3);
  const MassReport m = w.mass_report(5);
  EXPECT_EQ(m.body_count, 1u);
  EXPECT_EQ(m.joint_count, 1u);
  EXPECT_NEAR(m.total_mass_kg, w.model().total_mass_kg(), 1e-12);
  // Each link's own yaw moment plus its mass times its squared distance from the axis: more
  // than the chassis alone, less than every link at the footprint's edge.
  const double chassis_izz = w.model().bodies()[0].inertia_kgm2[2];
  const double r = w.model().footprint_radius_m();
  EXPECT_GT(m.root_inertia_kgm2[2], chassis_izz);
  EXPECT_LT(m.root_inertia_kgm2[2], chassis_izz + m.total_mass_kg * r * r);
}

// Tests that a planar robot stays on the floor plane, level and where spawned, reports the
// same root-link pose as a wheeled one, and keeps its heading while driving straight for 10 s.
TEST(World, PlanarRobotStaysLevelWhereSpawned) {
  World wheeled(WorldConfig{});
  World flat(planar());
  for (World* w : {&wheeled, &flat}) w->spawn(1, Role::kDog, 0.1, -0.2, 0.7);
  drive(wheeled, 1, 0.0, 0.0, 0.2);
  drive(flat, 1, 0.0, 0.0, 0.2);
  const RobotState a = *wheeled.robot_state(1);
  const RobotState b = *flat.robot_state(1);
  EXPECT_NEAR(a.x_m, b.x_m, 1e-3);
  EXPECT_NEAR(a.y_m, b.y_m, 1e-3);
  EXPECT_NEAR(a.yaw_rad, b.yaw_rad, 1e-3);
  flat.spawn(2, Role::kDog, -0.9, -0.6, 0.0);
  for (int i = 0; i < 500; ++i) {  // back and forth along y = -0.6 for 10 s
    const double v = (i / 100) % 2 == 0 ? 0.15 : -0.15;
    ASSERT_TRUE(applied(flat.set_command(2, v, 0.0)));
    flat.step_control_period();
  }
  const RobotState c = *flat.robot_state(2);
  EXPECT_NEAR(c.y_m, -0.6, 1e-3);
  EXPECT_NEAR(c.yaw_rad, 0.0, 1e-3);
}

// Tests that robots rest on the floor where spawned, REP-103: forward along yaw, CCW positive.
TEST(World, Rep103Frames) {
  World w(WorldConfig{});
  w.spawn(1, Role::kDog, 0.2, -0.1, kPi / 2);
  drive(w, 1, 0.0, 0.0, 0.2);
  RobotState s = *w.robot_state(1);
  EXPECT_NEAR(s.x_m, 0.2, 1e-3);
  EXPECT_NEAR(s.y_m, -0.1, 1e-3);
  EXPECT_NEAR(s.yaw_rad, kPi / 2, 1e-3);
  drive(w, 1, 0.2, 0.0, 1.0);
  s = *w.robot_state(1);
  EXPECT_GT(s.y_m, 0.0);  // forward is +y at yaw = pi/2
  EXPECT_NEAR(s.x_m, 0.2, 0.01);
  drive(w, 1, 0.0, 1.0, 0.5);
  EXPECT_GT(w.robot_state(1)->yaw_rad, kPi / 2 + 0.2);  // CCW
}

std::vector<RobotState> run_scenario(std::uint64_t seed, Solver solver = Solver::kExact) {
  WorldConfig c;
  c.physics.seed = seed;
  c.physics.solver = solver;
  c.arena.obstacles.push_back({{0.3, 0.4, 0.05}, 0.05});
  World w(c);
  for (std::uint32_t i = 0; i < 6; ++i) {
    w.spawn(i, i < 2 ? Role::kDog : Role::kSheep, -0.5 + 0.2 * i, 0.05 * (i % 2), 0.5 * i);
  }
  std::vector<RobotState> trace;
  for (int t = 0; t < 200; ++t) {
    for (std::uint32_t i = 0; i < 6; ++i) {
      w.set_command(i, 0.5 * std::sin(0.05 * t + i), 3.0 * std::cos(0.03 * t * (i + 1)));
    }
    if (t == 60) w.despawn(4);
    if (t == 90) w.spawn(9, Role::kSheep, 0.0, 0.5, 1.0);
    if (t == 120) w.set_failed(2);
    w.step_control_period();
    for (const RobotState& s : w.robot_states()) trace.push_back(s);
  }
  return trace;
}

// A double's bit pattern: bit identity, where == would call -0 and +0 equal and NaN unequal.
std::uint64_t bits(double v) {
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

bool bit_identical(const RobotState& a, const RobotState& b) {
  return a.id == b.id && a.drive == b.drive && bits(a.x_m) == bits(b.x_m) &&
         bits(a.y_m) == bits(b.y_m) && bits(a.yaw_rad) == bits(b.yaw_rad) &&
         bits(a.linear_mps) == bits(b.linear_mps) && bits(a.angular_radps) == bits(b.angular_radps);
}

// Tests that the same seed and commands give bit-identical trajectories, collisions,
// spawns and despawns included, even with another world stepped in between.
TEST(World, DeterministicForSameSeed) {
  for (Solver solver : {Solver::kExact, Solver::kQuick}) {
    const auto a = run_scenario(42, solver);
    WorldConfig other;
    other.physics.solver = Solver::kQuick;
    World noise(other);  // steps ODE (and its global RNG) between the two runs
    noise.spawn(1, Role::kDog, 0, 0, 0);
    drive(noise, 1, 0.3, 1.0, 1.0);
    const auto b = run_scenario(42, solver);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(bit_identical(a[i], b[i]))
          << "solver " << static_cast<int>(solver) << " sample " << i << " robot " << a[i].id;
    }
  }
}

std::uint64_t trace_hash(const std::vector<RobotState>& trace) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the raw bytes
  auto mix = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<const unsigned char*>(p)[i];
      h *= 1099511628211ull;
    }
  };
  for (const RobotState& s : trace) {
    const double d[] = {s.x_m, s.y_m, s.yaw_rad, s.linear_mps, s.angular_radps};
    mix(&s.id, sizeof s.id);
    mix(d, sizeof d);
  }
  return h;
}

// Tests that trajectories are bit-identical across processes, whose heap addresses differ
// (address-space randomisation plus a pid-sized allocation in the child).
TEST(World, DeterministicAcrossProcesses) {
  if (const char* out = std::getenv("ODE_WORLD_HASH_OUT")) {
    std::unique_ptr<char[]> shift(new char[1000 + 37 * (getpid() % 1000)]);
    std::ofstream(out) << trace_hash(run_scenario(42)) << '\n';
    return;
  }
  char self[4096] = {};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof self - 1), 0);
  const std::uint64_t here = trace_hash(run_scenario(42));
  for (int i = 0; i < 2; ++i) {
    const std::string file = testing::TempDir() + "ode_world_hash_" + std::to_string(i);
    herding_testing::ChildProcess::Options options;
    options.env = {{"ODE_WORLD_HASH_OUT", file}};
    std::string output;
    ASSERT_EQ(herding_testing::run({self, "--gtest_filter=World.DeterministicAcrossProcesses"},
                                   60.0, &output, options),
              0)
        << output;
    std::uint64_t there = 0;
    std::ifstream(file) >> there;
    EXPECT_EQ(there, here) << "process " << i;
  }
}

// Tests that worlds stepped concurrently in two threads (both solvers) give the same
// trajectories as one world stepped alone, as experiment runners running episodes in parallel
// need.
TEST(World, ParallelWorldsInThreadsAreDeterministic) {
  for (Solver solver : {Solver::kExact, Solver::kQuick}) {
    const std::uint64_t alone = trace_hash(run_scenario(42, solver));
    std::uint64_t a = 0;
    std::uint64_t b = 0;
    std::thread ta([&] { a = trace_hash(run_scenario(42, solver)); });
    std::thread tb([&] { b = trace_hash(run_scenario(42, solver)); });
    ta.join();
    tb.join();
    EXPECT_EQ(a, alone) << static_cast<int>(solver);
    EXPECT_EQ(b, alone) << static_cast<int>(solver);
  }
}

// Tests that a pile of robots pushing into each other stays cheap and sane: with the exact
// solver alone 16 piled robots cost ~60 ms a physics step (minutes for this test); islands of
// more than two robots are handed to QuickStep.
TEST(World, PileOfRobotsStaysCheap) {
  WorldConfig c;
  c.physics.rate_hz = 200;
  World w(c);
  const int n = 16;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    w.spawn(i, Role::kSheep, 0.3 * std::cos(a), 0.3 * std::sin(a), a + kPi);
  }
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 150; ++k) {  // 3 s: they meet after about 0.8 s
    for (int i = 0; i < n; ++i) w.set_command(i, 0.3, 0.0);
    w.step_control_period();
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(wall_s, 10.0);
  const auto states = w.robot_states();
  int in_pile = 0;
  for (const RobotState& s : states) {
    ASSERT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.y_m)) << s.id;
    EXPECT_EQ(s.physics_resets, 0u) << s.id;
    in_pile += std::hypot(s.x_m, s.y_m) < 0.2;
    for (const RobotState& o : states) {
      if (o.id <= s.id) continue;
      EXPECT_GT(std::hypot(s.x_m - o.x_m, s.y_m - o.y_m), 0.06) << s.id << " " << o.id;
    }
  }
  EXPECT_GE(in_pile, n / 2);  // they did drive into one pile
}

// Tests that a robot stops when its commands stop for longer than the 0.5 s timeout.
TEST(World, CommandTimeoutStopsRobot) {
  World w(WorldConfig{});
  w.spawn(1, Role::kDog, -0.5, 0.0, 0.0);
  w.set_command(1, 0.4, 0.0);
  for (int i = 0; i < 24; ++i) w.step_control_period();  // 0.48 s: still within the timeout
  EXPECT_EQ(w.robot_state(1)->drive, DriveState::kDriving);
  EXPECT_GT(w.robot_state(1)->linear_mps, 0.3);
  for (int i = 0; i < 2; ++i) w.step_control_period();
  EXPECT_EQ(w.robot_state(1)->drive, DriveState::kBraking);
  EXPECT_EQ(w.robot_state(1)->command_timeouts, 1u);
  for (int i = 0; i < 25; ++i) w.step_control_period();
  EXPECT_NEAR(w.robot_state(1)->linear_mps, 0.0, 0.005);
  const double x = w.robot_state(1)->x_m;
  for (int i = 0; i < 25; ++i) w.step_control_period();
  EXPECT_NEAR(w.robot_state(1)->x_m, x, 0.002);
}

// Tests that NaN, infinite and out-of-range commands are rejected with a warning and brake.
TEST(World, BadCommandsRejectedAndBrake) {
  World w(WorldConfig{});
  std::vector<std::string> warnings;
  w.set_log_sink([&](LogLevel level, const std::string& text) {
    if (level == LogLevel::kWarning) warnings.push_back(text);
  });
  w.spawn(1, Role::kDog, -0.5, 0.0, 0.0);
  drive(w, 1, 0.4, 0.0, 0.5);
  EXPECT_EQ(w.set_command(1, std::nan(""), 0.0), CommandStatus::kNotFinite);
  EXPECT_EQ(w.robot_state(1)->drive, DriveState::kBraking);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("robot 1"), std::string::npos) << warnings[0];
  EXPECT_EQ(w.set_command(1, 0.0, INFINITY), CommandStatus::kNotFinite);
  EXPECT_EQ(w.set_command(1, 100.0, 0.0), CommandStatus::kOutOfRange);
  EXPECT_EQ(w.set_command(7, 0.1, 0.0), CommandStatus::kUnknownRobot);
  for (int i = 0; i < 25; ++i) w.step_control_period();
  EXPECT_NEAR(w.robot_state(1)->linear_mps, 0.0, 0.005);
  EXPECT_EQ(w.robot_state(1)->commands_rejected, 3u);
  EXPECT_EQ(w.set_command(1, 1.2, 0.0), CommandStatus::kClamped);  // above 0.9 but not 1.5x
}

// Tests that robots spawn and despawn while the world runs, ids can be reused, and bad
// requests are errors.
TEST(World, SpawnAndDespawnWhileRunning) {
  World w(WorldConfig{});
  w.spawn(1, Role::kDog, -0.5, 0.0, 0.0);
  w.spawn(2, Role::kSheep, 0.5, 0.0, kPi);
  drive(w, 1, 0.2, 0.0, 0.5);
  w.despawn(2);
  EXPECT_FALSE(w.has_robot(2));
  w.spawn(3, Role::kSheep, 0.0, 0.5, 0.0);
  w.spawn(2, Role::kSheep, 0.5, -0.5, 0.0);
  drive(w, 3, 0.2, 0.0, 0.5);
  const auto states = w.robot_states();
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[0].id, 1u);
  EXPECT_EQ(states[1].id, 2u);
  EXPECT_EQ(states[2].id, 3u);
  EXPECT_NEAR(states[1].x_m, 0.5, 1e-3);
  EXPECT_GT(states[2].x_m, 0.05);
  EXPECT_THROW(w.spawn(1, Role::kDog, 0, 0, 0), WorldError);    // duplicate
  EXPECT_THROW(w.spawn(4, Role::kDog, 3.0, 0, 0), WorldError);  // outside
  EXPECT_THROW(w.spawn(4, Role::kDog, NAN, 0, 0), WorldError);
  EXPECT_THROW(w.spawn(4, Role::kDog, 0, 0, 0, "nope"), WorldError);
  EXPECT_THROW(w.spawn(4, Role::kDog, 0.51, -0.49, 0), WorldError);  // on top of robot 2
  EXPECT_THROW(w.despawn(99), WorldError);
  EXPECT_EQ(w.robot_count(), 3u);
}

// Tests that place() moves a robot to rest at the new pose, keeping its id and failed state.
TEST(World, PlaceMovesRobotToRest) {
  World w(WorldConfig{});
  w.spawn(1, Role::kDog, -0.5, 0.0, 0.0);
  drive(w, 1, 0.4, 0.0, 0.5);
  w.place(1, 0.3, 0.2, kPi / 2);
  RobotState s = *w.robot_state(1);
  EXPECT_NEAR(s.x_m, 0.3, 1e-9);
  EXPECT_NEAR(s.y_m, 0.2, 1e-9);
  EXPECT_NEAR(s.yaw_rad, kPi / 2, 1e-9);
  EXPECT_EQ(s.linear_mps, 0.0);
  EXPECT_EQ(s.drive, DriveState::kBraking);
  for (int i = 0; i < 10; ++i) w.step_control_period();
  s = *w.robot_state(1);
  EXPECT_NEAR(s.x_m, 0.3, 1e-3);
  EXPECT_NEAR(s.y_m, 0.2, 1e-3);
  EXPECT_EQ(s.physics_resets, 0u);
  w.set_failed(1);
  w.place(1, 0.0, 0.0, 0.0);
  EXPECT_TRUE(w.robot_state(1)->failed());
  EXPECT_THROW(w.place(1, 5.0, 0.0, 0.0), WorldError);
  EXPECT_THROW(w.place(2, 0.0, 0.0, 0.0), WorldError);
}

// Tests that a resting robot falls asleep, a repeated zero command keeps it asleep, a new
// command wakes it, and a moving robot that hits a sleeping one wakes and pushes it.
TEST(World, RestingRobotsSleepAndWake) {
  World w(WorldConfig{});
  w.spawn(1, Role::kDog, -0.5, 0.0, 0.0);
  w.spawn(2, Role::kSheep, 0.0, 0.0, 0.0);
  drive(w, 2, 0.0, 0.0, 0.6);
  EXPECT_TRUE(w.robot_state(2)->asleep);
  const double x2 = w.robot_state(2)->x_m;
  drive(w, 1, 0.3, 0.0, 0.2);
  EXPECT_FALSE(w.robot_state(1)->asleep);
  for (int i = 0; i < 150; ++i) {
    w.set_command(1, 0.3, 0.0);
    w.set_command(2, 0.0, 0.0);
    w.step_control_period();
    const RobotState a = *w.robot_state(1);
    const RobotState b = *w.robot_state(2);
    ASSERT_GT(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), 0.070) << "tick " << i;
  }
  EXPECT_GT(w.robot_state(2)->x_m, x2 + 0.05);  // woken by the contact and pushed
  drive(w, 1, 0.0, 0.0, 0.6);
  drive(w, 2, 0.0, 0.0, 0.6);
  EXPECT_TRUE(w.robot_state(2)->asleep);
  const RobotState before = *w.robot_state(2);
  drive(w, 2, 0.2, 0.0, 0.5);  // a new command wakes it (robot 1 is behind it)
  const RobotState after = *w.robot_state(2);
  EXPECT_FALSE(after.asleep);
  EXPECT_NEAR(after.linear_mps, 0.2, 0.01);
  EXPECT_GT(std::hypot(after.x_m - before.x_m, after.y_m - before.y_m), 0.05);
}

// Tests that a robot blocked by a wall while commanded to drive never falls asleep, so it
// drives off as soon as its command turns it away.
TEST(World, BlockedCommandedRobotStaysAwake) {
  World w(WorldConfig{});
  w.spawn(1, Role::kDog, 0.9, 0.0, 0.0);
  drive(w, 1, 0.3, 0.0, 2.0);  // pressed against the x = 1.1 wall
  EXPECT_FALSE(w.robot_state(1)->asleep);
  EXPECT_GT(w.robot_state(1)->x_m, 1.1 - 0.045);
  drive(w, 1, -0.3, 0.0, 0.5);
  EXPECT_LT(w.robot_state(1)->x_m, 1.0);
}

// Tests that a failed robot stops, ignores commands and still blocks others as an obstacle.
TEST(World, FailedRobotStaysAsObstacle) {
  World w(WorldConfig{});
  w.spawn(1, Role::kDog, -0.6, 0.0, 0.0);
  w.spawn(2, Role::kSheep, 0.0, 0.0, 0.0);
  drive(w, 2, 0.3, 0.0, 0.3);
  w.set_failed(2);
  EXPECT_EQ(w.set_command(2, 0.3, 0.0), CommandStatus::kRobotFailed);
  drive(w, 1, 0.0, 0.0, 0.5);
  const double x2 = w.robot_state(2)->x_m;
  EXPECT_NEAR(w.robot_state(2)->linear_mps, 0.0, 0.005);
  EXPECT_TRUE(w.robot_state(2)->failed());
  for (int i = 0; i < 150; ++i) {
    w.set_command(1, 0.3, 0.0);
    w.step_control_period();
    const RobotState a = *w.robot_state(1);
    const RobotState b = *w.robot_state(2);
    ASSERT_GT(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), 0.070) << "tick " << i;
  }
  // Pushed, but not driven through: a locked-wheel robot slides only a little.
  EXPECT_LT(std::abs(w.robot_state(2)->x_m - x2), 0.5);
}

// Tests that two robots driven head-on never overlap, and obstacles block robots, wheeled and
// planar.
TEST(World, RobotsCollideWithEachOtherAndObstacles) {
  for (RobotDynamics dynamics : {RobotDynamics::kWheeled, RobotDynamics::kPlanar}) {
    WorldConfig c = config_at(1000.0, dynamics);
    c.arena.obstacles.push_back({{0.0, 0.5, 0.05}, 0.05});
    World w(c);
    w.spawn(1, Role::kDog, -0.3, 0.0, 0.0);
    w.spawn(2, Role::kSheep, 0.3, 0.0, kPi);
    w.spawn(3, Role::kSheep, -0.3, 0.5, 0.0);
    for (int i = 0; i < 100; ++i) {
      for (std::uint32_t id : {1u, 2u, 3u}) w.set_command(id, 0.4, 0.0);
      w.step_control_period();
      const RobotState a = *w.robot_state(1);
      const RobotState b = *w.robot_state(2);
      ASSERT_GT(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), 0.070) << "tick " << i;
      const RobotState o = *w.robot_state(3);
      ASSERT_GT(std::hypot(o.x_m - 0.0, o.y_m - 0.5), 0.05 + 0.0375 - 0.003) << "tick " << i;
    }
  }
}

// Tests that a planar robot pushing a braking (failed) one of its own mass moves it only as far
// as their equal grip allows and never drives through it.
TEST(World, PlanarRobotPushesOnlyWithinItsGrip) {
  World w(planar());
  w.spawn(4, Role::kDog, -0.6, -0.5, 0.0);
  w.spawn(5, Role::kSheep, -0.45, -0.5, 0.0);
  w.set_failed(5);
  for (int i = 0; i < 100; ++i) {
    w.set_command(4, 0.4, 0.0);
    w.step_control_period();
    const RobotState pusher = *w.robot_state(4);
    const RobotState pushed = *w.robot_state(5);
    ASSERT_GT(std::hypot(pusher.x_m - pushed.x_m, pusher.y_m - pushed.y_m), 0.070) << i;
  }
  // Pushed, but not driven through (the wheeled test's bound).
  EXPECT_LT(std::abs(w.robot_state(5)->x_m - -0.45), 0.5);
  EXPECT_GT(w.robot_state(4)->x_m, -0.6 + 0.05);  // it did drive up to the failed robot
}

// Tests that another two-wheel URDF named in the configuration drives straight and turns at
// the speeds its own geometry predicts.
TEST(World, OtherModelFromConfig) {
  WorldConfig c;
  c.models["alt"] = {kSource + "/test/data/alt_diffdrive.urdf", {}};
  c.default_model = "alt";
  World w(c);
  w.spawn(1, Role::kDog, -0.6, 0.0, 0.0);
  drive(w, 1, 0.3, 0.0, 0.5);
  const double x0 = w.robot_state(1)->x_m;
  drive(w, 1, 0.3, 0.0, 2.0);
  EXPECT_NEAR((w.robot_state(1)->x_m - x0) / 2.0, 0.3, 0.3 * 0.03);
  drive(w, 1, 0.0, 2.0, 0.5);
  EXPECT_NEAR(w.robot_state(1)->angular_radps, 2.0, 2.0 * 0.05);
}

// Tests that the shipped YAML configuration builds a world that drives.
TEST(World, FromShippedYamlConfig) {
  World w(load_world_config(kSource + "/config/world.yaml"));
  w.spawn(1, Role::kDog, 0.0, 0.0, 0.0);
  drive(w, 1, 0.2, 0.0, 1.0);
  EXPECT_GT(w.robot_state(1)->x_m, 0.15);
}

// Tests that the quick (iterative) solver option also drives, less exactly (10 %).
TEST(World, QuickSolverDrives) {
  WorldConfig c;
  c.physics.solver = Solver::kQuick;
  c.physics.solver_iterations = 20;
  World w(c);
  w.spawn(1, Role::kDog, -0.8, 0.0, 0.0);
  drive(w, 1, 0.3, 0.0, 0.5);
  const double x0 = w.robot_state(1)->x_m;
  drive(w, 1, 0.3, 0.0, 1.0);
  EXPECT_NEAR(w.robot_state(1)->x_m - x0, 0.3, 0.03);
}

// Tests that rate and model problems are reported at construction.
TEST(World, BadConfigIsAnError) {
  WorldConfig c;
  c.physics.control_rate_hz = 33;
  EXPECT_THROW(World{c}, WorldError);
  WorldConfig m;
  m.models["broken"] = {"/nonexistent.urdf", {}};
  m.default_model = "broken";
  EXPECT_THROW(World{m}, ModelError);
}

// Tests that a control period is rate / control_rate physics steps and time advances with it.
TEST(World, ControlPeriodAdvancesTime) {
  World w(config_at(250));
  EXPECT_DOUBLE_EQ(w.control_period_s(), 0.02);
  for (int i = 0; i < 50; ++i) w.step_control_period();
  EXPECT_EQ(w.tick(), 50u);
  EXPECT_EQ(w.physics_steps(), 250u);
  EXPECT_DOUBLE_EQ(w.time_s(), 1.0);
}

}  // namespace
}  // namespace ode_world
