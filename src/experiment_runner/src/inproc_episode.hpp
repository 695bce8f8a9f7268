// One episode in one process, without DDS: ode_world's World library (engine "ode") or the
// kinematic point world (engine "point", no physics: for fast Monte Carlo), stepped in
// lockstep with the agents' own controllers (herding_control), configured by the same agent
// files a DDS episode gives dog_agent and sheep_agent. Perception, faults, the heading law and
// peer signalling are therefore the agents' code, not a copy; the parity test
// (test_engine_parity) holds the two engines to the same trajectories. Same scenario, same
// judging (EpisodeMonitor) and the same result files as a DDS episode, minus bus.mcap.
#pragma once

#include <functional>
#include <string>

#include "dds_episode.hpp"

namespace experiment_runner {

// How to run a planned episode in process (what to run, engine included, is the plan's).
struct InprocEpisodeOptions {
  std::string out_dir;
  bool write_trajectories = true;  // false: summary.json only (batch)
  // true: trajectories.csv and events.jsonl only when the episode does not succeed (a batch
  // keeping failed episodes deletes a success's; not formatting them saves 5-10 % of its CPU).
  bool trajectories_on_failure_only = false;
  // A tick (decisions and physics) taking longer than this wall time ends the episode as an
  // error, as a DDS episode's world stall does (a physics rate of 1e6 Hz ran on for ever).
  double stall_timeout_s = 10.0;
  std::function<bool()> interrupted = [] { return false; };
};

EpisodeResult run_inproc_episode(const EpisodePlan& plan, const InprocEpisodeOptions& options);

}  // namespace experiment_runner
