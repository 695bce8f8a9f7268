#include "experiment_runner/dds_episode.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "experiment_runner/bus_recorder.hpp"
#include "experiment_runner/process_supervisor.hpp"
#include "experiment_runner/result_writer.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"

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
  const std::string strategy = o.episode.strategy.empty() ? s.dogs.strategy : o.episode.strategy;
  EpisodeMonitor monitor(s, o.episode.seed, strategy, o.episode.realtime ? "dds-realtime" : "dds-lockstep");
  ResultWriter results(o.out_dir);
  std::filesystem::create_directories(o.out_dir + "/logs");

  // Executables first: nothing starts if one is missing.
  const std::string world_exe = o.world_exe.empty() ? find_executable("ode_world", "ode_world") : o.world_exe;
  const std::string dog_exe = o.dog_exe.empty() ? find_executable("herding_agents", "dog_agent") : o.dog_exe;
  const std::string sheep_exe = o.sheep_exe.empty() ? find_executable("herding_agents", "sheep_agent") : o.sheep_exe;
  EpisodeResult result;
  auto finish = [&](Outcome forced, const std::string& reason) {
    if (forced != Outcome::kRunning) monitor.abort(forced, reason);
    result.outcome = monitor.outcome();
    result.wall_time_s = seconds_since(wall_start);
    result.sim_time_s = monitor.time_s();
    result.realtime_factor = result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0;
    nlohmann::json extra = {{"wall_time_s", result.wall_time_s},
                            {"realtime_factor", result.realtime_factor}};
    results.write_episode(monitor, extra);
    result.report = monitor.text_summary();
    return result;
  };
  for (const auto& [what, path] : {std::pair<std::string, std::string>{"ode_world", world_exe},
                                   {"dog_agent", dog_exe}, {"sheep_agent", sheep_exe}}) {
    if (path.empty()) {
      return finish(Outcome::kError,
                    what + " executable not found (build its package, source install/setup.bash, "
                           "or set HERDING_" + (what == "ode_world" ? std::string("ODE_WORLD") : what == "dog_agent" ? std::string("DOG_AGENT") : std::string("SHEEP_AGENT")) + "_EXE)");
    }
  }

  const auto placements = place_robots(s, o.episode.seed);
  const auto configs = ProcessConfigs::make(s, o.episode, placements);
  const std::string cfg_dir = o.out_dir + "/config";
  configs.write(cfg_dir);

  herding_dds::Participant participant;
  std::unique_ptr<herding_dds::Participant> recorder_participant;
  std::unique_ptr<BusRecorder> recorder;
  if (o.record) {
    recorder_participant = std::make_unique<herding_dds::Participant>();
    recorder = std::make_unique<BusRecorder>(*recorder_participant, o.out_dir + "/bus.mcap");
  }
  herding_dds::Reader<hm::WorldState> states(participant, hm::topics::kWorldState, QosProfile::kState);
  herding_dds::QosOptions deep;
  deep.depth = 64;
  herding_dds::Reader<hm::ImmuneSignal> signals(participant, hm::topics::kImmuneSignal,
                                                QosProfile::kSignals, deep);
  herding_dds::Writer<hm::WorldControl> control(participant, hm::topics::kWorldControl, QosProfile::kEvents);
  herding_dds::Writer<hm::EpisodeEvent> events(participant, hm::topics::kEpisodeEvent, QosProfile::kEvents);
  herding_dds::WaitSet waitset(participant);
  waitset.attach_reader(states.handle(), 1);

  ProcessSupervisor sup;
  const std::string seed = std::to_string(o.episode.seed);
  const std::string logs = o.out_dir + "/logs/";
  auto start_dog = [&](std::uint32_t id) {
    std::vector<std::string> argv = {dog_exe, "--config", cfg_dir + "/dogs.yaml", "--robot-id",
                                     std::to_string(id)};
    if (!o.episode.strategy.empty()) {
      argv.push_back("--strategy");
      argv.push_back(o.episode.strategy);
    }
    sup.start("dog_agent[" + std::to_string(id) + "]", argv, logs + "dog_" + std::to_string(id) + ".log");
  };
  try {
    std::vector<std::string> wargv = {world_exe, "--config", cfg_dir + "/world.yaml", "--seed", seed};
    if (o.episode.realtime) wargv.push_back("--realtime");
    sup.start("ode_world", wargv, logs + "ode_world.log");
    for (const auto* d : s.dogs_list()) if (d->present_at_start) start_dog(d->id);
    std::string sheep_ids;
    for (const auto* sh : s.sheep_list()) sheep_ids += (sheep_ids.empty() ? "" : ",") + std::to_string(sh->id);
    sup.start("sheep_agent", {sheep_exe, "--config", cfg_dir + "/sheep.yaml", "--robot-ids", sheep_ids},
              logs + "sheep_agent.log");
  } catch (const std::exception& e) {
    sup.stop_all();
    if (recorder) recorder->stop();
    return finish(Outcome::kError, e.what());
  }
  if (o.verbose) {
    std::cerr << "experiment_runner: started " << sup.running() << " processes (logs in " << logs << ")\n";
  }

  std::size_t next_event = 0;
  auto last_progress = Clock::now();
  bool got_first = false;
  std::uint64_t tick = 0;
  Outcome forced = Outcome::kRunning;
  std::string reason;
  while (!monitor.finished()) {
    if (o.interrupted()) {
      forced = Outcome::kInterrupted;
      reason = "interrupted (Ctrl-C): every child stopped, partial results kept";
      break;
    }
    for (const auto& exit : sup.poll()) {
      forced = Outcome::kChildFailed;
      reason = exit.describe() + " during the episode; last lines of its log:\n" + sup.log_tail(exit.name);
    }
    if (forced != Outcome::kRunning) break;
    const double quiet_s = seconds_since(last_progress);
    if (!got_first && quiet_s > o.startup_timeout_s) {
      forced = Outcome::kError;
      reason = "no WorldState within " + std::to_string(o.startup_timeout_s) + " s of start";
      break;
    }
    if (got_first && quiet_s > o.stall_timeout_s) {
      forced = Outcome::kError;
      reason = "world stalled: no new tick for " + std::to_string(o.stall_timeout_s) + " s (last tick " + std::to_string(tick) + ")";
      break;
    }
    waitset.wait(0.05);
    states.take_valid([&](const hm::WorldState& w) {
      WorldObs obs;
      obs.tick = w.tick;
      obs.time_s = hm::to_seconds(w.stamp);
      for (uint32_t i = 0; i < w.robots._length; ++i) {
        const auto& r = w.robots._buffer[i];
        obs.robots.push_back({r.robot_id, r.role == hm::kRoleDog ? Role::kDog : Role::kSheep, r.x, r.y, r.yaw, r.alive});
      }
      if (!got_first || w.tick > tick) last_progress = Clock::now();
      got_first = true;
      tick = std::max(tick, static_cast<std::uint64_t>(w.tick));
      monitor.observe(obs);
    });
    signals.take_valid([&](const hm::ImmuneSignal& sig) {
      if (sig.level == hm::kLevelAllocation) {
        monitor.note_decision(sig.sender, monitor.time_s(), sig.target_sheep_id, false);
      } else if (sig.level == hm::kLevelMotion && sig.chosen_antibody >= 0) {
        monitor.note_decision(sig.sender, monitor.time_s(), sig.target_sheep_id, true);
      }
    });
    // Timed population events go out one tick early: the world applies them before it steps
    // their tick (at once if it has passed).
    while (next_event < s.events.size() && tick + 1 >= tick_at(s, s.events[next_event].at_s)) {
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
        case EventKind::kFail: c.action = hm::control::kFail; break;
        case EventKind::kRevive: c.action = hm::control::kRevive; break;
        case EventKind::kDespawn: c.action = hm::control::kDespawn; break;
        default: {
          c.action = hm::control::kSpawn;
          for (const auto& p : placements) {
            if (p.id == e.robot_id) {
              c.x = p.pose.x_m;
              c.y = p.pose.y_m;
              c.yaw = p.pose.yaw_rad;
            }
          }
          if (r && r->role == Role::kDog) start_dog(e.robot_id);
        }
      }
      control.write(c);
      monitor.note_event(e.at_s, to_string(e.kind), {{"robot", r ? r->name : std::to_string(e.robot_id)}});
    }
  }
  {
    hm::EpisodeEvent ev{};
    ev.tick = tick;
    ev.stamp = hm::to_time(monitor.time_s());
    ev.kind = hm::event::kEnded;
    std::string detail = monitor.finished() ? to_string(monitor.outcome()) : to_string(forced);
    ev.detail = detail.data();
    events.write(ev);
  }
  // Give the recorder a moment to take the last samples, then stop everything.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto exits = sup.stop_all(3.0);
  if (recorder) recorder->stop();
  return finish(forced, reason);
}

}  // namespace experiment_runner
