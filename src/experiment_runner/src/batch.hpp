// Monte Carlo over seeds x strategies. Each episode is its own child process
// (`experiment_runner run ... --quiet`), J at a time, writing DIR/episodes/<strategy>/seed_<n>/
// summary.json; an episode whose summary.json holds a herding result (outcome success or
// time_limit) is skipped, so an interrupted batch resumes where it stopped and episodes that
// ended without a result (interrupted, error, child_failed) run again. DIR/batch.json records
// what the results depend on (batch_manifest()); resuming into a folder whose batch.json differs
// is a BatchMismatchError. `--shard i/n` takes every n-th episode from the i-th (0-based), so a
// Slurm array or GNU parallel spreads one batch over machines; merge_batches() combines shard
// folders.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "herding_scenario/scenario.hpp"
#include "herding_stats/intervals.hpp"

namespace experiment_runner {

// The runner speaks the scenario library's vocabulary: Scenario, EpisodePlan, Placement, ...
using namespace herding_scenario;  // NOLINT(google-build-using-namespace)

// The batch tables' statistics (herding_stats): one definition for every study.
using herding_stats::mean_interval;
using herding_stats::MeanInterval;
using herding_stats::median_interval;
using herding_stats::MedianInterval;
using herding_stats::quantile;
using herding_stats::wilson_interval;
using herding_stats::WilsonInterval;

struct BatchOptions {
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> strategies;
  std::uint64_t first_seed = 1;
  std::uint64_t seeds = 10;
  int jobs = 1;
  int shard_index = 0, shard_count = 1;
  bool inproc = true;  // in-process episodes (fast); false: DDS processes
  // DDS: each job keeps one world and set of agents across its episodes (ReusedProcesses,
  // dds_episode.hpp); false: new processes per episode.
  bool reuse_processes = true;
  std::string security_dir;      // DDS episodes: --secure this folder; empty: --insecure
  std::string engine;            // inproc engine override ("ode" / "point"); empty: scenario's
  double start_jitter_m = -1.0;  // >= 0: passed to every episode
  std::string self_exe;          // the experiment_runner executable
  std::function<bool()> interrupted = [] { return false; };
  bool progress = true;
  // > 0: seeds run in sequences of this many per strategy (first_seed.., then the next K, ...);
  // each episode but a sequence's first loads the memory base its predecessor saved
  // (episodes/<strategy>/seed_<n>/memory/), so the sequence learns in order.
  std::uint64_t carry_memory = 0;
  // Which episodes keep trajectories.csv, events.jsonl and figures/: "none", "failed" (every
  // outcome but success: rerun with trajectories) or "all".
  std::string keep = "none";
  bool episode_figures = true;  // kept episodes get plot_episode.py's figures (--no-figures: none)
};

// Throws StrategyChoiceError naming `option` for a strategy without a memory base.
void check_has_memory_base(const Scenario& s, const std::vector<std::string>& strategies,
                           const std::string& option);

struct BatchReport {
  std::size_t planned = 0, skipped = 0, ran = 0, failed_to_run = 0;
  bool interrupted = false;
  double wall_time_s = 0.0;
};

// Batch folders (or their settings) that do not belong together; what() names the field and
// both values. Nothing was run or written.
class BatchMismatchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// DIR/batch.json: what a batch folder's results depend on, beyond seed and strategy: scenario
// name and a hash of the scenario file's content (and of its robot URDF, if it names one),
// mode (inproc/dds), engine, start jitter, the teams' parameters, and the code: a hash of each
// plugin library and of the workspace build (the runner's libraries and executable, and over
// DDS the world's and agents' executables; fingerprint.hpp). Not seeds, shard, jobs or
// strategies, which differ between shards and resumed runs of one batch. Throws ScenarioError
// for a bad scenario.
nlohmann::json batch_manifest(const BatchOptions& options);

// Throws BatchMismatchError (before anything runs) if out_dir/batch.json differs from
// batch_manifest(options), naming the first field that differs (a rebuilt plugin: its
// file name under "plugins"); writes it if absent.
BatchReport run_batch(const BatchOptions& options);

// Reads every DIR/episodes/*/seed_*/summary.json below `dirs`, writes into out_dir:
// results.json (per strategy statistics), table.md, table.csv, episodes.csv; returns the
// results JSON. Episodes without a herding result (interrupted, error, child_failed) are left
// out of the statistics and counted per strategy as failed_runs (also on stderr). Throws
// BatchMismatchError if two folders' batch.json differ (a folder without one, from an older
// version, merges with a warning), std::runtime_error if no episode is found.
nlohmann::json merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir);
// The markdown table of merge_batches' results.
std::string results_table_markdown(const nlohmann::json& results);

}  // namespace experiment_runner
