// One episode as deployed: ode_world and the agents as separate processes over DDS, the runner
// watching WorldState and ImmuneSignal, sending timed WorldControl events, recording the bus to
// MCAP. A child that exits early ends the episode (outcome child_failed, with its exit status
// and the tail of its log); Ctrl-C stops every child and keeps what was recorded; a world that
// stops publishing ends the episode after a stall timeout. Never waits without a deadline.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "episode_monitor.hpp"
#include "herding_live/listen_address.hpp"
#include "herding_scenario/scenario.hpp"
#include "process_configs.hpp"

namespace experiment_runner {

// The runner speaks the scenario library's vocabulary: Scenario, EpisodePlan, Placement, ...
using namespace herding_scenario;  // NOLINT(google-build-using-namespace)

// How to run a planned episode over DDS (what to run is the EpisodePlan's).
struct DdsEpisodeOptions {
  std::string out_dir;
  // Executables; empty: find_executable() on the colcon install tree / PATH.
  std::string world_exe, dog_exe, sheep_exe;
  double startup_timeout_s = 30.0;  // wall time to the first WorldState
  double stall_timeout_s = 10.0;    // wall time without a new tick after that
  bool record = true;               // bus.mcap
  // Polled about every 50 ms; true ends the episode as interrupted (Ctrl-C).
  std::function<bool()> interrupted = [] { return false; };
  bool verbose = true;
  // DDS Security credentials (tools/make-security); empty: an unsecured bus. Each child
  // presents its role's identity (world, dog_<id>, sheep), the runner "runner".
  std::string security_dir;
  // The live view (--live): a Foxglove WebSocket server serving the bus there; none if empty.
  std::optional<herding_live::ListenAddress> live;
  // With a live view: START waits (up to live_wait_s) for a client subscribed to the scene.
  bool live_wait = false;
  double live_wait_s = 15.0;
};

struct EpisodeResult {
  Outcome outcome = Outcome::kError;
  std::string report;  // one-screen summary
  double wall_time_s = 0.0;
  double sim_time_s = 0.0;
  double realtime_factor = 0.0;  // sim / wall
  // Where the wall time went: start-up (processes, discovery, the start barrier) until the
  // first WorldState of tick 1 (every controller has answered tick 0), the episode itself, and
  // teardown (stopping children, closing files).
  double startup_s = 0.0;
  double run_s = 0.0;
  double teardown_s = 0.0;
  // CPU (user + system) per process: each child by name, and this runner itself (its
  // recorder among others), in the order started. With every core busy in lockstep, the
  // episode takes about their sum divided by the cores (docs/performance.md, issue 6).
  std::vector<std::pair<std::string, double>> cpu_s;
};

// The world, the agents and the runner's participant kept from one lockstep DDS episode to
// the next (a batch worker's, `experiment_runner run --episodes-from-stdin`). The first
// episode starts them with --episodes; each later one sends the agents, then the world, the
// next episode's configuration on their stdin channel (herding_dds/episode_channel.hpp) and
// ends with 'end', so an episode costs its rounds, not process start-up and discovery
// (docs/architecture.md, "Reused processes"). A child that dies, or fails to answer, takes
// the others down with it, and the next episode starts a fresh set. Episodes with dogs that
// join later, and real-time ones, run on processes of their own. One episode at a time.
class ReusedProcesses {
 public:
  // The children's logs go to logs_dir/<name>.<n>.log (n counts the sets started).
  explicit ReusedProcesses(std::string logs_dir);
  ~ReusedProcesses();  // stops the children
  ReusedProcesses(const ReusedProcesses&) = delete;
  ReusedProcesses& operator=(const ReusedProcesses&) = delete;
  // How many sets of processes were started so far (1 + restarts).
  int sets_started() const;

  struct State;  // dds_episode.cpp
  std::unique_ptr<State> state;
};

// Runs it; writes config/, logs/, bus.mcap and the result files into options.out_dir. With
// `reuse`, on the processes it keeps (started on first use).
EpisodeResult run_dds_episode(const EpisodePlan& plan, const DdsEpisodeOptions& options,
                              ReusedProcesses* reuse = nullptr);

}  // namespace experiment_runner
