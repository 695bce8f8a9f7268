// robot_bridge: drives a robot fleet from the herding bus, standing where ode_world stands.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "herding_cli/program.hpp"
#include "herding_dds/credentials.hpp"
#include "herding_dds/shutdown.hpp"
#include "robot_bridge/bridge.hpp"
#include "robot_bridge/fleet_config.hpp"

namespace {
void print_summary(const robot_bridge::FleetConfig& c) {
  std::printf("fleet %s: %zu robots\n", c.source.c_str(), c.robots.size());
  for (const auto& r : c.robots) {
    std::printf("  robot %u: %s, %s%s%s, max %.3g m/s %.3g rad/s\n", r.id, to_string(r.role),
                to_string(r.transport), r.transport == robot_bridge::Transport::kRos2 ? " ns " : "",
                r.ros_namespace.c_str(), r.limits.max_linear_mps, r.limits.max_angular_radps);
  }
  const auto& g = c.safety.geofence;
  std::printf("  geofence x [%.3f, %.3f] y [%.3f, %.3f] m, watchdog %.3f s, stale %d frames\n",
              g.x_min_m, g.x_max_m, g.y_min_m, g.y_max_m, c.safety.command_timeout_s,
              c.safety.stale_frames);
  if (c.has_transport(robot_bridge::Transport::kUdp)) {
    std::printf("  vision in %s:%u, radio out %s:%u\n", c.udp.vision_bind.address.c_str(),
                c.udp.vision_bind.port, c.udp.radio_target.address.c_str(),
                c.udp.radio_target.port);
  }
}

// The counters line, every --stats-period-s.
void print_counters(const robot_bridge::BridgeStats& s) {
  std::fprintf(
      stderr,
      "robot_bridge: world_states %llu commands %llu wrong_identity %llu vision ok %llu "
      "dropped %llu radio %llu watchdog %llu geofence %llu estop %s recorded %llu\n",
      static_cast<unsigned long long>(s.world_states), static_cast<unsigned long long>(s.commands),
      static_cast<unsigned long long>(s.wrong_identity_commands),
      static_cast<unsigned long long>(s.link.accepted),
      static_cast<unsigned long long>(s.link.dropped()),
      static_cast<unsigned long long>(s.link.radio_sent),
      static_cast<unsigned long long>(s.safety.watchdog_stops),
      static_cast<unsigned long long>(s.safety.geofence_stops),
      s.estop_engaged ? "ENGAGED" : "clear", static_cast<unsigned long long>(s.recorded_messages));
}

// The bridge stands where ode_world stands: it presents the world's identity, whose
// permissions read the e-stop only from the operator's (tools/make-security). Unless
// `insecure`: then a warning of what anyone on the network can do.
void secure_the_bus(bool insecure) {
  herding_dds::ProgramSecurity security;
  security.program = "robot_bridge";
  security.identity = "world";
  security.insecure = insecure;
  security.insecure_risk =
      "engage and clear the e-stop, drive every robot of this fleet with VelocityCommands, "
      "and forge the WorldState and ArenaInfo the agents steer by";
  herding_dds::secure_this_program(security);
}

// --live and --live-allow-remote (docs/live_view.md).
struct LiveArgs {
  std::string address;
  bool allow_remote = false;
};

void add_live_options(CLI::App& app, LiveArgs& a) {
  auto* live =
      app.add_option("--live", a.address,
                     "[ADDR:]PORT: serve the bus live to Foxglove (foxglove.websocket.v1): "
                     "the recorded topics and the scene; ADDR defaults to 127.0.0.1, and "
                     "a non-loopback ADDR is refused without --live-allow-remote "
                     "(docs/live_view.md)")
          ->default_str("none: nothing listens");
  app.add_flag("--live-allow-remote", a.allow_remote,
               "let --live listen on a non-loopback address: anyone who can reach it sees the "
               "whole bus, unauthenticated")
      ->needs(live);
}

// False (said on stderr) for an address --live may not listen on.
bool parse_live(const LiveArgs& a, std::optional<herding_live::ListenAddress>* out) {
  if (a.address.empty()) return true;
  try {
    *out = herding_live::parse_listen_address(a.address, a.allow_remote);
    return true;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "robot_bridge: %s\n", e.what());
    return false;
  }
}

// The program; main() reports an exception that escapes it (its command-line set-up is
// outside its own handlers) and exits non-zero instead of calling std::terminate.
int run_main(int argc, char** argv) {
  CLI::App app{
      "robot_bridge: turns a robot fleet's measurements into WorldState and the agents'\n"
      "VelocityCommands into fleet commands (ROS 2 Twist or UDP radio frames), through an\n"
      "always-on safety filter (watchdog, limits, geofence, latched e-stop on rt/herding/estop).\n"
      "Real time only. DDS domain: ROS_DOMAIN_ID unless --domain-id is given."};
  std::string fleet_path;
  int domain_id = -1;
  bool check_only = false;
  double duration_s = 0.0;
  double stats_period_s = 10.0;
  std::string record_path;
  bool insecure = false;
  LiveArgs live;
  app.add_option("--fleet", fleet_path, "fleet YAML file (see docs/robot_bridge.md)")->required();
  app.add_option("--domain-id", domain_id, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->default_str("ROS_DOMAIN_ID");
  app.add_flag("--check", check_only, "validate the fleet file, print a summary and exit");
  app.add_option("--duration-s", duration_s, "stop after this long (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stats-period-s", stats_period_s, "print counters this often (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--record", record_path,
                 "record the bus (herding topics, e-stop, ROS 2 robots' topics) to this MCAP "
                 "file, written as FILE.partial and renamed when the bridge stops");
  add_live_options(app, live);
  app.add_flag("--insecure", insecure,
               "an unsecured DDS bus (default: DDS Security as identity 'world' with the "
               "credentials experiment_runner uses: $HERDING_DDS_SECURITY, else the user cache, "
               "made on first use; docs/reliability.md)");
  if (const auto rc = herding_cli::parse(app, argc, argv)) return *rc;

  robot_bridge::FleetConfig config;
  try {
    config = robot_bridge::load_fleet_config(fleet_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot_bridge: %s\n", e.what());
    return 2;
  }
  std::optional<herding_live::ListenAddress> live_address;
  if (!parse_live(live, &live_address)) return 2;
  if (check_only) {
    print_summary(config);
    return 0;
  }
  try {
    herding_dds::ShutdownSignal shutdown;  // before any DDS entity or thread
    secure_the_bus(insecure);
    robot_bridge::BridgeOptions options;
    if (domain_id >= 0) options.domain_id = static_cast<std::uint32_t>(domain_id);
    options.record_path = record_path;
    options.live = live_address;
    robot_bridge::Bridge bridge(config, options);
    print_summary(config);
    bridge.start();
    const auto start = std::chrono::steady_clock::now();
    auto last_stats = start;
    while (!shutdown.requested() && !bridge.failed()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      if (duration_s > 0 && now - start >= std::chrono::duration<double>(duration_s)) break;
      if (stats_period_s > 0 && now - last_stats >= std::chrono::duration<double>(stats_period_s)) {
        last_stats = now;
        print_counters(bridge.stats());
      }
    }
    const bool failed = bridge.failed();
    bridge.stop();  // closes the recording: a signal loses nothing
    if (failed || bridge.failed()) return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot_bridge: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return herding_cli::guarded_main("robot_bridge", run_main, argc, argv);
}
