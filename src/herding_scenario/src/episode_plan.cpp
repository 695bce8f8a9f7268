#include "herding_scenario/episode_plan.hpp"

#include <filesystem>

namespace herding_scenario {

namespace {

std::string absolute_or_empty(const std::string& dir) {
  if (dir.empty()) return dir;
  return std::filesystem::absolute(dir).lexically_normal().string();
}

}  // namespace

EpisodeSeeds EpisodeSeeds::derive(std::uint64_t episode_seed) {
  // Golden-ratio spread, one offset per stream: neighbouring seeds give unrelated streams.
  constexpr std::uint64_t kSpread = 0x9E3779B97F4A7C15ull;
  EpisodeSeeds s;
  s.episode = episode_seed;
  s.zone = episode_seed * kSpread + 0x5AFE20E;
  s.placement = episode_seed * kSpread + 12345;
  s.world = episode_seed;
  s.agents = episode_seed;
  return s;
}

EpisodePlan plan_episode(const Scenario& scenario, const EpisodeRequest& request) {
  const std::string strategy = request.strategy.empty() ? scenario.dogs.strategy : request.strategy;
  check_dog_strategy(scenario, strategy, request.strategy_option);
  EpisodePlan plan;
  plan.seeds = EpisodeSeeds::derive(request.seed.value_or(scenario.seed));
  plan.scenario = scenario_for_seed(scenario, plan.seeds.episode);
  if (request.start_jitter_m) plan.scenario.start_jitter_m = *request.start_jitter_m;
  plan.strategy = plan.scenario.dogs.behaviour(strategy);
  plan.sheep_model = plan.scenario.sheep.behaviour();
  plan.placements = place_robots(plan.scenario, plan.seeds.episode);
  plan.realtime = request.realtime;
  plan.realtime_factor = request.realtime_factor;
  plan.recorded = request.recorded;
  plan.memory_load_dir = request.memory_load_dir.empty()
                             ? plan.scenario.memory_load_dir
                             : absolute_or_empty(request.memory_load_dir);
  plan.memory_save_dir = request.memory_save_dir.empty()
                             ? plan.scenario.memory_save_dir
                             : absolute_or_empty(request.memory_save_dir);
  plan.engine = request.engine.empty() ? plan.scenario.engine : request.engine;
  if (plan.engine != "ode" && plan.engine != "point") {
    throw std::invalid_argument("engine: expected ode or point, got '" + plan.engine + "'");
  }
  return plan;
}

}  // namespace herding_scenario
