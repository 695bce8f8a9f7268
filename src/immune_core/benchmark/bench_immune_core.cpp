// One decision of a dog against the number of dogs and sheep it sees.
//   bench_immune_core --benchmark_filter=... (see docs/performance.md)
// BM_Greedy is the reference measured in the same run (same field evaluation, no network).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "immune_core/greedy_dog.hpp"
#include "immune_core/immune_dog.hpp"

namespace immune_core {
namespace {

struct Scene {
  Observation obs;
  std::vector<PeerSignal> peers;
};

// D dogs (self + D-1 peers) and S sheep spread over the arena, peers' signals as the dog
// would receive them. With `motion`, peer 2 works the same sheep as the dog (motion level).
Scene make_scene(int D, int S, bool motion) {
  Scene s;
  s.obs.tick = 100;
  s.obs.time_s = 2.0;
  s.obs.self_id = 1;
  s.obs.position_m = {-0.3, 0.0};
  for (int i = 0; i < S; ++i) {
    const double a = 2.0 * M_PI * i / S;
    s.obs.sheep.push_back({static_cast<std::uint32_t>(100 + i),
                           {-0.2 + 0.6 * std::cos(a), -0.1 + 0.5 * std::sin(a)}});
  }
  for (int d = 2; d <= D; ++d) {
    const double a = 2.0 * M_PI * d / D + 0.3;
    s.obs.dogs.push_back({static_cast<std::uint32_t>(d), {0.8 * std::cos(a), 0.7 * std::sin(a)}});
  }
  ImmuneDogParams p;
  p.memory_enabled = false;
  std::vector<Observation> peer_obs;
  for (const auto& dog : s.obs.dogs) {
    Observation o = s.obs;
    o.self_id = dog.id;
    o.position_m = dog.position_m;
    o.dogs = {{1, s.obs.position_m}};
    for (const auto& other : s.obs.dogs) {
      if (other.id != dog.id) o.dogs.push_back(other);
    }
    ImmuneDog peer(p);
    s.peers.push_back(peer.decide(o, {}).signals.at(0));
    peer_obs.push_back(o);
  }
  if (!motion) {
    // Peers' choices do not enter eq. 2; clearing them keeps the dog at the allocation level
    // (a peer that chose the dog's sheep would start the cooperation).
    for (auto& sig : s.peers) sig.chosen_antibody = -1;
  }
  if (motion && !s.peers.empty()) {
    // The peers' choices do not enter eq. 2 (only their affinities do), so the dog's own
    // choice with these signals stays the same once peer 2 is made to share it.
    ImmuneDog self(p);
    const std::int32_t own = self.decide(s.obs, s.peers).signals.at(0).chosen_antibody;
    s.peers[0].chosen_antibody = own;
    PeerSignal m;
    m.sender = s.peers[0].sender;
    m.tick = s.obs.tick;
    m.level = SignalLevel::kMotion;
    m.target_sheep_id = static_cast<std::uint32_t>(own);
    m.antibody_ids = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    ImmuneDog peer(p);
    m.affinities = peer.motion_affinities(peer_obs[0], static_cast<std::uint32_t>(own));
    m.concentrations = m.affinities;
    m.chosen_antibody = 0;
    s.peers.push_back(m);
  }
  return s;
}

void run_immune(benchmark::State& state, bool motion, bool memory, bool dynamic) {
  const Scene s =
      make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), motion);
  ImmuneDogParams p;
  p.memory_enabled = memory;
  p.network.dynamic = dynamic;
  ImmuneDog dog(p);
  Observation obs = s.obs;
  const SignalLevel expected = motion ? SignalLevel::kMotion : SignalLevel::kAllocation;
  if (dog.decide(obs, s.peers).level != expected) {
    state.SkipWithError("scene does not exercise the intended level");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(dog.decide(obs, s.peers));
  }
  state.counters["dogs_x_sheep"] = static_cast<double>(state.range(0) * state.range(1));
}

void BM_ImmuneAllocation(benchmark::State& state) { run_immune(state, false, false, false); }
void BM_ImmuneMotion(benchmark::State& state) { run_immune(state, true, false, false); }
void BM_ImmuneAllocationMemory(benchmark::State& state) { run_immune(state, false, true, false); }
void BM_ImmuneMotionDynamic(benchmark::State& state) { run_immune(state, true, false, true); }
void BM_ImmuneMotionMemory(benchmark::State& state) { run_immune(state, true, true, false); }

void BM_Greedy(benchmark::State& state) {
  const Scene s =
      make_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), false);
  GreedyDog dog;
  for (auto _ : state) benchmark::DoNotOptimize(dog.decide(s.obs, s.peers));
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int d : {2, 4, 8}) {
    for (int s : {2, 4, 8, 16}) b->Args({d, s});
  }
}

BENCHMARK(BM_Greedy)->Apply(sizes);
BENCHMARK(BM_ImmuneAllocation)->Apply(sizes);
BENCHMARK(BM_ImmuneMotion)->Apply(sizes);
BENCHMARK(BM_ImmuneAllocationMemory)->Apply(sizes);
BENCHMARK(BM_ImmuneMotionDynamic)->Apply(sizes);
BENCHMARK(BM_ImmuneMotionMemory)->Apply(sizes);

}  // namespace
}  // namespace immune_core

BENCHMARK_MAIN();
