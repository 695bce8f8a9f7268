// experiment_runner run|batch|merge|judge|...: scenarios -> episodes -> results
// (docs/scenarios.md).
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include "batch.hpp"
#include "dds_episode.hpp"
#include "dds_heartbeat.hpp"
#include "duration_text.hpp"
#include "engine_parity.hpp"
#include "episode_security.hpp"
#include "hand_run_recorder.hpp"
#include "herding_cli/program.hpp"
#include "herding_dds/domain_config.hpp"
#include "herding_dds/episode_channel.hpp"
#include "herding_dds/parent_watch.hpp"
#include "herding_dds/security.hpp"
#include "herding_dds/shutdown.hpp"
#include "herding_scenario/episode_plan.hpp"
#include "herding_scenario/scenario.hpp"
#include "immune_core/registry.hpp"
#include "inproc_episode.hpp"
#include "judge_command.hpp"
#include "process_configs.hpp"
#include "process_supervisor.hpp"
#include "recording_judge.hpp"
#include "result_writer.hpp"
#include "slurm_job.hpp"

namespace er = experiment_runner;

namespace {
std::string self_exe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "experiment_runner" : p.string();
}

int exit_code(er::Outcome o) {
  switch (o) {
    case er::Outcome::kSuccess:
      return 0;
    case er::Outcome::kTimeLimit:
      return 0;  // a valid experiment result, not a tool failure
    case er::Outcome::kInterrupted:
      return 130;
    case er::Outcome::kChildFailed:
      return 3;
    default:
      return 4;
  }
}
std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// experiment_runner parity: each seed and strategy in both engines, compared field by field.
int run_parity(const std::string& scenario_path, const std::string& strategies_text,
               std::uint64_t seeds, std::uint64_t first_seed, double jitter_m, std::string out,
               const er::SecurityChoice& security, const std::function<bool()>& interrupted) {
  const er::Scenario s = er::load_scenario(scenario_path);
  std::vector<std::string> strategies = split_list(strategies_text);
  if (strategies.empty()) strategies.push_back(s.dogs.strategy);
  // Every episode planned before any runs: a bad strategy fails before the first.
  std::vector<er::EpisodePlan> plans;
  for (const auto& st : strategies) {
    for (std::uint64_t seed = first_seed; seed < first_seed + seeds; ++seed) {
      er::EpisodeRequest request;
      request.seed = seed;
      request.strategy = st;
      request.strategy_option = "--strategies";
      if (jitter_m >= 0) request.start_jitter_m = jitter_m;
      plans.push_back(er::plan_episode(s, request));
    }
  }
  if (out.empty()) out = "results/parity_" + s.name;
  er::DdsEpisodeOptions dds;
  dds.verbose = false;
  dds.interrupted = interrupted;
  dds.security_dir = er::prepare_security(security, s);
  std::size_t agreed = 0, total = 0;
  for (const auto& plan : plans) {
    if (interrupted()) return 130;
    const er::ParityResult r = er::check_engine_parity(plan, out, dds);
    ++total;
    std::cout << r.strategy << " seed " << r.seed << ": in-process " << er::to_string(r.inproc)
              << ", DDS " << er::to_string(r.dds) << ": " << (r.agree() ? "identical" : "DIFFERENT")
              << "\n";
    for (const auto& d : r.differences) std::cout << "  " << d << "\n";
    if (r.agree()) ++agreed;
  }
  std::cout << agreed << " of " << total << " episodes identical in both engines (" << out
            << "/)\n";
  return agreed == total ? 0 : 1;
}

// Each subcommand: its options (declared on the CLI::App by add_*_command) and its body.
struct RunArgs {
  std::string scenario_path, out_dir, strategy, engine;
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool realtime = false, inproc = false, quiet = false, no_figures = false, no_traj = false,
       traj_on_failure = false;
  double jitter_m = -1.0;
  std::string memory_in, memory_out;
  er::SecurityChoice security;
  bool episodes_from_stdin = false;
  std::string live;  // [ADDR:]PORT; empty: no live view
  bool live_allow_remote = false, live_wait = false;
  double rate_factor = 0.0;  // 0: not given
};

// What `run` asks of its episode; plan_episode resolves it against the scenario.
er::EpisodeRequest episode_request(const RunArgs& a) {
  er::EpisodeRequest r;
  if (a.seed_given) r.seed = a.seed;
  r.strategy = a.strategy;
  // A live episode is watched: real time unless a rate is given (--rate-factor implies it).
  r.realtime = a.realtime || a.rate_factor > 0 || !a.live.empty();
  if (a.rate_factor > 0) r.realtime_factor = a.rate_factor;
  r.memory_load_dir = a.memory_in;
  r.memory_save_dir = a.memory_out;
  if (a.jitter_m >= 0) r.start_jitter_m = a.jitter_m;
  r.engine = a.engine;
  return r;
}

