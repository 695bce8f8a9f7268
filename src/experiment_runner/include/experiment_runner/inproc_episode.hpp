// One episode in one process, without DDS: ode_world's World library (engine "ode") or a
// kinematic point-robot world (engine "point", holonomic, no physics: for fast Monte Carlo),
// stepped in lockstep with immune_core's dog strategies and sheep models. Same scenario, same
// judging (EpisodeMonitor) and the same result files as a DDS episode, minus bus.mcap.
// Perception (range, noise, dropout), comm-loss windows (dropped peer signals) and timed
// events (fail, revive, spawn, despawn) are applied here as the agents apply them.
#pragma once

#include <functional>
#include <string>

#include "experiment_runner/dds_episode.hpp"

namespace experiment_runner {

struct InprocEpisodeOptions {
  EpisodeOptions episode;
  std::string out_dir;
  std::string engine;  // empty: the scenario's episode.engine
  bool write_trajectories = true;  // false: summary.json only (batch)
  std::function<bool()> interrupted = [] { return false; };
};

// False when the package was built without immune_core/ode_world (then run_inproc_episode
// returns outcome error saying so).
bool inproc_available();

EpisodeResult run_inproc_episode(const Scenario& scenario, const InprocEpisodeOptions& options);

}  // namespace experiment_runner
