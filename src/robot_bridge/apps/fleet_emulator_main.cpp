// fleet_emulator: the ODE world behind the overhead-camera / radio protocol (transport b).
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "herding_cli/program.hpp"
#include "ode_world/world_config.hpp"
#include "robot_bridge/fleet_config.hpp"
#include "robot_bridge/fleet_emulator.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// The program; main() reports an exception that escapes it (its command-line set-up is
// outside its own handlers) and exits non-zero instead of calling std::terminate.
int run_main(int argc, char** argv) {
  CLI::App app{
      "fleet_emulator: emulated micro-robots and overhead camera for robot_bridge. Steps the\n"
      "ODE world in real time, sends vision frames (noise, latency, drops from the fleet file's\n"
      "'emulator' section) to udp.vision_bind and obeys radio frames on udp.radio_target.\n"
      "No DDS."};
  std::string fleet_path;
  std::string world_path;
  double duration_s = 0.0;
  long long seed = -1;
  app.add_option("--fleet", fleet_path, "fleet YAML file (see docs/robot_bridge.md)")->required();
  app.add_option("--world", world_path,
                 "ode_world YAML (without: the fleet file's emulator.world_config, else "
                 "ode_world's defaults with the fleet's arena)");
  app.add_option("--seed", seed, "noise/drop seed")
      ->check(CLI::NonNegativeNumber)
      ->default_str("emulator.seed");
  app.add_option("--duration-s", duration_s, "stop after this long (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  if (const auto rc = herding_cli::parse(app, argc, argv)) return *rc;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    robot_bridge::FleetConfig fleet = robot_bridge::load_fleet_config(fleet_path);
    if (seed >= 0) fleet.emulator.seed = static_cast<std::uint64_t>(seed);
    if (world_path.empty()) world_path = fleet.emulator.world_config;
    ode_world::WorldConfig world;
    if (!world_path.empty()) {
      world = ode_world::load_world_config(world_path);
    } else {
      world.arena = fleet.arena;  // walls, corners and obstacles as the bridge publishes them
    }
    robot_bridge::FleetEmulator emulator(fleet, world);
    std::fprintf(stderr,
                 "fleet_emulator: %zu robots, camera %.0f Hz, vision -> %s:%u, radio <- %s:%u\n",
                 fleet.robots.size(), 1.0 / emulator.control_period_s(),
                 fleet.udp.vision_bind.address.c_str(), fleet.udp.vision_bind.port,
                 fleet.udp.radio_target.address.c_str(), fleet.udp.radio_target.port);
    emulator.run(g_stop, duration_s);
    const auto& c = emulator.counters();
    std::fprintf(stderr,
                 "fleet_emulator: steps %llu vision %llu radio ok %llu rejected %llu firmware "
                 "timeouts %llu\n",
                 static_cast<unsigned long long>(c.steps),
                 static_cast<unsigned long long>(c.vision_frames),
                 static_cast<unsigned long long>(c.radio_frames),
                 static_cast<unsigned long long>(c.radio_rejected),
                 static_cast<unsigned long long>(c.firmware_timeouts));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fleet_emulator: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return herding_cli::guarded_main("fleet_emulator", run_main, argc, argv, 2);
}