struct BatchArgs {
  std::string scenario, out, strategies = "immune,greedy,strombom", shard = "0/1", engine;
  std::string keep = "none";
  std::uint64_t seeds = 10, first = 1, carry_memory = 0;
  int jobs = 1;
  bool dds = false, no_figures = false, fresh_processes = false;
  double jitter_m = -1.0;
  er::SecurityChoice security;
};

struct ConfigsArgs {
  std::string scenario, out, strategy;
  std::uint64_t seed = 0;
  bool seed_given = false;
  er::SecurityChoice security;
};

struct JudgeArgs {
  er::JudgeOptions options;
  std::uint64_t seed = 0;
  bool no_figures = false;
};

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool no_figures = false;
};

struct ParityArgs {
  std::string scenario, strategies, out;
  std::uint64_t seeds = 3, first = 1;
  double jitter_m = -1.0;
  er::SecurityChoice security;
};

// DDS episodes run on the secured bus (docs/reliability.md) unless --insecure.
void add_security_options(CLI::App* command, er::SecurityChoice& c) {
  auto* secure = command
                     ->add_option("--secure", c.dir,
                                  "DDS Security credentials folder (made on first use): every "
                                  "process authenticates, is access-controlled and encrypts")
                     ->default_str("$HERDING_DDS_SECURITY, else ~/.cache/herding/dds-security");
  command
      ->add_flag("--insecure", c.insecure,
                 "DDS episodes on an unsecured bus: any participant on the domain may write "
                 "any topic (docs/reliability.md)")
      ->excludes(secure);
}

CLI::App* add_run_command(CLI::App& app, RunArgs& a) {
  auto* run = app.add_subcommand("run", "run one episode of a scenario");
  run->add_option("scenario", a.scenario_path, "scenario YAML (scenarios/*.yaml)")->required();
  run->add_option("--seed", a.seed, "random seed")->default_str("the scenario's");
  run->add_option("--strategy", a.strategy,
                  "dog strategy: immune, immune-dynamic, greedy, strombom, ...")
      ->default_str("the scenario's");
  run->add_option("--out", a.out_dir, "output folder")->default_str("results/<scenario>");
  run->add_flag("--realtime", a.realtime,
                "world steps on the wall clock instead of lockstep (DDS)");
  auto* rate =
      run->add_option("--rate-factor", a.rate_factor,
                      "real time at X sim seconds per wall second (implies --realtime; DDS)")
          ->check(CLI::Range(0.05, 20.0))
          ->default_str("1 with --realtime or --live");
  auto* live =
      run->add_option("--live", a.live,
                      "[ADDR:]PORT: serve the bus live to Foxglove (foxglove.websocket.v1) while "
                      "the episode runs, in real time unless --rate-factor; ADDR defaults to "
                      "127.0.0.1, and a non-loopback ADDR is refused without "
                      "--live-allow-remote (DDS; docs/live_view.md)")
          ->default_str("none: nothing listens");
  run->add_flag("--live-allow-remote", a.live_allow_remote,
                "let --live listen on a non-loopback address: anyone who can reach it sees "
                "the whole bus, unauthenticated")
      ->needs(live);
  run->add_flag("--live-wait", a.live_wait,
                "hold the episode's start (up to 15 s) until a Foxglove client subscribes to "
                "/herding/scene")
      ->needs(live);
  add_security_options(run, a.security);
  run->add_flag("--inproc", a.inproc, "one process: ode_world library + immune_core, no DDS")
      ->excludes(live)
      ->excludes(rate);
  run->add_option("--engine", a.engine, "in-process engine: ode (physics) or point (kinematic)")
      ->check(CLI::IsMember({"ode", "point"}))
      ->default_str("the scenario's");
  run->add_option("--start-jitter-m", a.jitter_m,
                  "override episode.start_jitter_m (random shift of fixed start poses per seed)")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str("episode.start_jitter_m");
  run->add_flag("--quiet", a.quiet, "no summary on stdout (batch children)");
  run->add_flag("--no-figures", a.no_figures, "skip plot_episode.py");
  CLI::Option* no_traj =
      run->add_flag("--no-trajectories", a.no_traj, "in-process: write summary.json only");
  run->add_flag("--trajectories-on-failure", a.traj_on_failure,
                "in-process: trajectories.csv and events.jsonl only if the episode does not "
                "succeed (what batch --keep failed keeps; a success is never formatted)")
      ->excludes(no_traj);
  run->add_option("--memory-in", a.memory_in,
                  "load the dogs' immune memory base from DIR/dog_<id>.memory (overrides "
                  "dogs.memory.load)")
      ->check(CLI::ExistingDirectory);
  run->add_flag("--episodes-from-stdin", a.episodes_from_stdin,
                "DDS batch worker: run the episodes a batch sends on stdin, one line each "
                "('run SEED STRATEGY OUT MEMORY_IN MEMORY_OUT', '-' for none; answered 'done "
                "OUT'), keeping the world and the agents alive between them; --out holds their "
                "logs");
  run->add_option("--memory-out", a.memory_out,
                  "save the dogs' memory base to DIR/dog_<id>.memory at the end (overrides "
                  "dogs.memory.save)");
  return run;
}

