// Monte Carlo over seeds x strategies. Each episode is its own child process
// (`experiment_runner run ... --quiet`), J at a time, writing DIR/episodes/<strategy>/seed_<n>/
// summary.json; an episode whose summary.json holds a result (any outcome but "interrupted")
// is skipped, so an interrupted batch resumes where it stopped. `--shard i/n` takes every n-th
// episode from the i-th (0-based), so a Slurm array or GNU parallel spreads one batch over
// machines; merge_batches() combines shard folders.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace experiment_runner {

struct WilsonInterval {
  double low = 0.0, high = 0.0;
};
// 95% Wilson score interval of k successes in n trials (z = 1.959964).
WilsonInterval wilson_interval(std::size_t successes, std::size_t trials, double z = 1.959964);
// Linear-interpolated quantile (q in [0,1]) of unsorted values; NaN for none.
double quantile(std::vector<double> values, double q);

struct BatchOptions {
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> strategies;
  std::uint64_t first_seed = 1;
  std::uint64_t seeds = 10;
  int jobs = 1;
  int shard_index = 0, shard_count = 1;
  bool inproc = true;             // in-process episodes (fast); false: DDS processes
  std::string engine;             // inproc engine override ("ode" / "point"); empty: scenario's
  double start_jitter_m = -1.0;   // >= 0: passed to every episode
  std::string self_exe;           // the experiment_runner executable
  std::function<bool()> interrupted = [] { return false; };
  bool progress = true;
};

struct BatchReport {
  std::size_t planned = 0, skipped = 0, ran = 0, failed_to_run = 0;
  bool interrupted = false;
  double wall_time_s = 0.0;
};

BatchReport run_batch(const BatchOptions& options);

// Reads every DIR/episodes/*/seed_*/summary.json below `dirs`, writes into out_dir:
// results.json (per strategy statistics), table.md, table.csv, episodes.csv; returns the
// results JSON. Throws std::runtime_error if no episode is found.
nlohmann::json merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir);
// The markdown table of merge_batches' results.
std::string results_table_markdown(const nlohmann::json& results);

}  // namespace experiment_runner
