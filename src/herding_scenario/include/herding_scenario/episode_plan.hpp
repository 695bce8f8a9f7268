// Every decision about one episode, made once from the scenario and the command line: the
// seed and the random streams derived from it, the seed's safety zone and start poses, the
// dogs' effective strategy with its parameters, the sheep model, the memory folders, the clock
// mode and the in-process engine. Both engines, the process files, the judge and `configs`
// take the plan; nothing downstream looks at the command line or the scenario's defaults
// again, so the two engines cannot resolve a choice differently.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "herding_scenario/placement.hpp"
#include "herding_scenario/scenario.hpp"

namespace herding_scenario {

// What the command line (or a batch's worker line) asks of one episode; every field left
// empty takes the scenario's value.
struct EpisodeRequest {
  std::optional<std::uint64_t> seed;  // absent: the scenario's seed
  std::string strategy;               // empty: the scenario's dogs.strategy
  // Named in errors about `strategy` ("--strategy", "--strategies", "STRATEGY").
  std::string strategy_option = "--strategy";
  bool realtime = false;
  double realtime_factor = 1.0;  // real time: sim seconds per wall second (--rate-factor)
  // experiment_runner's recorder listens to the bus: agents hold their first answer until it
  // hears them (comm.command_readers). False for processes started by hand (configs) and for
  // the in-process engine, where nobody listens.
  bool recorded = true;
  // The dogs' memory base folders (agents' memory.load / memory.save); empty: the scenario's
  // dogs.memory, else none. Made absolute by the plan.
  std::string memory_load_dir, memory_save_dir;
  std::optional<double> start_jitter_m;  // overrides episode.start_jitter_m
  std::string engine;                    // in-process engine, "ode" or "point"; empty: scenario's
};

// The random streams of one episode, each derived from the episode's seed here and nowhere
// else: drawing the zone cannot shift the robots' draws, and the world's and the agents'
// generators are seeded the same whichever engine runs them.
struct EpisodeSeeds {
  std::uint64_t episode = 1;    // as named on the command line and in summary.json
  std::uint64_t zone = 0;       // safety_zone.region: the zone's centre
  std::uint64_t placement = 0;  // start jitter and robot regions
  std::uint64_t world = 0;      // ode_world's physics.seed
  std::uint64_t agents = 0;     // the agent files' seed (perception noise, sheep grazing)
  static EpisodeSeeds derive(std::uint64_t episode_seed);
};

struct EpisodePlan {
  Scenario scenario;  // as this seed plays it: the zone drawn from its region
  EpisodeSeeds seeds;
  BehaviourSpec strategy;             // the dogs' strategy and the parameters it takes
  BehaviourSpec sheep_model;          // the sheep's model and its parameters
  std::vector<Placement> placements;  // every robot's start pose, sorted by id
  bool realtime = false;
  double realtime_factor = 1.0;  // real time: sim seconds per wall second
  bool recorded = true;
  std::string memory_load_dir, memory_save_dir;  // the dogs' memory base; empty: none
  std::string engine = "ode";                    // in-process engine: "ode" or "point"
};

// Resolves `request` against `scenario`. Throws StrategyChoiceError (naming
// request.strategy_option) for a strategy the registry does not know or whose dogs.params do
// not fit it, ScenarioError when the seed's zone or a robot cannot be placed.
EpisodePlan plan_episode(const Scenario& scenario, const EpisodeRequest& request);

}  // namespace herding_scenario