CLI::App* add_batch_command(CLI::App& app, BatchArgs& a) {
  auto* batch =
      app.add_subcommand("batch", "Monte Carlo: seeds x strategies, resumable, shardable");
  batch->add_option("--start-jitter-m", a.jitter_m, "override episode.start_jitter_m")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str("episode.start_jitter_m");
  batch->add_option("scenario", a.scenario, "scenario YAML")->required();
  batch->add_option("--seeds", a.seeds, "number of seeds per strategy")->required();
  batch->add_option("--first-seed", a.first, "first seed");
  batch->add_option("--strategies", a.strategies,
                    "comma-separated dog strategies, or all (every registered one)");
  batch->add_option("--jobs,-j", a.jobs, "episodes in parallel")->check(CLI::Range(1, 256));
  batch->add_option("--shard", a.shard, "i/n: run every n-th episode starting at i (0-based)");
  batch->add_option("--out", a.out, "output folder")->default_str("results/batch_<scenario>");
  batch->add_option("--engine", a.engine, "in-process engine override: ode or point")
      ->check(CLI::IsMember({"ode", "point"}))
      ->default_str("the scenario's");
  batch->add_flag("--dds", a.dds, "run episodes as DDS processes (default: in-process)");
  batch->add_flag("--fresh-processes", a.fresh_processes,
                  "DDS: new world and agent processes for every episode (default: each job "
                  "keeps its processes from one episode to the next)");
  add_security_options(batch, a.security);
  batch->add_flag("--no-figures", a.no_figures,
                  "skip plot_batch.py and the figures of the episodes --keep keeps");
  batch
      ->add_option("--carry-memory", a.carry_memory,
                   "K: seeds run in sequences of K per strategy, each episode starting from the "
                   "memory base the one before saved (learning curves); 0: fresh memory")
      ->check(CLI::Range(0, 1000000));
  batch
      ->add_option("--keep", a.keep,
                   "trajectories and figures of which episodes to keep: none, failed (not "
                   "success) or all")
      ->check(CLI::IsMember({"none", "failed", "all"}));
  return batch;
}

CLI::App* add_configs_command(CLI::App& app, ConfigsArgs& a) {
  auto* configs = app.add_subcommand(
      "configs",
      "write a scenario's process configurations and print the command that starts each "
      "process, to run them by hand (on robots, with robot_bridge in the world's place)");
  configs->add_option("scenario", a.scenario, "scenario YAML")->required();
  configs
      ->add_option("--out", a.out, "folder for world.yaml, world_model.yaml, dogs.yaml, sheep.yaml")
      ->required();
  configs->add_option("--seed", a.seed, "random seed")->default_str("the scenario's");
  configs->add_option("--strategy", a.strategy, "dog strategy")->default_str("the scenario's");
  add_security_options(configs, a.security);
  return configs;
}

struct RecordArgs {
  std::string recording;
  std::string scenario;  // empty: no start gate
};

CLI::App* add_record_command(CLI::App& app, RecordArgs& a) {
  auto* record = app.add_subcommand(
      "record",
      "record the bus of processes started by hand (configs' commands, or agents beside "
      "robot_bridge) to an MCAP file until the world ends, for `judge`");
  record->add_option("recording", a.recording, "MCAP file to write")->required();
  record
      ->add_option("--scenario", a.scenario,
                   "the scenario of configs' world, which waits for this recorder: START once "
                   "every process of the start has matched it, tick 0 held until recorded")
      ->check(CLI::ExistingFile);
  record->footer(
      "On a secured bus give it the runner's identity: HERDING_DDS_SECURITY=DIR "
      "HERDING_DDS_IDENTITY=runner (configs prints the line).");
  return record;
}

CLI::App* add_judge_command(CLI::App& app, JudgeArgs& a) {
  auto* judge = app.add_subcommand(
      "judge",
      "judge a recorded run (bus.mcap of hand-started processes, robot_bridge --record, a "
      "run's own) by a scenario's rules, as a simulated episode: summary.json, the text "
      "summary, trajectories, events and figures");
  judge->add_option("recording", a.options.recording, "MCAP file")
      ->required()
      ->check(CLI::ExistingFile);
  judge->add_option("--scenario", a.options.scenario, "scenario YAML the run played")->required();
  judge->add_option("--seed", a.seed, "the run's seed (its zone, summary.json)")
      ->default_str("the scenario's");
  judge->add_option("--strategy", a.options.strategy, "the dogs' strategy, for summary.json")
      ->default_str("the scenario's");
  judge->add_option("--out", a.options.out_dir, "output folder")
      ->default_str("the recording's folder");
  judge->add_flag("--no-figures", a.no_figures, "skip plot_episode.py");
  judge->add_flag("--quiet", a.options.quiet, "no summary on stdout");
  return judge;
}

