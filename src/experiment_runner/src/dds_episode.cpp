#include "experiment_runner/dds_episode.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "experiment_runner/process_supervisor.hpp"
#include "experiment_runner/result_writer.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/bus_recorder.hpp"

namespace experiment_runner {

namespace hm = herding_msgs;
using herding_dds::QosProfile;
using Clock = std::chrono::steady_clock;

namespace {
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
}  // namespace

EpisodeResult run_dds_episode(const Scenario& s, const DdsEpisodeOptions& o) {
  const auto wall_start = Clock::now();
  rusage self_at_start{};
  getrusage(RUSAGE_SELF, &self_at_start);  // this process may run several episodes
  const std::string strategy = o.episode.strategy.empty() ? s.dogs.strategy : o.episode.strategy;
  EpisodeMonitor monitor(s, o.episode.seed, strategy,
                         o.episode.realtime ? "dds-realtime" : "dds-lockstep",
                         EpisodeMonitor::kSignalLagTicks);
  ResultWriter results(o.out_dir);
  std::filesystem::create_directories(o.out_dir + "/logs");

  // Executables first: nothing starts if one is missing.
  const std::string world_exe =
      o.world_exe.empty() ? find_executable("ode_world", "ode_world") : o.world_exe;
  const std::string dog_exe =
      o.dog_exe.empty() ? find_executable("herding_agents", "dog_agent") : o.dog_exe;
  const std::string sheep_exe =
      o.sheep_exe.empty() ? find_executable("herding_agents", "sheep_agent") : o.sheep_exe;
  EpisodeResult result;
  std::optional<Clock::time_point> first_state_at, finished_at;
  std::vector<ChildExit> reaped;  // every child that has exited, for its CPU time
  auto finish = [&](Outcome forced, const std::string& reason) {
    if (forced != Outcome::kRunning) monitor.abort(forced, reason);
    result.outcome = monitor.outcome();
    const auto now = Clock::now();
    result.wall_time_s = std::chrono::duration<double>(now - wall_start).count();
    result.sim_time_s = monitor.time_s();
    result.realtime_factor = result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0;
    const auto run_start = first_state_at.value_or(now);
    const auto run_end = finished_at.value_or(now);
    result.startup_s = std::chrono::duration<double>(run_start - wall_start).count();
    result.run_s = std::chrono::duration<double>(run_end - run_start).count();
    result.teardown_s = std::chrono::duration<double>(now - run_end).count();
    nlohmann::json cpu = nlohmann::json::object();
    result.cpu_s.clear();
    auto note_cpu = [&](const std::string& name, double user_s, double system_s) {
      cpu[name] = {{"user", user_s}, {"system", system_s}};
      result.cpu_s.emplace_back(name, user_s + system_s);
    };
    std::sort(reaped.begin(), reaped.end(),
              [](const ChildExit& a, const ChildExit& b) { return a.pid < b.pid; });
    for (const ChildExit& e : reaped) note_cpu(e.name, e.user_cpu_s, e.system_cpu_s);
    rusage self{};
    if (getrusage(RUSAGE_SELF, &self) == 0) {
      auto seconds = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
      };
      note_cpu("experiment_runner", seconds(self.ru_utime) - seconds(self_at_start.ru_utime),
               seconds(self.ru_stime) - seconds(self_at_start.ru_stime));
    }
    nlohmann::json extra = {
        {"cpu_s", cpu},
        {"wall_time_s", result.wall_time_s},
        {"realtime_factor", result.realtime_factor},
        {"wall_phases_s",
         {{"startup", result.startup_s}, {"run", result.run_s}, {"teardown", result.teardown_s}}}};
    results.write_episode(monitor, extra);
    result.report = monitor.text_summary();
    return result;
  };
  for (const auto& [what, path] : {std::pair<std::string, std::string>{"ode_world", world_exe},
                                   {"dog_agent", dog_exe},
                                   {"sheep_agent", sheep_exe}}) {
    if (path.empty()) {
      return finish(Outcome::kError,
                    what +
                        " executable not found (build its package, source install/setup.bash, "
                        "or set HERDING_" +
                        (what == "ode_world"   ? std::string("ODE_WORLD")
                         : what == "dog_agent" ? std::string("DOG_AGENT")
                                               : std::string("SHEEP_AGENT")) +
                        "_EXE)");
    }
  }

