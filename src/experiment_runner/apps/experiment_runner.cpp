// experiment_runner run|batch|merge: scenarios -> episodes -> results (docs/scenarios.md).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>

#include "experiment_runner/batch.hpp"
#include "experiment_runner/dds_episode.hpp"
#include "experiment_runner/engine_parity.hpp"
#include "experiment_runner/inproc_episode.hpp"
#include "experiment_runner/process_configs.hpp"
#include "experiment_runner/result_writer.hpp"
#include "experiment_runner/scenario.hpp"
#include "herding_dds/shutdown.hpp"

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
               const std::function<bool()>& interrupted) {
  er::Scenario s = er::load_scenario(scenario_path);
  if (jitter_m >= 0) s.start_jitter_m = jitter_m;
  std::vector<std::string> strategies = split_list(strategies_text);
  if (strategies.empty()) strategies.push_back(s.dogs.strategy);
  for (const auto& st : strategies) er::check_dog_strategy(s, st, "--strategies");
  if (out.empty()) out = "results/parity_" + s.name;
  er::DdsEpisodeOptions dds;
  dds.verbose = false;
  dds.interrupted = interrupted;
  std::size_t agreed = 0, total = 0;
  for (const auto& st : strategies) {
    for (std::uint64_t seed = first_seed; seed < first_seed + seeds; ++seed) {
      if (interrupted()) return 130;
      const er::ParityResult r = er::check_engine_parity(s, seed, st, out, dds);
      ++total;
      std::cout << st << " seed " << seed << ": in-process " << er::to_string(r.inproc) << ", DDS "
                << er::to_string(r.dds) << ": " << (r.agree() ? "identical" : "DIFFERENT") << "\n";
      for (const auto& d : r.differences) std::cout << "  " << d << "\n";
      if (r.agree()) ++agreed;
    }
  }
  std::cout << agreed << " of " << total << " episodes identical in both engines (" << out
            << "/)\n";
  return agreed == total ? 0 : 1;
}