CLI::App* add_merge_command(CLI::App& app, MergeArgs& a) {
  auto* merge = app.add_subcommand("merge", "combine batch (shard) folders into one table");
  merge->add_option("dirs", a.dirs, "batch output folders")->required();
  merge->add_option("--out", a.out, "output folder")->default_str("the first folder");
  merge->add_flag("--no-figures", a.no_figures, "skip plot_batch.py");
  return merge;
}

CLI::App* add_parity_command(CLI::App& app, ParityArgs& a) {
  auto* parity = app.add_subcommand(
      "parity",
      "run seeds in process and over DDS lockstep and compare the results field by field "
      "(exit 1 if any differ): is the in-process engine the deployed system?");
  parity->add_option("scenario", a.scenario, "scenario YAML")->required();
  parity->add_option("--seeds", a.seeds, "number of seeds per strategy");
  parity->add_option("--first-seed", a.first, "first seed");
  parity->add_option("--strategies", a.strategies, "comma-separated dog strategies")
      ->default_str("the scenario's");
  parity->add_option("--start-jitter-m", a.jitter_m, "override episode.start_jitter_m")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str("episode.start_jitter_m");
  parity->add_option("--out", a.out, "output folder")->default_str("results/parity_<scenario>");
  add_security_options(parity, a.security);
  return parity;
}

// The summary `run` prints: the monitor's report, where the wall time and the CPU went.
void print_run_summary(const er::EpisodeResult& r, const RunArgs& a, const std::string& out_dir,
                       bool figures, bool wrote_rows) {
  std::cout << r.report;
  char buf[240];
  if (a.inproc) {
    std::snprintf(buf, sizeof(buf), "wall %.2f s, %.1fx real time\n", r.wall_time_s,
                  r.realtime_factor);
  } else {
    std::snprintf(buf, sizeof(buf),
                  "wall %.2f s, %.1fx real time (start-up %.2f s, episode %.2f s = %.0fx, "
                  "teardown %.2f s)\n",
                  r.wall_time_s, r.realtime_factor, r.startup_s, r.run_s,
                  r.run_s > 0 ? r.sim_time_s / r.run_s : 0.0, r.teardown_s);
  }
  std::cout << buf;
  if (!r.cpu_s.empty()) {
    double total_s = 0.0;
    std::string line = "cpu:";
    for (const auto& [name, cpu_s] : r.cpu_s) {
      std::snprintf(buf, sizeof(buf), " %s %.3f s,", name.c_str(), cpu_s);
      line += buf;
      total_s += cpu_s;
    }
    std::snprintf(buf, sizeof(buf), " total %.3f s\n", total_s);
    std::cout << line << buf;
  }
  std::cout << "results: " << out_dir << "/ (summary.json"
            << (wrote_rows ? ", trajectories.csv, events.jsonl" : "")
            << (a.inproc ? "" : ", bus.mcap") << (figures ? ", figures/" : "") << ")\n";
}

// One line of a batch to its worker: "run SEED STRATEGY OUT MEMORY_IN MEMORY_OUT".
struct WorkerEpisode {
  std::uint64_t seed = 0;
  std::string strategy, out_dir, memory_in, memory_out;
};

