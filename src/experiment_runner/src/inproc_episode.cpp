// The in-process engine: the agents' own controllers (herding_control's ControllerHost around
// DogBrain and SheepBrain, built from the very agent files a DDS episode writes) stepped in
// lockstep with ode_world's World library or the kinematic point world. It runs the DDS
// episode's protocol without the bus: each tick every controller decides on the same
// snapshot a WorldState would carry, dogs hear each other's signals of the tick before, the
// world applies the commands, then the timed world controls due, then steps.
#include "inproc_episode.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>

#include "herding_control/agent_config.hpp"
#include "herding_control/controller_host.hpp"
#include "herding_control/dog_brain.hpp"
#include "herding_control/sheep_brain.hpp"
#include "immune_core/memory_base.hpp"
#include "inproc_world.hpp"
#include "result_writer.hpp"

namespace experiment_runner {

namespace hc = herding_control;
using Clock = std::chrono::steady_clock;

namespace {

// A controller threw (ControllerHost::Answer::error): the episode ends `error` with its text,
// the very reason a DDS episode ends with when the agent process stops on it (issue 28).
class ControllerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The controllers of one episode, as the DDS episode starts them: one host per dog process,
// one for the sheep process with every sheep of the scenario.
class InprocAgents {
 public:
  // The dogs' strategy, like everything else about them, comes from their file alone.
  InprocAgents(const Scenario& s, const ProcessConfigs& configs)
      : dog_config_(hc::parse_agent_config(configs.dog_agent_yaml, "config/dogs.yaml")),
        sheep_config_(hc::parse_agent_config(configs.sheep_agent_yaml, "config/sheep.yaml")) {
    std::vector<std::uint32_t> sheep_ids;
    for (const auto* sh : s.sheep_list()) sheep_ids.push_back(sh->id);
    sheep_ = std::make_unique<hc::ControllerHost>(sheep_config_,
                                                  hc::SheepBrain::make(sheep_ids, sheep_config_));
    for (const auto* d : s.dogs_list()) {
      if (d->present_at_start) start_dog(d->id);
    }
  }

  // A dog that joins later gets its process when its robot is in the world: over DDS the world
  // waits for a spawned robot's first command, which comes from a process that has heard
  // nothing before (docs/architecture.md, lockstep step 3).
  void start_dog(std::uint32_t id) {
    dogs_.push_back(
        std::make_unique<hc::ControllerHost>(dog_config_, hc::DogBrain::make(id, dog_config_)));
    started_.push_back(id);
  }
  // The episode is over: every dog's finish() (a memory base is saved, memory.save), and what
  // each dog's memory did: {dogs: {name: {size, lookups, hits, hit_rate, and the memory's own
  // counters()}}, totals, counters summed as <name>_total}; empty for strategies without one.
  nlohmann::json finish(const Scenario& s) {
    auto share = [](std::uint64_t k, std::uint64_t n) {
      return n ? static_cast<double>(k) / static_cast<double>(n) : 0.0;
    };
    nlohmann::json out = nlohmann::json::object();
    std::uint64_t lookups = 0, hits = 0, size = 0;
    std::map<std::string, std::uint64_t> counted;
    for (std::size_t i = 0; i < dogs_.size(); ++i) {
      dogs_[i]->controller().finish();
      const auto* brain = dynamic_cast<const hc::DogBrain*>(&dogs_[i]->controller());
      const immune_core::MemoryBase* m = brain ? brain->memory() : nullptr;
      if (m == nullptr) continue;
      const RobotSpec* r = s.find(started_[i]);
      nlohmann::json dog = {{"size", m->size()},
                            {"lookups", m->lookups()},
                            {"hits", m->hits()},
                            {"hit_rate", share(m->hits(), m->lookups())}};
      for (const auto& [name, n] : m->counters()) {
        dog[name] = n;
        counted[name] += n;
      }
      out[r ? r->name : std::to_string(started_[i])] = dog;
      lookups += m->lookups();
      hits += m->hits();
      size += m->size();
    }
    if (out.empty()) return out;
    nlohmann::json totals = {{"dogs", out},
                             {"size_total", size},
                             {"lookups_total", lookups},
                             {"hits_total", hits},
                             {"hit_rate", share(hits, lookups)}};
    for (const auto& [name, n] : counted) totals[name + "_total"] = n;
    return totals;
  }
  bool started(std::uint32_t id) const {
    return std::find(started_.begin(), started_.end(), id) != started_.end();
  }