// The program; main() turns an exception it lets through (command-line or signal set-up)
// into a message and exit code 4 instead of std::terminate.
int run_main(int argc, char** argv) {
  // First, before any thread or DDS entity: Ctrl-C becomes an orderly stop.
  herding_dds::ShutdownSignal shutdown;
  auto interrupted = [&] { return shutdown.requested(); };

  CLI::App app{"experiment_runner: run herding scenarios, batches of them, and merge results"};
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "run one episode of a scenario");
  std::string scenario_path, out_dir, strategy, engine;
  std::uint64_t seed = 0;
  bool realtime = false, inproc = false, quiet = false, no_figures = false, no_traj = false;
  run->add_option("scenario", scenario_path, "scenario YAML (scenarios/*.yaml)")->required();
  run->add_option("--seed", seed, "random seed (default: the scenario's)");
  run->add_option("--strategy", strategy,
                  "dog strategy: immune, immune-dynamic, greedy, strombom, ...");
  run->add_option("--out", out_dir, "output folder (default results/<scenario>)");
  run->add_flag("--realtime", realtime, "world steps on the wall clock instead of lockstep (DDS)");
  run->add_flag("--inproc", inproc, "one process: ode_world library + immune_core, no DDS");
  run->add_option("--engine", engine, "in-process engine: ode (physics) or point (kinematic)")
      ->check(CLI::IsMember({"ode", "point"}));
  double jitter_m = -1.0;
  run->add_option("--start-jitter-m", jitter_m,
                  "override episode.start_jitter_m (random shift of fixed start poses per seed)")
      ->check(CLI::Range(0.0, 1.0));
  run->add_flag("--quiet", quiet, "no summary on stdout (batch children)");
  run->add_flag("--no-figures", no_figures, "skip plot_episode.py");
  run->add_flag("--no-trajectories", no_traj, "in-process: write summary.json only");

  auto* batch =
      app.add_subcommand("batch", "Monte Carlo: seeds x strategies, resumable, shardable");
  std::string b_scenario, b_out, b_strategies = "immune,greedy,strombom", b_shard = "0/1", b_engine;
  std::uint64_t b_seeds = 10, b_first = 1;
  int b_jobs = 1;
  bool b_dds = false, b_no_fig = false;
  double b_jitter_m = -1.0;
  batch->add_option("--start-jitter-m", b_jitter_m, "override episode.start_jitter_m")
      ->check(CLI::Range(0.0, 1.0));
  batch->add_option("scenario", b_scenario, "scenario YAML")->required();
  batch->add_option("--seeds", b_seeds, "number of seeds per strategy")->required();
  batch->add_option("--first-seed", b_first, "first seed (default 1)");
  batch->add_option("--strategies", b_strategies, "comma-separated dog strategies");
  batch->add_option("--jobs,-j", b_jobs, "episodes in parallel")->check(CLI::Range(1, 256));
  batch->add_option("--shard", b_shard, "i/n: run every n-th episode starting at i (0-based)");
  batch->add_option("--out", b_out, "output folder (default results/batch_<scenario>)");
  batch->add_option("--engine", b_engine, "in-process engine override: ode or point")
      ->check(CLI::IsMember({"ode", "point"}));
  batch->add_flag("--dds", b_dds, "run episodes as DDS processes (default: in-process)");
  batch->add_flag("--no-figures", b_no_fig, "skip plot_batch.py");

  auto* configs = app.add_subcommand(
      "configs",
      "write a scenario's process configurations and print the command that starts each "
      "process, to run them by hand (on robots, with robot_bridge in the world's place)");
  std::string c_scenario, c_out, c_strategy;
  std::uint64_t c_seed = 0;
  configs->add_option("scenario", c_scenario, "scenario YAML")->required();
  configs
      ->add_option("--out", c_out, "folder for world.yaml, world_model.yaml, dogs.yaml, sheep.yaml")
      ->required();
  configs->add_option("--seed", c_seed, "random seed (default: the scenario's)");
  configs->add_option("--strategy", c_strategy, "dog strategy (default: the scenario's)");

  auto* merge = app.add_subcommand("merge", "combine batch (shard) folders into one table");
  std::vector<std::string> m_dirs;
  std::string m_out;
  bool m_no_fig = false;
  merge->add_option("dirs", m_dirs, "batch output folders")->required();
  merge->add_option("--out", m_out, "output folder (default: the first folder)");
  merge->add_flag("--no-figures", m_no_fig, "skip plot_batch.py");

  auto* parity = app.add_subcommand(
      "parity",
      "run seeds in process and over DDS lockstep and compare the results field by field "
      "(exit 1 if any differ): is the in-process engine the deployed system?");
  std::string p_scenario, p_strategies, p_out;
  std::uint64_t p_seeds = 3, p_first = 1;
  double p_jitter_m = -1.0;
  parity->add_option("scenario", p_scenario, "scenario YAML")->required();
  parity->add_option("--seeds", p_seeds, "number of seeds per strategy (default 3)");
  parity->add_option("--first-seed", p_first, "first seed (default 1)");
  parity->add_option("--strategies", p_strategies,
                     "comma-separated dog strategies (default: the scenario's)");
  parity->add_option("--start-jitter-m", p_jitter_m, "override episode.start_jitter_m")
      ->check(CLI::Range(0.0, 1.0));
  parity->add_option("--out", p_out, "output folder (default results/parity_<scenario>)");

  CLI11_PARSE(app, argc, argv);

  try {
    if (*run) {
      er::Scenario s = er::load_scenario(scenario_path);  // throws before anything starts
      if (!strategy.empty()) er::check_dog_strategy(s, strategy, "--strategy");
      if (jitter_m >= 0) s.start_jitter_m = jitter_m;
      if (out_dir.empty()) out_dir = "results/" + s.name;
      er::EpisodeResult r;
      const std::uint64_t the_seed = run->count("--seed") ? seed : s.seed;
      if (inproc) {
        er::InprocEpisodeOptions o;
        o.episode = {the_seed, strategy, realtime};
        o.out_dir = out_dir;
        o.engine = engine;
        o.write_trajectories = !no_traj;
        // The episode polls this once per tick, the first time as its loop begins: that is
        // announced (as the DDS run announces its started children), so whoever watches the
        // log (a user, test_run_cli's Ctrl-C test) knows the episode is running. The flag is
        // read before the line is written, so a Ctrl-C sent on seeing the line always lands
        // after the first tick.
        bool announced = false;
        o.interrupted = [&] {
          const bool stop = interrupted();
          if (!announced && !quiet) std::cerr << "experiment_runner: in-process episode running\n";
          announced = true;
          return stop;
        };
        r = er::run_inproc_episode(s, o);
      } else {
        er::DdsEpisodeOptions o;
        o.episode = {the_seed, strategy, realtime};
        o.out_dir = out_dir;
        o.interrupted = interrupted;
        o.verbose = !quiet;
        r = er::run_dds_episode(s, o);
      }
      if (!no_figures && r.outcome != er::Outcome::kError && !no_traj) {
        er::ResultWriter(out_dir).plot(er::find_plot_script("plot_episode.py"));
      }
      if (!quiet) {
        std::cout << r.report;
        char buf[240];
        if (inproc) {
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
        std::cout << "results: " << out_dir << "/ (summary.json, trajectories.csv, events.jsonl"
                  << (inproc ? "" : ", bus.mcap") << (no_figures ? "" : ", figures/") << ")\n";
      }
      return exit_code(r.outcome);
    }
    if (*configs) {
      const er::Scenario s = er::load_scenario(c_scenario);
      if (!c_strategy.empty()) er::check_dog_strategy(s, c_strategy, "--strategy");
      const std::uint64_t the_seed = configs->count("--seed") ? c_seed : s.seed;
      const auto placements = er::place_robots(s, the_seed);
      const auto texts =
          er::ProcessConfigs::make(s, {the_seed, c_strategy, false, false}, placements);
      const auto paths = texts.write(c_out);
      std::cout << "wrote " << paths.size() << " files to " << c_out << "/\n"
                << "# the simulated world (with a real fleet, robot_bridge instead: "
                   "docs/robot_bridge.md)\n"
                << "ode_world --config " << paths[0] << " --seed " << the_seed << "\n"
                << "# one process per dog\n";
      for (const auto* d : s.dogs_list()) {
        std::cout << "dog_agent --config " << paths[2] << " --robot-id " << d->id
                  << (c_strategy.empty() ? "" : " --strategy " + c_strategy)
                  << (d->present_at_start ? "" : "   # joins later: start it then") << "\n";
      }
      std::string sheep_ids;
      for (const auto* sh : s.sheep_list())
        sheep_ids += (sheep_ids.empty() ? "" : ",") + std::to_string(sh->id);
      std::cout << "# all sheep in one process\n"
                << "sheep_agent --config " << paths[3] << " --robot-ids " << sheep_ids << "\n";
      if (!s.events.empty()) {
        std::cout << "# " << s.events.size()
                  << " timed event(s) of the scenario: communication and sensor faults are in "
                     "the agent files; failures, revivals and spawns are sent by "
                     "experiment_runner run, not by these processes\n";
      }
      return 0;
    }
    if (*batch) {
      const er::Scenario s = er::load_scenario(b_scenario);
      er::BatchOptions o;
      o.scenario_path = std::filesystem::absolute(b_scenario).string();
      o.out_dir = b_out.empty() ? "results/batch_" + s.name : b_out;
      std::stringstream ss(b_strategies);
      for (std::string st; std::getline(ss, st, ',');)
        if (!st.empty()) o.strategies.push_back(st);
      if (o.strategies.empty()) throw CLI::ValidationError("--strategies", "no strategy given");
      for (const auto& st : o.strategies) er::check_dog_strategy(s, st, "--strategies");
      o.seeds = b_seeds;
      o.first_seed = b_first;
      o.jobs = b_jobs;
      const auto slash = b_shard.find('/');
      try {
        if (slash == std::string::npos) throw std::invalid_argument("");
        o.shard_index = std::stoi(b_shard.substr(0, slash));
        o.shard_count = std::stoi(b_shard.substr(slash + 1));
      } catch (const std::exception&) {
        std::cerr << "--shard: expected i/n, got '" << b_shard << "'\n";
        return 2;
      }
      if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
        std::cerr << "--shard: need 0 <= i < n, got " << b_shard << "\n";
        return 2;
      }
      o.inproc = !b_dds;
      o.engine = b_engine;
      o.start_jitter_m = b_jitter_m;
      o.self_exe = self_exe();
      o.interrupted = interrupted;
      const auto rep = er::run_batch(o);
      std::cout << "batch: " << rep.planned << " episodes in this shard, " << rep.skipped
                << " already done, " << rep.ran << " run, " << rep.failed_to_run
                << " without result, " << rep.wall_time_s << " s wall\n";
      if (rep.interrupted) {
        std::cout << "interrupted: rerun the same command to resume\n";
        return 130;
      }
      const auto res = er::merge_batches({o.out_dir}, o.out_dir);
      std::cout << er::results_table_markdown(res);
      if (!b_no_fig) {
        er::run_plot_script(er::find_plot_script("plot_batch.py"), o.out_dir);
      }
      std::cout << "table: " << o.out_dir << "/table.md, figure: " << o.out_dir
                << "/comparison.png\n";
      return rep.failed_to_run > 0 ? 3 : 0;
    }
    if (*parity) {
      return run_parity(p_scenario, p_strategies, p_seeds, p_first, p_jitter_m, p_out, interrupted);
    }
    if (*merge) {
      const std::string out = m_out.empty() ? m_dirs.front() : m_out;
      const auto res = er::merge_batches(m_dirs, out);
      std::cout << er::results_table_markdown(res);
      if (!m_no_fig) {
        er::run_plot_script(er::find_plot_script("plot_batch.py"), out);
      }
      return 0;
    }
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
  try {
    return run_main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "experiment_runner: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "experiment_runner: unknown exception\n";
  }
  return 4;
}