WorkerEpisode parse_worker_line(const std::string& line) {
  std::istringstream in(line);
  std::string verb, seed, extra;
  WorkerEpisode e;
  in >> verb >> seed >> e.strategy >> e.out_dir >> e.memory_in >> e.memory_out;
  std::size_t used = 0;
  try {
    e.seed = std::stoull(seed, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (verb != "run" || e.memory_out.empty() || (in >> extra) || used == 0 || used != seed.size() ||
      seed[0] == '-') {
    throw std::invalid_argument("'" + line.substr(0, 200) +
                                "': expected 'run SEED STRATEGY OUT MEMORY_IN MEMORY_OUT'");
  }
  for (std::string* dir : {&e.memory_in, &e.memory_out}) {
    if (*dir == "-") dir->clear();
  }
  return e;
}

// run --episodes-from-stdin: a DDS batch's worker, one episode per line on its channel, all
// on the processes it keeps (ReusedProcesses).
int worker_command(const RunArgs& a, const er::Scenario& s, const std::string& out_dir,
                   const std::function<bool()>& interrupted) {
  er::ReusedProcesses reuse(out_dir + "/logs");
  herding_dds::LineChannel channel(STDIN_FILENO);
  const std::string security_dir = er::prepare_security(a.security, s);
  for (;;) {
    const auto line = channel.next_line(interrupted);
    if (!line) return 0;
    WorkerEpisode e;
    er::EpisodePlan plan;
    try {
      e = parse_worker_line(*line);
      er::EpisodeRequest request = episode_request(a);
      request.seed = e.seed;
      request.strategy = e.strategy;
      request.strategy_option = "STRATEGY";
      request.memory_load_dir = e.memory_in;
      request.memory_save_dir = e.memory_out;
      plan = er::plan_episode(s, request);
    } catch (const std::exception& ex) {
      std::cerr << "experiment_runner worker: " << ex.what() << "\n";
      channel.send(std::string("error ") + ex.what());
      return 2;
    }
    er::DdsEpisodeOptions o;
    o.out_dir = e.out_dir;
    o.interrupted = interrupted;
    o.verbose = true;  // into the worker's log
    o.security_dir = security_dir;
    const er::EpisodeResult r = er::run_dds_episode(plan, o, &reuse);
    std::cerr << "experiment_runner worker: " << e.strategy << " seed " << e.seed << ": "
              << er::to_string(r.outcome) << ", wall " << r.wall_time_s << " s (start-up "
              << r.startup_s << " s, process sets " << reuse.sets_started() << ")\n";
    channel.send("done " + e.out_dir);
    if (r.outcome == er::Outcome::kInterrupted) return 130;
  }
}

// A dense flock's bus heartbeats every 100 ms (dds_heartbeat.hpp), said unless quiet.
void note_dds_heartbeat(const er::Scenario& s, bool quiet) {
  const int ms = er::choose_dds_heartbeat(s.robots.size());
  if (quiet || ms != er::kDenseFlockHeartbeatMs) return;
  std::cerr << "experiment_runner: " << s.robots.size() << " robots: the bus heartbeats every "
            << ms << " ms (" << herding_dds::kHeartbeatEnv << " sets it)\n";
}

int run_command(const RunArgs& a, const std::function<bool()>& interrupted) {
  const er::Scenario s = er::load_scenario(a.scenario_path);  // throws before anything starts
  const std::string out_dir = a.out_dir.empty() ? "results/" + s.name : a.out_dir;
  if (a.episodes_from_stdin) {
    if (a.inproc || a.realtime || a.rate_factor > 0 || !a.live.empty()) {
      throw CLI::ValidationError("--episodes-from-stdin", "runs lockstep DDS episodes only");
    }
    return worker_command(a, s, out_dir, interrupted);
  }
  std::optional<herding_live::ListenAddress> live;
  if (!a.live.empty()) {
    try {
      live = herding_live::parse_listen_address(a.live, a.live_allow_remote);
    } catch (const std::invalid_argument& e) {  // a bad command line, said as CLI11 would
      std::cerr << "experiment_runner: " << e.what() << "\n";
      return herding_cli::kBadCommandLine;
    }
  }
  const er::EpisodePlan plan = er::plan_episode(s, episode_request(a));  // the one resolution
  er::EpisodeResult r;
  if (a.inproc) {
    er::InprocEpisodeOptions o;
    o.out_dir = out_dir;
    o.write_trajectories = !a.no_traj;
    o.trajectories_on_failure_only = a.traj_on_failure;
    // The episode polls this once per tick, the first time as its loop begins: that is
    // announced (as the DDS run announces its started children), so whoever watches the
    // log (a user, test_run_cli's Ctrl-C test) knows the episode is running. The flag is
    // read before the line is written, so a Ctrl-C sent on seeing the line always lands
    // after the first tick.
    bool announced = false;
    o.interrupted = [&] {
      const bool stop = interrupted();
      if (!announced && !a.quiet) std::cerr << "experiment_runner: in-process episode running\n";
      announced = true;
      return stop;
    };
    r = er::run_inproc_episode(plan, o);
  } else {
    note_dds_heartbeat(s, a.quiet);
    er::DdsEpisodeOptions o;
    o.out_dir = out_dir;
    o.interrupted = interrupted;
    o.verbose = !a.quiet;
    o.security_dir = er::prepare_security(a.security, s);
    o.live = live;
    o.live_wait = a.live_wait;
    r = er::run_dds_episode(plan, o);
  }
  bool figures = false;  // named in the summary only once they exist
  // Figures are drawn from trajectories.csv: none without it (a DDS run always writes it).
  const bool wrote_rows =
      !a.inproc || (!a.no_traj && !(a.traj_on_failure && r.outcome == er::Outcome::kSuccess));
  if (!a.no_figures && r.outcome != er::Outcome::kError && !a.no_traj && wrote_rows) {
    figures = er::ResultWriter(out_dir).plot(er::find_plot_script("plot_episode.py"));
  }
  if (!a.quiet) print_run_summary(r, a, out_dir, figures, wrote_rows);
  return exit_code(r.outcome);
}

// The bus configs' processes join, said first: secured (each command presents its identity)
// or not. Returns the prefix of a role's command line.
std::function<std::string(const std::string&)> print_bus(const std::string& security_dir) {
  const int domain = static_cast<int>(herding_dds::domain_id_from_environment());
  if (security_dir.empty()) {
    std::cout << "# bus: ROS_DOMAIN_ID " << domain
              << ", UNSECURED (--insecure): any participant on the domain may write any topic "
                 "(docs/reliability.md)\n";
    return [](const std::string&) { return std::string(); };
  }
  std::cout << "# bus: ROS_DOMAIN_ID " << domain << ", DDS Security with the credentials in "
            << security_dir
            << " (docs/reliability.md): each process presents its identity; a process without "
               "them cannot join\n";
  return [security_dir](const std::string& role) {
    return std::string(herding_dds::kSecurityDirEnv) + "=" + er::shell_quote(security_dir) + " " +
           herding_dds::kIdentityEnv + "=" + role + " ";
  };
}

int configs_command(const ConfigsArgs& a) {
  er::EpisodeRequest request;
  if (a.seed_given) request.seed = a.seed;
  request.strategy = a.strategy;
  // Recorded by `record --scenario`, which starts the world once it has matched every process
  // (the world waits for its START) and the agents wait for its readers, as in a runner's own
  // DDS episode: the recording has the run from tick 0 (issue 28).
  request.recorded = true;
  const er::EpisodePlan plan = er::plan_episode(er::load_scenario(a.scenario), request);
  const er::Scenario& s = plan.scenario;
  const auto texts = er::ProcessConfigs::make(plan);
  const std::filesystem::path out = std::filesystem::absolute(a.out).lexically_normal();
  const auto paths = texts.write(out.string());
  const std::string security_dir = er::prepare_security(a.security, s);
  // Runnable as printed: the agents are not on PATH (lib/herding_agents/), so full paths.
  auto program = [](const char* package, const char* exe) {
    const std::string path = er::find_executable(package, exe);
    return path.empty() ? std::string(exe) : path;
  };
  const std::string dog_agent = program("herding_agents", "dog_agent");
  const std::string recording = (out / "bus.mcap").string();
  std::cout << "wrote " << paths.size() << " files to " << a.out << "/\n";
  const auto as = print_bus(security_dir);
  std::cout << "# first the recorder, for judge: the world waits for it to start, and it stops "
               "when the world ends\n"
            << as("runner") << self_exe() << " record " << recording << " --scenario "
            << std::filesystem::absolute(a.scenario).string() << "\n"
            << "# the simulated world (with a real fleet, robot_bridge instead: "
               "docs/robot_bridge.md); it stops at the time limit\n"
            << as("world") << program("ode_world", "ode_world") << " --config " << paths[0] << "\n"
            << "# one process per dog; every agent exits when the world has ended\n";
  for (const auto* d : s.dogs_list()) {
    std::cout << as("dog_" + std::to_string(d->id)) << dog_agent << " --config " << paths[2]
              << " --robot-id " << d->id << " --exit-with-world"
              << (d->present_at_start ? "" : "   # joins later: start it then") << "\n";
  }
  std::string sheep_ids;
  for (const auto* sh : s.sheep_list())
    sheep_ids += (sheep_ids.empty() ? "" : ",") + std::to_string(sh->id);
  std::cout << "# all sheep in one process\n"
            << as("sheep") << program("herding_agents", "sheep_agent") << " --config " << paths[3]
            << " --robot-ids " << sheep_ids << " --exit-with-world\n"
            << "# then the outcome, summary and figures, by the scenario's rules\n"
            << self_exe() << " judge " << recording << " --scenario "
            << std::filesystem::absolute(a.scenario).string() << " --seed " << plan.seeds.episode
            << " --strategy " << plan.strategy.name << " --out " << out.string() << "\n";
  if (!s.events.empty()) {
    std::cout << "# " << s.events.size()
              << " timed event(s) of the scenario: communication and sensor faults are in "
                 "the agent files; failures, revivals and spawns are sent by "
                 "experiment_runner run, not by these processes\n";
  }
  return 0;
}

int record_command(const RecordArgs& a, const std::function<bool()>& interrupted) {
  std::optional<std::set<std::uint32_t>> dogs_at_start;
  if (!a.scenario.empty()) {
    const er::Scenario s = er::load_scenario(a.scenario);
    dogs_at_start.emplace();
    for (const auto* d : s.dogs_list()) {
      if (d->present_at_start) dogs_at_start->insert(d->id);
    }
  }
  const er::HandRunRecording r =
      er::record_hand_run(a.recording, dogs_at_start, interrupted,
                          [](const std::string& line) { std::cerr << "record: " << line << "\n"; });
  return r.world_ended ? 0 : 130;
}

int judge_command(JudgeArgs a) {
  a.options.figures = !a.no_figures;
  try {
    return exit_code(er::judge_command(a.options));
  } catch (const er::RecordingError& e) {
    std::cerr << "experiment_runner judge: " << e.what() << "\n";
    return 2;
  }
}

// --shard i/n into o; false (after saying why) if it is not 0 <= i < n.
bool parse_shard(const std::string& shard, er::BatchOptions& o) {
  const auto slash = shard.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    o.shard_index = std::stoi(shard.substr(0, slash));
    o.shard_count = std::stoi(shard.substr(slash + 1));
  } catch (const std::exception&) {
    std::cerr << "--shard: expected i/n, got '" << shard << "'\n";
    return false;
  }
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
    std::cerr << "--shard: need 0 <= i < n, got " << shard << "\n";
    return false;
  }
  return true;
}