  const auto placements = place_robots(s, o.episode.seed);
  const auto configs = ProcessConfigs::make(s, o.episode, placements);
  const std::string cfg_dir = o.out_dir + "/config";
  configs.write(cfg_dir);

  // One participant: the runner reads WorldState and ImmuneSignal through the recorder's
  // readers (taps), so the world and the dogs send each sample to this process once.
  herding_dds::Participant participant;
  herding_dds::Writer<hm::WorldControl> control(participant, hm::topics::kWorldControl,
                                                QosProfile::kEvents);
  herding_dds::Writer<hm::EpisodeEvent> events(participant, hm::topics::kEpisodeEvent,
                                               QosProfile::kEvents);
  herding_dds::WaitSet waitset(participant);  // woken by the taps when the episode is over
  ProcessSupervisor sup;
  const std::string seed = std::to_string(o.episode.seed);
  const std::string logs = o.out_dir + "/logs/";
  // Lockstep episodes are throughput work: children run SCHED_BATCH, so a process that wakes
  // a peer with a sample is not preempted by it before its own next send (herding_dds
  // scheduling.hpp). In real time they keep the default policy.
  const std::string sched = o.episode.realtime ? "default" : "batch";
  auto start_dog = [&](std::uint32_t id) {
    std::vector<std::string> argv = {dog_exe,      "--config",         cfg_dir + "/dogs.yaml",
                                     "--robot-id", std::to_string(id), "--sched",
                                     sched};
    if (!o.episode.strategy.empty()) {
      argv.push_back("--strategy");
      argv.push_back(o.episode.strategy);
    }
    sup.start("dog_agent[" + std::to_string(id) + "]", argv,
              logs + "dog_" + std::to_string(id) + ".log");
  };
  // State shared by the recorder's taps (receive thread) and this thread.
  std::mutex mutex;
  std::size_t next_event = 0;
  auto last_progress = Clock::now();
  bool got_first = false;
  std::uint64_t tick = 0;
  // Timed population events go out kControlLead_ticks early: the world holds a WorldControl
  // until the step of its tick, and a lockstep round is far shorter than the runner's path
  // from a tap to the world's reader, so a control sent one tick early arrived a tick late
  // (found by the parity test). A joining dog's process starts one tick early: its robot
  // appears a tick later and the world waits for its first command (architecture.md).
  constexpr std::uint64_t kControlLead_ticks = 50;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> dog_starts;  // (control tick, dog id)
  auto start_due_dogs = [&] {
    for (auto it = dog_starts.begin(); it != dog_starts.end();) {
      if (tick + 1 >= it->first) {
        start_dog(it->second);
        it = dog_starts.erase(it);
      } else {
        ++it;
      }
    }
  };
  auto dispatch_due_events = [&] {
    start_due_dogs();
    while (next_event < s.events.size() &&
           tick + kControlLead_ticks >= tick_at(s, s.events[next_event].at_s)) {
      const EventSpec& e = s.events[next_event++];
      if (e.kind == EventKind::kCommLoss || e.kind == EventKind::kSensorNoise) {
        monitor.note_event(e.at_s, to_string(e.kind), {{"duration_s", e.duration_s}});
        continue;  // applied by the agents from their config (faults)
      }
      hm::WorldControl c{};
      c.tick = tick_at(s, e.at_s);
      c.robot_id = e.robot_id;
      const RobotSpec* r = s.find(e.robot_id);
      c.role = r && r->role == Role::kDog ? hm::kRoleDog : hm::kRoleSheep;
      switch (e.kind) {
        case EventKind::kFail:
          c.action = hm::control::kFail;
          break;
        case EventKind::kRevive:
          c.action = hm::control::kRevive;
          break;
        case EventKind::kDespawn:
          c.action = hm::control::kDespawn;
          break;
        default: {
          c.action = hm::control::kSpawn;
          for (const auto& p : placements) {
            if (p.id == e.robot_id) {
              c.x = p.pose.x_m;
              c.y = p.pose.y_m;
              c.yaw = p.pose.yaw_rad;
            }
          }
          if (r && r->role == Role::kDog) dog_starts.emplace_back(c.tick, e.robot_id);
        }
      }
      control.write(c);
      monitor.note_event(e.at_s, to_string(e.kind),
                         {{"robot", r ? r->name : std::to_string(e.robot_id)}});
    }
    start_due_dogs();
  };
  herding_recording::RecorderTaps taps;
  taps.on_world_state = [&](const hm::WorldState& w) {
    WorldObs obs;
    obs.tick = w.tick;
    obs.time_s = hm::to_seconds(w.stamp);
    for (uint32_t i = 0; i < w.robots._length; ++i) {
      const auto& r = w.robots._buffer[i];
      obs.robots.push_back({r.robot_id, r.role == hm::kRoleDog ? Role::kDog : Role::kSheep, r.x,
                            r.y, r.yaw, r.alive});
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (monitor.finished()) return;
    if (!got_first || w.tick > tick) last_progress = Clock::now();
    // The episode phase starts with tick 1: tick 0 is republished until every controller has
    // answered it, which is the start barrier, so start-up.
    if (!first_state_at && w.tick >= 1) first_state_at = last_progress;
    got_first = true;
    tick = std::max(tick, static_cast<std::uint64_t>(w.tick));
    monitor.observe(obs);
    try {
      dispatch_due_events();
    } catch (const std::exception& e) {
      monitor.abort(Outcome::kError, std::string("timed event: ") + e.what());
    }
    if (monitor.finished()) waitset.wake();
  };
  taps.on_immune_signal = [&](const hm::ImmuneSignal& sig) {
    std::lock_guard<std::mutex> lock(mutex);
    if (sig.level != hm::kLevelAllocation && sig.level != hm::kLevelMotion) return;
    monitor.note_signal(sig.sender, sig.tick, sig.level == hm::kLevelMotion, sig.target_sheep_id,
                        sig.chosen_antibody);
  };
  std::optional<herding_recording::BusRecorder> recorder;
  try {
    recorder.emplace(participant, o.record ? o.out_dir + "/bus.mcap" : std::string(),
                     herding_recording::herding_topics(taps),
                     herding_recording::BusRecorderOptions{"experiment_runner"});
  } catch (const std::exception& e) {
    for (const auto& exit : sup.stop_all()) reaped.push_back(exit);
    return finish(Outcome::kError, std::string("bus recorder: ") + e.what());
  }

  std::unique_lock<std::mutex> start_lock(mutex);  // a tap may start a dog too
  try {
    std::vector<std::string> wargv = {
        world_exe, "--config", cfg_dir + "/world.yaml", "--seed", seed, "--sched", sched};
    if (o.episode.realtime) wargv.push_back("--realtime");
    sup.start("ode_world", wargv, logs + "ode_world.log");
    for (const auto* d : s.dogs_list())
      if (d->present_at_start) start_dog(d->id);
    std::string sheep_ids;
    for (const auto* sh : s.sheep_list())
      sheep_ids += (sheep_ids.empty() ? "" : ",") + std::to_string(sh->id);
    sup.start("sheep_agent",
              {sheep_exe, "--config", cfg_dir + "/sheep.yaml", "--robot-ids", sheep_ids, "--sched",
               sched},
              logs + "sheep_agent.log");
  } catch (const std::exception& e) {
    for (const auto& exit : sup.stop_all()) reaped.push_back(exit);
    start_lock.unlock();  // stop() waits for running taps, which take the lock
    recorder->stop();
    start_lock.lock();
    return finish(Outcome::kError, e.what());
  }
  start_lock.unlock();
  if (o.verbose) {
    std::cerr << "experiment_runner: started " << sup.running() << " processes (logs in " << logs
              << ")\n";
  }

  Outcome forced = Outcome::kRunning;
  std::string reason;
  auto last_flush = Clock::now();
  // The world waits for START (clock.wait_for_start) until the recorder has matched, on its
  // own side, every writer of the episode's start: a volatile reader that matches a writer
  // late never gets what it wrote before, and the first ticks' states, commands and dog
  // signals were missing from records and judging (seen in the parity test and under load).
  std::size_t dogs_at_start = 0;
  for (const auto* d : s.dogs_list()) dogs_at_start += d->present_at_start ? 1 : 0;
  const bool wait_for_start = o.episode.recorded && !o.episode.realtime;
  std::optional<Clock::time_point> start_sent_at;
  auto recorder_ready = [&] {
    return recorder->matched_writers(hm::topics::kWorldState) >= 1 &&
           recorder->matched_writers(hm::topics::kVelocityCommand) >= dogs_at_start + 1 &&
           recorder->matched_writers(hm::topics::kImmuneSignal) >= dogs_at_start &&
           control.matched_readers() >= 1;
  };
  bool starting = true;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (monitor.finished()) break;
      starting = !got_first;
      // Sent again until tick 0 arrives (the world's reader may match late too).
      if (wait_for_start && !got_first && (!start_sent_at || seconds_since(*start_sent_at) > 0.1) &&
          recorder_ready()) {
        hm::WorldControl start{};
        start.action = hm::control::kStart;
        control.write(start);
        start_sent_at = Clock::now();
      }
      if (o.interrupted()) {
        forced = Outcome::kInterrupted;
        reason = "interrupted (Ctrl-C): every child stopped, partial results kept";
        break;
      }
      for (const auto& exit : sup.poll()) {
        reaped.push_back(exit);
        forced = Outcome::kChildFailed;
        reason = exit.describe() + " during the episode; last lines of its log:\n" +
                 sup.log_tail(exit.name);
      }
      if (forced != Outcome::kRunning) break;
      const double quiet_s = seconds_since(last_progress);
      if (!got_first && quiet_s > o.startup_timeout_s) {
        forced = Outcome::kError;
        reason = "no WorldState within " + std::to_string(o.startup_timeout_s) +
                 " s of start (recorder matched " +
                 std::to_string(recorder->matched_writers(hm::topics::kWorldState)) + " world, " +
                 std::to_string(recorder->matched_writers(hm::topics::kVelocityCommand)) +
                 " command and " +
                 std::to_string(recorder->matched_writers(hm::topics::kImmuneSignal)) +
                 " signal writers)";
        break;
      }
      if (got_first && quiet_s > o.stall_timeout_s) {
        forced = Outcome::kError;
        reason = "world stalled: no new tick for " + std::to_string(o.stall_timeout_s) +
                 " s (last tick " + std::to_string(tick) + ")";
        break;
      }
    }
    waitset.wait(starting ? 0.002 : 0.05);  // start-up: START goes out as soon as it can
    // A killed runner keeps everything up to the last flush: flush twice a second.
    if (seconds_since(last_flush) > 0.5) {
      try {
        recorder->flush();
      } catch (const std::exception& e) {
        forced = Outcome::kError;
        reason = e.what();
        break;
      }
      last_flush = Clock::now();
    }
  }
  finished_at = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex);
    hm::EpisodeEvent ev{};
    ev.tick = tick;
    ev.stamp = hm::to_time(monitor.time_s());
    ev.kind = hm::event::kEnded;
    std::string detail = monitor.finished() ? to_string(monitor.outcome()) : to_string(forced);
    ev.detail = detail.data();
    events.write(ev);
  }
  // Every child waits, before it exits, until its last samples are acknowledged (by the
  // recorder among others), so stopping them at once loses nothing. All at once: the agents
  // need nothing from the world after the end, and stopping the world first cost its whole
  // shutdown (~15-20 ms) on top of theirs.
  events.wait_for_acks(0.5);
  for (const auto& exit : sup.stop_all(3.0)) reaped.push_back(exit);
  std::string recorder_error;
  try {
    recorder->stop();
  } catch (const std::exception& e) {
    recorder_error = e.what();
  }
  std::lock_guard<std::mutex> lock(mutex);
  if (forced == Outcome::kRunning && !recorder_error.empty()) {
    forced = Outcome::kError;
    reason = recorder_error;
  }
  return finish(forced, reason);
}

}  // namespace experiment_runner
