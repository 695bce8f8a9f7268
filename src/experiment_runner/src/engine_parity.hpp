// Whether the in-process engine gives the deployed system's results: one scenario seed run by
// run_inproc_episode (ODE) and by run_dds_episode (separate processes, lockstep), and their
// results compared field by field. Both run the same World library and the same controllers
// on the same inputs in the same order, and ODE is deterministic for a given build (no
// threads, its RNG seeded per world), so the expected agreement is exact: equal outcome, time
// to herd, entry times, per-dog paths and allocation switches, and equal trajectory rows.
// Any difference is a divergence between the engines, not noise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dds_episode.hpp"
#include "herding_scenario/scenario.hpp"

namespace experiment_runner {

// The runner speaks the scenario library's vocabulary: Scenario, EpisodePlan, Placement, ...
using namespace herding_scenario;  // NOLINT(google-build-using-namespace)

struct ParityResult {
  std::uint64_t seed = 0;
  std::string strategy;
  Outcome inproc = Outcome::kError, dds = Outcome::kError;
  std::vector<std::string> differences;  // empty: the engines agree
  bool agree() const { return differences.empty(); }
};

// Differences between two episode folders' summary.json and trajectories.csv, ignoring what
// describes the run rather than the episode (mode, engine, wall and CPU times). Each reads
// "<file>: <field>: <a> vs <b>"; at most `limit` of them.
std::vector<std::string> compare_episode_results(const std::string& dir_a, const std::string& dir_b,
                                                 std::size_t limit = 20);

// Whether a fault (not the herding) ended an episode: error, child_failed, interrupted.
bool ended_by_fault(Outcome outcome);

// An episode a fault ended is compared by how it ended, which must be the same in both
// engines (issue 28's one fault model): the outcome (and so the exit code), the reason, and
// `degraded` with what degraded it, and whether each counted the ending fault in `faults`.
// Not its trajectories: over DDS the other processes run on until the runner has seen the
// fault (a process's exit is polled every 50 ms), in process nothing runs after it.
std::vector<std::string> compare_fault_endings(const std::string& dir_a, const std::string& dir_b);

// Runs the planned episode in both engines (physics in process, lockstep over DDS: the plan's
// engine and clock mode are set so) under `out_dir`/<strategy>_seed<N>/{inproc,dds}. `dds`
// supplies executables and timeouts.
ParityResult check_engine_parity(const EpisodePlan& plan, const std::string& out_dir,
                                 const DdsEpisodeOptions& dds);

}  // namespace experiment_runner