int batch_command(const BatchArgs& a, const std::function<bool()>& interrupted) {
  const er::Scenario s = er::load_scenario(a.scenario);
  er::BatchOptions o;
  o.scenario_path = std::filesystem::absolute(a.scenario).string();
  o.out_dir = a.out.empty() ? "results/batch_" + s.name : a.out;
  // "all": every dog strategy registered once the scenario (and its plugins) loaded, so a
  // new strategy joins the tables without editing the command.
  o.strategies = a.strategies == "all"
                     ? immune_core::StrategyRegistry::instance().dog_strategy_names()
                     : split_list(a.strategies);
  if (o.strategies.empty()) throw CLI::ValidationError("--strategies", "no strategy given");
  for (const auto& st : o.strategies) er::check_dog_strategy(s, st, "--strategies");
  o.carry_memory = a.carry_memory;
  if (a.carry_memory > 0) er::check_has_memory_base(s, o.strategies, "--carry-memory");
  o.keep = a.keep;
  o.episode_figures = !a.no_figures;
  o.seeds = a.seeds;
  o.first_seed = a.first;
  o.jobs = a.jobs;
  if (!parse_shard(a.shard, o)) return 2;
  o.inproc = !a.dds;
  o.reuse_processes = !a.fresh_processes;
  // Made once here, not by each parallel episode.
  if (a.dds) o.security_dir = er::prepare_security(a.security, s);
  if (a.dds) note_dds_heartbeat(s, false);  // before the workers start: they inherit it
  o.engine = a.engine;
  o.start_jitter_m = a.jitter_m;
  o.self_exe = self_exe();
  o.interrupted = interrupted;
  const auto rep = er::run_batch(o);
  std::cout << "batch: " << rep.planned << " episodes in this shard, " << rep.skipped
            << " already done, " << rep.ran << " run, " << rep.failed_to_run << " without result, "
            << er::duration_text(rep.wall_time_s) << " wall\n";
  if (rep.interrupted) {
    std::cout << "interrupted: rerun the same command to resume\n";
    return 130;
  }
  const auto res = er::merge_batches({o.out_dir}, o.out_dir);
  std::cout << er::results_table_markdown(res);
  // Only files that were written are named.
  const bool figure =
      !a.no_figures && er::run_plot_script(er::find_plot_script("plot_batch.py"), o.out_dir);
  std::cout << "table: " << o.out_dir << "/table.md"
            << (figure ? ", figure: " + o.out_dir + "/comparison.png" : std::string()) << "\n";
  return rep.failed_to_run > 0 ? 3 : 0;
}