  // Every controller answers tick w.tick; the dogs' signals reach the other dogs for the next
  // tick (lockstep: a tick is decided on each peer's signal of the tick before).
  std::vector<hc::RobotCommand> answer(const hc::WorldSnapshot& w,
                                       const herding_geometry::ArenaConfig& a,
                                       std::vector<immune_core::PeerSignal>* broadcast) {
    std::vector<hc::RobotCommand> commands;
    for (auto& dog : dogs_) {
      hc::ControllerHost::Answer ans = dog->answer(w, a);
      if (!ans.error.empty()) throw ControllerFailure(ans.error);
      commands.insert(commands.end(), ans.commands.begin(), ans.commands.end());
      broadcast->insert(broadcast->end(), ans.signals.begin(), ans.signals.end());
    }
    hc::ControllerHost::Answer ans = sheep_->answer(w, a);
    if (!ans.error.empty()) throw ControllerFailure(ans.error);
    commands.insert(commands.end(), ans.commands.begin(), ans.commands.end());
    for (auto& dog : dogs_) {
      for (const auto& sig : *broadcast) dog->hear(sig, w.time_s);
    }
    return commands;
  }

 private:
  hc::AgentConfig dog_config_, sheep_config_;
  std::vector<std::unique_ptr<hc::ControllerHost>> dogs_;
  std::vector<std::uint32_t> started_;
  std::unique_ptr<hc::ControllerHost> sheep_;
};

WorldObs to_obs(const hc::WorldSnapshot& w) {
  WorldObs obs{w.tick, w.time_s, {}};
  for (const auto& r : w.robots) {
    obs.robots.push_back({r.id, r.role, r.position_m.x(), r.position_m.y(), r.yaw_rad, r.alive});
  }
  return obs;
}

// One in-process episode: start() builds the world and the controllers, step() runs one
// lockstep tick, finish() writes the result.
class InprocEpisode {
 public:
  InprocEpisode(const EpisodePlan& plan, const InprocEpisodeOptions& o)
      : plan_(plan),
        s_(plan.scenario),
        o_(o),
        engine_(plan.engine),
        monitor_(plan, "inproc-" + engine_, EpisodeMonitor::kSignalLagTicks),
        results_(o.out_dir) {
    monitor_.set_keep_trajectories(o.write_trajectories);
  }

  EpisodeResult run() {
    try {
      start();
    } catch (const std::exception& e) {
      return finish(Outcome::kError, e.what());
    }
    try {
      for (;;) {
        if (o_.interrupted())
          return finish(Outcome::kInterrupted, "interrupted (Ctrl-C): partial results kept");
        const auto tick_start = Clock::now();
        if (!step()) break;
        const double tick_s = std::chrono::duration<double>(Clock::now() - tick_start).count();
        if (tick_s > o_.stall_timeout_s) {
          return finish(Outcome::kError, stall_reason(o_.stall_timeout_s, tick_));
        }
      }
      if (killed_) return finish(Outcome::kChildFailed, *killed_);
    } catch (const ControllerFailure& e) {
      monitor_.note_fault("controller_exception", 1, monitor_.time_s(), {{"by", "in-process"}});
      return finish(Outcome::kError, e.what());
    } catch (const std::exception& e) {
      return finish(Outcome::kError, std::string("in-process engine: ") + e.what());
    }
    return finish(Outcome::kRunning, "");
  }

 private:
  void start() {
    EpisodePlan unrecorded = plan_;
    unrecorded.recorded = false;  // nobody listens: no start barrier to wait for
    const auto configs = ProcessConfigs::make(unrecorded);
    const auto paths = configs.write(o_.out_dir + "/config");
    world_ =
        engine_ == "point" ? make_point_world(s_, plan_.placements) : make_ode_world(paths.front());
    agents_ = std::make_unique<InprocAgents>(s_, configs);
    arena_ = world_->arena();
  }

