// ode_world: serves the ODE world over DDS (herding_msgs) in lockstep or real time.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdio>
#include <exception>
#include <fstream>
#include <optional>
#include <thread>

#include "herding_cli/program.hpp"
#include "herding_dds/episode_channel.hpp"
#include "herding_dds/parent_watch.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/scheduling.hpp"
#include "herding_dds/shutdown.hpp"
#include "ode_world/server_config.hpp"
#include "ode_world/world_server.hpp"

namespace {
// What the world counted, for experiment_runner's summary (docs/reliability.md).
void write_stats(const std::string& path, const ode_world::ServerStats& s) {
  std::ofstream out(path);
  out << "{\"ticks\": " << s.ticks << ", \"deadline_misses\": " << s.deadline_misses
      << ", \"commands_applied\": " << s.commands_applied
      << ", \"stale_commands\": " << s.stale_commands
      << ", \"future_commands\": " << s.future_commands
      << ", \"unknown_robot_commands\": " << s.unknown_robot_commands
      << ", \"controllers_lost\": " << s.controllers_lost
      << ", \"controls_applied\": " << s.controls_applied
      << ", \"controls_rejected\": " << s.controls_rejected
      << ", \"foreign_controls\": " << s.foreign_controls
      << ", \"foreign_commands\": " << s.foreign_commands
      << ", \"wrong_identity_commands\": " << s.wrong_identity_commands << "}\n";
  if (!out) std::fprintf(stderr, "ode_world: cannot write %s\n", path.c_str());
}

void print_summary(const ode_world::ServerStats& s) {
  std::fprintf(stderr,
               "ode_world: %llu ticks, %llu commands applied, %llu deadline misses, %llu stale, "
               "%llu controllers lost, physics %.1f us per tick\n",
               static_cast<unsigned long long>(s.ticks),
               static_cast<unsigned long long>(s.commands_applied),
               static_cast<unsigned long long>(s.deadline_misses),
               static_cast<unsigned long long>(s.stale_commands),
               static_cast<unsigned long long>(s.controllers_lost),
               s.ticks ? s.physics_s / static_cast<double>(s.ticks) * 1e6 : 0.0);
}

// --episodes: one episode after another on the same participant, each set up and ended by
// the supervisor's commands on stdin (herding_dds/episode_channel.hpp). Episode k runs on its
// own thread; this one waits for the command that ends it, Ctrl-C or the supervisor's exit.
int serve_episodes(ode_world::WorldServer& server, ode_world::ServerConfig config,
                   std::string stats_path, const herding_dds::ShutdownSignal& shutdown) {
  herding_dds::LineChannel channel(STDIN_FILENO);
  for (;;) {
    std::atomic<bool> over{false};
    std::exception_ptr error;
    ode_world::ServerStats stats;
    std::thread episode([&] {
      try {
        stats = server.run();
      } catch (...) {
        error = std::current_exception();
      }
      over.store(true);
    });
    auto end_episode = [&] {
      server.stop();
      episode.join();
      print_summary(stats);
      if (!stats_path.empty()) write_stats(stats_path, stats);
    };
    // The next command, or why there is none.
    std::optional<herding_dds::EpisodeCommand> command;
    try {
      const auto line =
          channel.next_line([&] { return shutdown.requested() || (over.load() && error); });
      if (line) command = herding_dds::parse_episode_command(*line);
    } catch (const std::exception& e) {
      end_episode();
      channel.send(std::string("error ") + e.what());
      std::fprintf(stderr, "ode_world: %s\n", e.what());
      return 2;
    }
    if (over.load() && error) {
      episode.join();
      std::rethrow_exception(error);
    }
    end_episode();
    if (!command) return 0;  // Ctrl-C, SIGTERM or the supervisor gone
    if (command->kind != herding_dds::EpisodeCommand::Kind::kEnd) {
      channel.send("error episode command while an episode runs: send 'end' first");
      std::fprintf(stderr, "ode_world: episode command while an episode runs\n");
      return 2;
    }
    channel.send("ended");
    // Now the next episode's set-up.
    try {
      const auto line = channel.next_line([&] { return shutdown.requested(); });
      if (!line) return 0;
      const herding_dds::EpisodeCommand next = herding_dds::parse_episode_command(*line);
      if (next.kind != herding_dds::EpisodeCommand::Kind::kEpisode) {
        throw herding_dds::EpisodeCommandError("'end' with no episode running");
      }
      ode_world::ServerConfig c = ode_world::load_server_config(next.config_path);
      c.session_id = next.session_id;
      c.control_participant = config.control_participant;
      if (config.clock == ode_world::ClockMode::kRealtime) c.clock = config.clock;
      server.start_episode(c);
      config = c;
      stats_path = next.stats_path;
    } catch (const std::exception& e) {
      channel.send(std::string("error ") + e.what());
      std::fprintf(stderr, "ode_world: %s\n", e.what());
      return 2;
    }
    channel.send("ready");
  }
}

// The program; main() reports an exception that escapes it (its command-line set-up is
// outside its own handlers) and exits non-zero instead of calling std::terminate.
int run_main(int argc, char** argv) {
  // A world whose supervisor died must not run on, orphaned, at full speed.
  herding_dds::exit_with_parent(true);
  CLI::App app{
      "ode_world: an ODE world of URDF micro-robots served over Cyclone DDS.\n"
      "Publishes rt/herding/world_state, rt/clock, rt/herding/arena_info (latched) and\n"
      "rt/herding/episode_event; reads rt/herding/cmd_vel and rt/herding/world_control.\n"
      "Loopback-only DDS unless CYCLONEDDS_URI is set; ROS_DOMAIN_ID picks the domain."};
  std::string config_path;
  std::uint64_t seed = 0;
  bool realtime = false;
  std::uint64_t max_ticks = 0;
  app.add_option("--config", config_path, "server YAML (world file, robots, clock)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "overrides physics.seed of the world file")
      ->default_str("physics.seed");
  app.add_flag("--realtime", realtime, "step on the wall clock instead of lockstep");
  app.add_option("--max-ticks", max_ticks, "stop after this many control ticks (0: never)");
  std::string sched = "default";
  app.add_option("--sched", sched,
                 "scheduling policy: default, or batch for lockstep simulation (no preemption "
                 "on wake-up; docs/ode_world.md)")
      ->check(CLI::IsMember({"default", "batch"}));
  std::uint32_t session = 0;
  app.add_option("--session", session, "WorldState.session_id to publish (0: a random one)");
  std::string control_from, stats_path;
  app.add_option("--control-from", control_from,
                 "GUID (32 hex digits) of the only participant whose WorldControl is obeyed");
  app.add_option("--stats", stats_path, "write the run's counters as JSON to this file at exit");
  bool episodes = false;
  app.add_flag("--episodes", episodes,
               "serve episode after episode on one participant, each ended and set up by the "
               "supervisor's commands on stdin (experiment_runner's reused processes; "
               "docs/architecture.md)");
  if (const auto rc = herding_cli::parse(app, argc, argv)) return *rc;
  try {
    // Before any thread: the signal thread and DDS's inherit the policy.
    herding_dds::apply_scheduling(herding_dds::parse_scheduling(sched));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ode_world: %s\n", e.what());
    return 1;
  }
  herding_dds::ShutdownSignal shutdown;  // first: before DDS starts its threads
  try {
    ode_world::ServerConfig config = ode_world::load_server_config(config_path);
    if (app.count("--seed")) config.world.physics.seed = seed;
    if (realtime) config.clock = ode_world::ClockMode::kRealtime;
    if (app.count("--max-ticks")) config.max_ticks = max_ticks;
    config.session_id = session;
    config.control_participant = control_from;
    herding_dds::Participant participant;
    ode_world::WorldServer server(config, participant);
    // Unregistered before the server goes: a late signal must not reach a deleted one.
    const auto stop_on_shutdown = shutdown.on_shutdown([&] { server.stop(); });
    // A signal before the callback existed (a runner killed while this world was still
    // starting: the handshakes of a secured bus take a while under load) ran no callback.
    if (shutdown.requested()) server.stop();
    if (episodes) return serve_episodes(server, config, stats_path, shutdown);
    const ode_world::ServerStats s = server.run();
    print_summary(s);
    if (!stats_path.empty()) write_stats(stats_path, s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ode_world: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return herding_cli::guarded_main("ode_world", run_main, argc, argv);
}