int merge_command(const MergeArgs& a) {
  const std::string out = a.out.empty() ? a.dirs.front() : a.out;
  const auto res = er::merge_batches(a.dirs, out);
  std::cout << er::results_table_markdown(res);
  if (!a.no_figures) er::run_plot_script(er::find_plot_script("plot_batch.py"), out);
  return 0;
}

// experiment_runner slurm: its command line, then the scripts (docs/scenarios.md).
struct SlurmArgs {
  er::SlurmJobOptions options;
  std::string scenario, strategies = "immune,greedy,strombom";
  bool dds = false, submit = false, no_figures = false;
};

CLI::App* add_slurm_command(CLI::App& app, SlurmArgs& a) {
  a.options.batch.seeds = 10;
  auto* slurm = app.add_subcommand(
      "slurm",
      "write a batch as a Slurm array job (one shard per task, results in a shared folder) and "
      "a merge job that depends on it; --submit submits both");
  slurm->add_option("scenario", a.scenario, "scenario YAML")->required();
  slurm->add_option("--seeds", a.options.batch.seeds, "number of seeds per strategy")->required();
  slurm->add_option("--first-seed", a.options.batch.first_seed, "first seed");
  slurm->add_option("--strategies", a.strategies, "comma-separated dog strategies");
  slurm->add_option("--shards", a.options.shards, "array tasks (shards of the batch)")->required();
  slurm->add_option("--jobs,-j", a.options.batch.jobs, "episodes in parallel per task (its CPUs)")
      ->check(CLI::Range(1, 256));
  slurm->add_option("--out", a.options.batch.out_dir, "shared folder every node sees")->required();
  slurm->add_option("--engine", a.options.batch.engine, "in-process engine override: ode or point")
      ->check(CLI::IsMember({"ode", "point"}))
      ->default_str("the scenario's");
  slurm
      ->add_option("--start-jitter-m", a.options.batch.start_jitter_m,
                   "override episode.start_jitter_m")
      ->check(CLI::Range(0.0, 1.0))
      ->default_str("episode.start_jitter_m");
  slurm->add_flag("--dds", a.dds, "DDS episodes (each node's loopback; default: in-process)");
  slurm->add_option("--domain-base", a.options.dds_domain_base,
                    "--dds: first ROS_DOMAIN_ID of a node's tasks");
  slurm->add_option("--lock-dir", a.options.lock_dir, "--dds: node-local folder for domain locks");
  slurm->add_option("--partition", a.options.partition, "#SBATCH --partition");
  slurm->add_option("--time", a.options.time_limit, "#SBATCH --time per task, e.g. 01:00:00");
  slurm
      ->add_option("--setup", a.options.setup_script,
                   "script every job sources first (none if the runner has no install tree)")
      ->default_str("install/setup.bash of this runner's install tree");
  slurm->add_flag("--no-figures", a.no_figures, "merge without plot_batch.py");
  slurm->add_flag("--submit", a.submit, "run the written submit.sh (sbatch both jobs)");
  return slurm;
}