  // One tick; false once the monitor has judged the episode over.
  bool step() {
    const hc::WorldSnapshot w = world_->snapshot();
    tick_ = w.tick;
    if (monitor_.observe(to_obs(w)) != Outcome::kRunning) return false;
    // A kill_agent event due: its agent is gone at this tick, and so is the episode (over
    // DDS the runner kills the process when it sees this tick's state).
    for (const EventSpec& e : s_.events) {
      if (e.kind != EventKind::kKillAgent || tick_at(s_, e.at_s) > w.tick) continue;
      monitor_.note_event(e.at_s, "kill_agent", {{"process", agent_process_of(s_, e.robot_id)}});
      monitor_.note_fault("agent_killed", 1, monitor_.time_s(), {{"robot_id", e.robot_id}});
      killed_ = agent_killed_reason(s_, e.robot_id, tick_at(s_, e.at_s));
      return false;
    }
    for (const auto& r : w.robots) {
      if (r.role == hc::Role::kDog && !agents_->started(r.id)) agents_->start_dog(r.id);
    }
    std::vector<immune_core::PeerSignal> signals;
    const auto commands = agents_->answer(w, arena_, &signals);
    for (const auto& sig : signals) {
      monitor_.note_signal(sig.sender, sig.tick, sig.level == immune_core::SignalLevel::kMotion,
                           sig.target_sheep_id, sig.chosen_antibody);
    }
    for (const auto& c : commands) world_->command(c.robot_id, c.twist);
    apply_due_events(w.tick);
    world_->step();
    if (plan_.realtime) {
      const auto due = wall_start_ + std::chrono::duration<double>(w.time_s);
      std::this_thread::sleep_until(std::chrono::time_point_cast<Clock::duration>(due));
    }
    return true;
  }

  // Timed world controls after the commands, as ode_world applies a WorldControl due at
  // this tick in its step; faults (comm loss, sensor noise) are in the agents' files.
  void apply_due_events(std::uint64_t tick) {
    while (next_event_ < s_.events.size() && tick >= tick_at(s_, s_.events[next_event_].at_s)) {
      const EventSpec& e = s_.events[next_event_++];
      if (e.kind == EventKind::kKillAgent) continue;  // step() ends the episode on it
      const RobotSpec* r = s_.find(e.robot_id);
      nlohmann::json detail = {{"duration_s", e.duration_s}};
      if (r != nullptr) detail["robot"] = r->name;
      monitor_.note_event(e.at_s, to_string(e.kind), detail);
      try {
        world_->apply(e, plan_.placements);
      } catch (const std::exception& rejected) {
        // As ode_world does with a WorldControl it cannot apply (a spawn onto a robot, a
        // revive of a robot that has not failed): the episode goes on without it.
        monitor_.note_event(e.at_s, "world_control_rejected", {{"reason", rejected.what()}});
      }
    }
  }

  EpisodeResult finish(Outcome forced, const std::string& reason) {
    nlohmann::json memory;
    if (agents_ && forced == Outcome::kRunning) {
      try {
        memory = agents_->finish(s_);
      } catch (const std::exception& e) {
        forced = Outcome::kError;
        monitor_.abort(forced, std::string("saving the memory base: ") + e.what());
      }
    }
    if (forced != Outcome::kRunning) monitor_.abort(forced, reason);
    result_.outcome = monitor_.outcome();
    result_.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
    result_.sim_time_s = monitor_.time_s();
    result_.realtime_factor =
        result_.wall_time_s > 0 ? result_.sim_time_s / result_.wall_time_s : 0;
    nlohmann::json extra = {{"wall_time_s", result_.wall_time_s},
                            {"realtime_factor", result_.realtime_factor},
                            {"engine", engine_}};
    // The immune memory's size and hit rate (in-process only: DDS dogs keep theirs in their
    // processes, and save it, but do not report it).
    if (!memory.is_null() && !memory.empty()) extra["memory"] = memory;
    const bool skip_success =
        o_.trajectories_on_failure_only && monitor_.outcome() == Outcome::kSuccess;
    if (o_.write_trajectories && !skip_success) {
      results_.write_episode(monitor_, extra);
    } else {
      auto sum = monitor_.summary();
      sum.update(extra);
      results_.write_atomic("summary.json", sum.dump(2) + "\n");
    }
    result_.report = monitor_.text_summary();
    return result_;
  }

  const EpisodePlan& plan_;
  const Scenario& s_;  // plan_.scenario
  const InprocEpisodeOptions& o_;
  const Clock::time_point wall_start_ = Clock::now();
  const std::string engine_;
  EpisodeMonitor monitor_;
  ResultWriter results_;
  EpisodeResult result_;
  std::unique_ptr<InprocWorld> world_;
  std::unique_ptr<InprocAgents> agents_;
  herding_geometry::ArenaConfig arena_;
  std::size_t next_event_ = 0;
  std::uint64_t tick_ = 0;             // of the step running, for the stall check's message
  std::optional<std::string> killed_;  // a kill_agent event ended the episode: the reason
};

}  // namespace

EpisodeResult run_inproc_episode(const EpisodePlan& plan, const InprocEpisodeOptions& o) {
  return InprocEpisode(plan, o).run();
}

}  // namespace experiment_runner