int slurm_command(SlurmArgs a) {
  er::SlurmJobOptions& o = a.options;
  o.batch.scenario_path = std::filesystem::absolute(a.scenario).string();
  o.batch.out_dir = std::filesystem::absolute(o.batch.out_dir).string();
  o.batch.strategies = split_list(a.strategies);
  const er::Scenario s = er::load_scenario(a.scenario);  // fails here, not on the cluster
  for (const auto& st : o.batch.strategies) er::check_dog_strategy(s, st, "--strategies");
  o.batch.inproc = !a.dds;
  o.batch.self_exe = self_exe();
  o.merge_figures = !a.no_figures;
  const auto install_setup =
      std::filesystem::path(o.batch.self_exe).parent_path().parent_path().parent_path() /
      "setup.bash";
  if (o.setup_script.empty() && std::filesystem::exists(install_setup))
    o.setup_script = install_setup.string();
  std::optional<er::SlurmJob> job;
  try {
    job = er::SlurmJob::make(o);
  } catch (const std::invalid_argument& e) {
    std::cerr << "experiment_runner slurm: " << e.what() << "\n";
    return 2;
  }
  const std::string submit = job->write();
  std::cout << "wrote " << job->slurm_dir() << "/batch.sbatch (" << o.shards
            << " array tasks), merge.sbatch, submit.sh\n";
  if (!a.submit) {
    std::cout << "submit with: " << submit << "\n";
    return 0;
  }
  return std::system(er::shell_quote(submit).c_str()) == 0 ? 0 : 3;
}

// The program; main() turns an exception it lets through (command-line or signal set-up)
// into a message and exit code 4 instead of std::terminate.
int run_main(int argc, char** argv) {
  // A batch's episode run: stop (SIGTERM, an orderly stop) when the batch runner dies.
  herding_dds::exit_with_parent();
  // First, before any thread or DDS entity: Ctrl-C becomes an orderly stop.
  herding_dds::ShutdownSignal shutdown;
  auto interrupted = [&] { return shutdown.requested(); };

  CLI::App app{"experiment_runner: run herding scenarios, batches of them, and merge results"};
  app.require_subcommand(1);
  RunArgs run_args;
  BatchArgs batch_args;
  ConfigsArgs configs_args;
  MergeArgs merge_args;
  ParityArgs parity_args;
  SlurmArgs slurm_args;
  JudgeArgs judge_args;
  RecordArgs record_args;
  auto* run = add_run_command(app, run_args);
  auto* batch = add_batch_command(app, batch_args);
  auto* configs = add_configs_command(app, configs_args);
  auto* merge = add_merge_command(app, merge_args);
  auto* parity = add_parity_command(app, parity_args);
  auto* slurm = add_slurm_command(app, slurm_args);
  auto* record = add_record_command(app, record_args);
  auto* judge = add_judge_command(app, judge_args);
  if (const auto rc = herding_cli::parse(app, argc, argv)) return *rc;
  if (judge->count("--seed") > 0) judge_args.options.seed = judge_args.seed;
  run_args.seed_given = run->count("--seed") > 0;
  configs_args.seed_given = configs->count("--seed") > 0;

  try {
    if (*run) return run_command(run_args, interrupted);
    if (*configs) return configs_command(configs_args);
    if (*batch) return batch_command(batch_args, interrupted);
    if (*parity) {
      const ParityArgs& a = parity_args;
      return run_parity(a.scenario, a.strategies, a.seeds, a.first, a.jitter_m, a.out, a.security,
                        interrupted);
    }
    if (*merge) return merge_command(merge_args);
    if (*slurm) return slurm_command(slurm_args);
    if (*record) return record_command(record_args, interrupted);
    if (*judge) return judge_command(judge_args);
  } catch (const er::BatchMismatchError& e) {
    std::cerr << "experiment_runner: " << e.what() << "\n";
    return 2;
  } catch (const er::ScenarioError& e) {
    std::cerr << "scenario error: " << e.what() << "\nnothing was started.\n";
    return 2;
  } catch (const er::StrategyChoiceError& e) {
    std::cerr << "experiment_runner: " << e.what() << "\nnothing was started.\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "experiment_runner: " << e.what() << "\n";
    return 4;
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  return herding_cli::guarded_main("experiment_runner", run_main, argc, argv, 4);
}
