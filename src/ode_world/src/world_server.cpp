#include "ode_world/world_server.hpp"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <random>

#include "herding_dds/endpoint_identity.hpp"
#include "herding_dds/gated_reader.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_dds/writer_identities.hpp"
#include "herding_dds/writer_tracker.hpp"
#include "herding_msgs/arena_info_builder.hpp"
#include "herding_msgs/msgs.hpp"

namespace ode_world {
namespace {

using herding_dds::QosProfile;
using SteadyClock = std::chrono::steady_clock;

constexpr dds_attach_t kControlToken = 2;

uint8_t to_msg_role(Role r) {
  return r == Role::kDog ? herding_msgs::kRoleDog : herding_msgs::kRoleSheep;
}

std::string join_ids(const std::set<std::uint32_t>& ids) {
  std::string s;
  for (auto id : ids) s += (s.empty() ? "" : ",") + std::to_string(id);
  return s;
}

}  // namespace

struct WorldServer::Impl {
  struct Controller {
    bool alive = false;
    bool seen = false;
  };
  struct PendingControl {
    herding_msgs::WorldControl control;
  };

  // Everything one episode accumulates, from nothing: set by one assignment when a reused
  // server starts its next episode (start_episode), as a new process would start it.
  struct Episode {
    struct {
      bool running = false;    // the listener may advance (run_lockstep opens it)
      bool tick_open = false;  // world->tick() published, its commands awaited
      SteadyClock::time_point start{}, last_publish{};
      std::exception_ptr error;
    } lockstep;
    std::uint32_t session_id = 0;
    std::optional<std::uint64_t> published_tick;  // of the last WorldState written
    std::map<std::uint32_t, Controller> controllers;
    std::map<std::uint32_t, dds_instance_handle_t> robot_controllers;  // robot -> its controller
    std::set<std::uint32_t> awaited_at_start;
    // Robots spawned by WorldControl whose controller has not answered yet: lockstep waits for
    // their first command (bounded by the deadline) as it waits for expected controllers at the
    // start, so a dog that joins later starts on the same tick however long its process takes
    // to come up, and a run does not depend on that timing.
    std::set<std::uint32_t> awaited_spawned;
    bool start_received = false;  // a WorldControl START (clock.wait_for_start)
    // The runner's WorldControl RECORDED: it has tick 0. A volatile reader that matched the
    // world's writer a moment before tick 0 can still miss it (Cyclone syncs a new reader to
    // the writer's next heartbeat), so after START the world republishes tick 0 until the
    // runner says it has it: the record then never lacks tick 0 (issue 28, seen under load).
    bool tick0_recorded = false;
    std::map<std::uint32_t, herding_msgs::VelocityCommand> pending;
    std::vector<PendingControl> controls;
    std::map<std::uint32_t, bool> in_zone;
    ServerStats stats;
  };

  Impl(const ServerConfig& c, const herding_dds::Participant& p)
      : config(c),
        world(std::make_unique<World>(c.world)),
        participant(p),
        waitset(p),
        // A reader that matches (an agent that just joined) missed the volatile WorldState of
        // the tick being waited for: wake up and republish it, rather than leave the agent
        // idle until the next periodic republish (up to republish_s, 50 ms, at every start).
        state_writer(
            p, herding_msgs::topics::kWorldState, QosProfile::kState, {},
            herding_dds::WriterCallbacks{[this](const dds_publication_matched_status_t& st) {
                                           if (st.current_count_change > 0) {
                                             readers_joined.store(true);
                                             waitset.wake();
                                           }
                                         },
                                         {},
                                         {}}),
        clock_writer(p, herding_msgs::topics::kClock, QosProfile::kState),
        arena_writer(p, herding_msgs::topics::kArenaInfo, QosProfile::kLatched),
        event_writer(p, herding_msgs::topics::kEpisodeEvent, QosProfile::kEvents),
        command_reader(p, herding_msgs::topics::kVelocityCommand, QosProfile::kCommands, waitset),
        control_reader(p, herding_msgs::topics::kWorldControl, QosProfile::kEvents) {
    // Commands are not attached: in lockstep the command reader's listener advances the tick
    // itself once it is complete (run_lockstep); in real time they are taken once per tick.
    waitset.attach_reader(control_reader.handle(), kControlToken);
    set_up_episode();
  }

  // The episode's robots and session, as config says.
  void set_up_episode() {
    for (const auto& r : config.robots) {
      world->spawn(r.id, r.role, r.x_m, r.y_m, r.yaw_rad, r.model);
    }
    // Identifies this run of the world to the agents, so they notice a restart.
    std::random_device rd;
    episode.session_id =
        config.session_id != 0 ? config.session_id : rd() ^ static_cast<std::uint32_t>(getpid());
    for (auto id : config.expected_controllers) episode.awaited_at_start.insert(id);
    for (const auto& s : world->robot_states()) episode.in_zone[s.id] = in_safety_zone(s);
  }

  // Between run()s (WorldServer::start_episode): everything a new process would start
  // without, the DDS entities and their matches kept.
  void start_episode(const ServerConfig& c) {
    std::lock_guard<std::mutex> lock(tick_mutex);
    // What the last episode's peers sent after its end (commands answering its final state,
    // controls) is dropped: the supervisor ends every process of an episode before it starts
    // the next, so nothing of the next one can be among them.
    for (const auto& sample : command_reader.take_collected()) {
      if (!sample.info.valid_data) command_writers.lost(sample.info.publication_handle);
    }
    control_reader.take([](const herding_msgs::WorldControl&, const dds_sample_info_t&) {});
    config = c;
    world.reset();  // first: the new world starts ODE's random state as a new process does
    world = std::make_unique<World>(c.world);
    episode = Episode{};  // lockstep closed: run_lockstep opens it once START has come
    readers_joined.store(false);
    stopping.store(false);
    set_up_episode();
  }

  bool in_safety_zone(const RobotState& s) const {
    return s.role == Role::kSheep && !s.failed() && world->arena().in_safety_zone(s.x_m, s.y_m);
  }

  void publish_arena() {
    const herding_msgs::ArenaInfoBuilder info(world->arena());
    arena_writer.write(info.message());
  }

  void publish_state() {
    const auto states = world->robot_states();
    robots.clear();
    for (const auto& s : states) {
      robots.push_back({s.id, to_msg_role(s.role), s.x_m, s.y_m, s.yaw_rad, s.linear_mps,
                        s.angular_radps, !s.failed()});
    }
    herding_msgs::WorldState ws{};
    ws.tick = world->tick();
    ws.stamp = herding_msgs::to_time(world->time_s());
    ws.session_id = episode.session_id;
    ws.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(robots);
    state_writer.write(ws);
    // A republished tick (for a late joiner) is the same state again; sim time never repeats
    // on rt/clock.
    if (!episode.published_tick || *episode.published_tick != ws.tick) {
      herding_msgs::Clock clock{ws.stamp};
      clock_writer.write(clock);
    }
    episode.published_tick = ws.tick;
  }

  void event(uint8_t kind, std::uint32_t robot_id, const std::string& detail) {
    herding_msgs::EpisodeEvent ev{};
    ev.tick = world->tick();
    ev.stamp = herding_msgs::to_time(world->time_s());
    ev.kind = kind;
    ev.robot_id = robot_id;
    ev.detail = const_cast<char*>(detail.c_str());
    event_writer.write(ev);
  }

  void warn(const std::string& what) { std::fprintf(stderr, "ode_world: %s\n", what.c_str()); }

  // Takes every command sample; in lockstep keeps those of `tick`, in real time the latest.
  void drain_commands(std::uint64_t tick, bool in_lockstep) {
    for (const auto& sample : command_reader.take_collected()) {
      const herding_msgs::VelocityCommand& c = sample.data;
      const dds_sample_info_t& info = sample.info;
      if (!info.valid_data) {
        // A writer lost liveliness or went away (keyless: by publication handle).
        command_writers.lost(info.publication_handle);
        continue;
      }
      if (!from_robots_identity(c.robot_id, info.publication_handle)) continue;
      if (!from_robots_controller(c.robot_id, info.publication_handle)) continue;
      command_writers.saw(info.publication_handle, c.robot_id);
      Controller& ctl = episode.controllers[c.robot_id];
      if (!world->has_robot(c.robot_id)) {
        if (++episode.stats.unknown_robot_commands <= 5 ||
            episode.stats.unknown_robot_commands % 1000 == 0) {
          warn("command for unknown robot " + std::to_string(c.robot_id) + " dropped (" +
               std::to_string(episode.stats.unknown_robot_commands) + " so far)");
        }
        continue;
      }
      if (!ctl.alive) {
        ctl.alive = true;
        episode.awaited_spawned.erase(c.robot_id);
        if (!ctl.seen) {
          event(herding_msgs::event::kControllerJoined, c.robot_id,
                "first command for robot " + std::to_string(c.robot_id));
        }
        ctl.seen = true;
      }
      if (!in_lockstep || c.tick == tick) {
        episode.pending[c.robot_id] = c;
      } else if (c.tick < tick) {
        ++episode.stats.stale_commands;
      } else {
        ++episode.stats.future_commands;
      }
    }
    for (std::uint32_t id : command_writers.take_lost()) {
      episode.robot_controllers.erase(id);  // a restarted controller may take the robot over
      Controller& ctl = episode.controllers[id];
      if (!ctl.alive) continue;
      ctl.alive = false;
      ++episode.stats.controllers_lost;
      event(herding_msgs::event::kControllerLost, id,
            "controller of robot " + std::to_string(id) + " lost liveliness");
    }
  }

  // Arms the command reader to open when the last of `want`'s commands of `tick` still missing
  // arrives, or when a controller goes away (the set of robots waited for changes). True if
  // that has already happened among the samples collected (nothing armed).
  bool arm_command_gate(const std::set<std::uint32_t>& want, std::uint64_t tick) {
    std::set<std::uint32_t> missing;
    for (auto id : want) {
      if (!episode.pending.count(id)) missing.insert(id);
    }
    return command_reader.arm([missing, tick](const herding_msgs::VelocityCommand& c,
                                              const dds_sample_info_t& info) mutable {
      if (!info.valid_data) return true;
      if (c.tick == tick) missing.erase(c.robot_id);
      return missing.empty();
    });
  }

  // A dog is driven only by its own identity (dog_<id>), a sheep only by the sheep's: on a
  // secured bus no other identity's key can drive it, whoever comes first. A command for a
  // robot the world does not have is dropped below, as unknown.
  bool from_robots_identity(std::uint32_t robot_id, dds_instance_handle_t writer) {
    const std::optional<RobotState> robot = world->robot_state(robot_id);
    if (!robot) return true;
    const std::string identity = robot->role == Role::kDog ? herding_dds::dog_identity(robot_id)
                                                           : herding_dds::kSheepIdentity;
    if (command_identities.speaks_for(writer, identity)) return true;
    const std::uint64_t n = ++episode.stats.wrong_identity_commands;
    if (n <= 5 || n % 1000 == 0) {
      warn("command for robot " + std::to_string(robot_id) + " from a writer not of identity " +
           identity + " dropped (" + std::to_string(n) + " so far)");
    }
    return false;
  }

  // A robot is driven by the first writer that commanded it, as long as that writer is
  // matched: a second writer's commands for it (a rogue on an unsecured bus) are dropped.
  bool from_robots_controller(std::uint32_t robot_id, dds_instance_handle_t writer) {
    auto [it, first] = episode.robot_controllers.emplace(robot_id, writer);
    if (first || it->second == writer) return true;
    if (!herding_dds::matches_writer(command_reader.handle(), it->second)) {
      it->second = writer;  // the old controller is gone: a restarted one takes over
      return true;
    }
    if (++episode.stats.foreign_commands <= 5 || episode.stats.foreign_commands % 1000 == 0) {
      warn("command for robot " + std::to_string(robot_id) + " from a second writer dropped (" +
           std::to_string(episode.stats.foreign_commands) + " so far)");
    }
    return false;
  }

  bool from_controlling_participant(dds_instance_handle_t writer) {
    if (config.control_participant.empty()) return true;
    const auto guid = herding_dds::writer_participant_guid(control_reader.handle(), writer);
    if (guid && *guid == config.control_participant) return true;
    if (++episode.stats.foreign_controls <= 5 || episode.stats.foreign_controls % 1000 == 0) {
      warn("WorldControl from participant " + guid.value_or("(unmatched)") + " ignored: only " +
           config.control_participant + " controls this world (" +
           std::to_string(episode.stats.foreign_controls) + " so far)");
    }
    return false;
  }

  void drain_controls() {
    control_reader.take([&](const herding_msgs::WorldControl& c, const dds_sample_info_t& info) {
      if (!info.valid_data || !from_controlling_participant(info.publication_handle)) return;
      if (c.action == herding_msgs::control::kStart) {
        episode.start_received = true;
      } else if (c.action == herding_msgs::control::kRecorded) {
        episode.tick0_recorded = true;
      } else {
        episode.controls.push_back({c});
      }
    });
  }

  // clock.wait_for_start: tick 0 is published only once the runner says START (it waits until
  // its recorder has matched every writer, so nothing of the episode is missing from it) and
  // this world's state and event writers have matched the runner's readers in turn. Matching
  // is per side: the recorder had matched our writer, but our writer had not yet matched its
  // reader, so tick 0 went to the agents only and the record began at tick 1 (issue 28, seen
  // under load). A reused world waits for readers it did not have in its last episode: the
  // runner opens a new recorder for each.
  void wait_for_start() {
    const auto give_up =
        SteadyClock::now() + std::chrono::duration<double>(config.startup_timeout_s);
    for (;;) {
      drain_controls();
      if (stopping.load()) return;
      if (episode.start_received && runner_reads(state_writer.handle()) &&
          runner_reads(event_writer.handle())) {
        return;
      }
      if (SteadyClock::now() > give_up) {
        throw WorldError(
            std::string(episode.start_received ? "the runner's WorldState/EpisodeEvent readers not "
                                                 "matched"
                                               : "no WorldControl START") +
            " within clock.startup_timeout_s = " + std::to_string(config.startup_timeout_s) + " s");
      }
      waitset.wait(0.05);  // woken by a match of the state writer too
    }
  }

  // Whether `writer` has matched a reader of the controlling participant that it did not
  // have in the last episode (any reader when nobody in particular controls this world).
  bool runner_reads(dds_entity_t writer) const {
    if (config.control_participant.empty()) return true;
    for (dds_instance_handle_t r :
         herding_dds::matched_readers_of(writer, config.control_participant)) {
      if (last_episode_runner_readers.count(r) == 0) return true;
    }
    return false;
  }

  // At the end of an episode: the runner's readers now matched, which the next one must not
  // take for its own.
  void note_runner_readers() {
    if (config.control_participant.empty()) return;
    last_episode_runner_readers.clear();
    for (dds_entity_t w : {state_writer.handle(), event_writer.handle()}) {
      for (dds_instance_handle_t r : herding_dds::matched_readers_of(w, config.control_participant))
        last_episode_runner_readers.insert(r);
    }
  }

  void apply_controls() {
    const std::uint64_t tick = world->tick();
    auto due =
        std::stable_partition(episode.controls.begin(), episode.controls.end(),
                              [&](const PendingControl& p) { return p.control.tick > tick; });
    for (auto it = due; it != episode.controls.end(); ++it) apply_control(it->control);
    episode.controls.erase(due, episode.controls.end());
  }

  void apply_control(const herding_msgs::WorldControl& c) {
    const std::string who = "robot " + std::to_string(c.robot_id);
    try {
      switch (c.action) {
        case herding_msgs::control::kSpawn:
          world->spawn(c.robot_id, c.role == herding_msgs::kRoleDog ? Role::kDog : Role::kSheep,
                       c.x, c.y, c.yaw);
          episode.in_zone[c.robot_id] = false;
          if (!episode.controllers[c.robot_id].alive) episode.awaited_spawned.insert(c.robot_id);
          event(herding_msgs::event::kRobotJoined, c.robot_id, who + " spawned");
          break;
        case herding_msgs::control::kDespawn:
          world->despawn(c.robot_id);
          episode.in_zone.erase(c.robot_id);
          episode.pending.erase(c.robot_id);
          episode.awaited_spawned.erase(c.robot_id);
          event(herding_msgs::event::kRobotLeft, c.robot_id, who + " despawned");
          break;
        case herding_msgs::control::kFail:
          world->set_failed(c.robot_id);
          event(herding_msgs::event::kRobotFailed, c.robot_id, who + " failed");
          break;
        case herding_msgs::control::kRevive: {
          // A revived robot is the same machine put back into service where it stopped.
          const auto s = world->robot_state(c.robot_id);
          if (!s) throw WorldError("no " + who);
          if (!s->failed()) throw WorldError(who + " has not failed");
          world->despawn(c.robot_id);
          world->spawn(c.robot_id, s->role, s->x_m, s->y_m, s->yaw_rad);
          event(herding_msgs::event::kRobotRevived, c.robot_id, who + " revived");
          break;
        }
        default:
          throw WorldError("unknown action " + std::to_string(c.action));
      }
      ++episode.stats.controls_applied;
    } catch (const std::exception& e) {
      ++episode.stats.controls_rejected;
      warn("world control rejected: " + std::string(e.what()));
    }
  }

  std::set<std::uint32_t> awaited(bool starting) const {
    std::set<std::uint32_t> ids;
    for (const auto& [id, ctl] : episode.controllers) {
      if (ctl.alive && world->has_robot(id)) ids.insert(id);
    }
    if (starting) {
      for (auto id : episode.awaited_at_start) {
        if (world->has_robot(id)) ids.insert(id);
      }
    }
    for (auto id : episode.awaited_spawned) {
      if (world->has_robot(id)) ids.insert(id);
    }
    return ids;
  }

  bool all_in(const std::set<std::uint32_t>& ids) const {
    for (auto id : ids) {
      if (!episode.pending.count(id)) return false;
    }
    return true;
  }

  void apply_commands() {
    for (const auto& [id, c] : episode.pending) {
      world->set_command(id, c.linear, c.angular);
      ++episode.stats.commands_applied;
    }
    episode.pending.clear();
  }

  void step() {
    apply_controls();
    // Timed so a benchmark can tell the physics from the bus in a lockstep round.
    const auto t0 = SteadyClock::now();
    world->step_control_period();
    episode.stats.physics_s += std::chrono::duration<double>(SteadyClock::now() - t0).count();
    ++episode.stats.ticks;
    for (const auto& s : world->robot_states()) {
      if (s.role != Role::kSheep) continue;
      const bool now = in_safety_zone(s);
      bool& before = episode.in_zone[s.id];
      if (now != before) {
        event(now ? herding_msgs::event::kSheepEnteredZone : herding_msgs::event::kSheepLeftZone,
              s.id,
              "sheep " + std::to_string(s.id) + (now ? " entered" : " left") + " the safety zone");
      }
      before = now;
    }
  }

  bool lockstep_over() const {
    return stopping.load() || (config.max_ticks != 0 && world->tick() >= config.max_ticks);
  }

  // Lockstep (docs/architecture.md): publish tick k, gather every live controller's command of
  // k, step, publish k + 1. Driven from two threads under tick_mutex: the command reader's
  // listener runs it the moment the last command of a tick arrives, on Cyclone's receive
  // thread, so no thread is woken between the last command and the next WorldState
  // (measured: that wake-up was ~16-21 us of a ~150 us round, docs/performance.md); run()'s
  // thread runs it for deadlines, republishing, world controls and the end. Returns how long
  // to wait before calling it again, or a negative value when lockstep is over.
  double advance_lockstep(SteadyClock::time_point now) {
    for (;;) {
      if (!episode.lockstep.tick_open) {
        if (lockstep_over()) return -1.0;
        // Every reader matched so far gets this sample: only a later one needs a republish.
        readers_joined.store(false);
        publish_state();
        episode.lockstep.tick_open = true;
        episode.lockstep.start = episode.lockstep.last_publish = now;
      }
      const std::uint64_t tick = world->tick();
      const bool starting = tick == 0;
      const double limit_s = starting ? config.startup_timeout_s : config.command_deadline_s;
      drain_controls();
      drain_commands(tick, true);
      const auto want = awaited(starting);
      // Nobody to wait for (and past the start): the world runs on its own.
      const bool commands_in = want.empty() ? !starting : all_in(want);
      const bool awaiting_runner = starting && episode.start_received && !episode.tick0_recorded;
      bool complete = commands_in && !awaiting_runner;
      const double waited_s = std::chrono::duration<double>(now - episode.lockstep.start).count();
      if (!complete && stopping.load()) return -1.0;  // stopped mid-tick: not stepped
      if (!complete && waited_s >= limit_s) {
        std::set<std::uint32_t> missing;
        for (auto id : want) {
          if (!episode.pending.count(id)) missing.insert(id);
        }
        ++episode.stats.deadline_misses;
        if (starting) episode.awaited_at_start.clear();
        for (auto id : missing) episode.awaited_spawned.erase(id);  // waited for once, not again
        event(herding_msgs::event::kCommandDeadlineMissed, 0,
              "tick " + std::to_string(tick) + ": no " +
                  (missing.empty() ? std::string("RECORDED from the runner")
                                   : "command from robots " + join_ids(missing)) +
                  " within " + std::to_string(limit_s) + " s");
        if (episode.stats.deadline_misses <= 5 || episode.stats.deadline_misses % 100 == 0) {
          warn("tick " + std::to_string(tick) + ": stepping without commands from robots " +
               join_ids(missing) + " (" + std::to_string(episode.stats.deadline_misses) +
               " deadline misses)");
        }
        complete = true;
      }
      if (complete) {
        if (starting) episode.awaited_at_start.clear();
        apply_commands();
        step();
        episode.lockstep.tick_open = false;
        continue;
      }
      if (readers_joined.exchange(false) ||
          std::chrono::duration<double>(now - episode.lockstep.last_publish).count() >=
              config.republish_s) {
        publish_state();  // a controller that joined late missed the first one (volatile)
        episode.lockstep.last_publish = now;
      }
      // Only the runner's RECORDED missing: the control reader's waitset wakes this thread.
      if (!commands_in && arm_command_gate(want, tick)) continue;  // completed meanwhile
      return std::max(std::min(limit_s - waited_s, config.republish_s), 1e-4);
    }
  }

  // The command reader's listener: the last awaited command of the tick arrived.
  void on_commands_complete() {
    std::lock_guard<std::mutex> lock(tick_mutex);
    if (!episode.lockstep.running) return;
    try {
      if (advance_lockstep(SteadyClock::now()) < 0) {
        episode.lockstep.running = false;
        waitset.wake();
      }
    } catch (...) {
      // Never into Cyclone's thread: run() rethrows it.
      episode.lockstep.error = std::current_exception();
      episode.lockstep.running = false;
      waitset.wake();
    }
  }

  void run_lockstep() {
    {
      std::lock_guard<std::mutex> lock(tick_mutex);
      episode.lockstep.running = true;  // a reused server's listener advances from now on
    }
    command_reader.set_on_open([this] { on_commands_complete(); });
    for (;;) {
      double wait_s = 0.0;
      {
        std::lock_guard<std::mutex> lock(tick_mutex);
        if (episode.lockstep.error) std::rethrow_exception(episode.lockstep.error);
        if (!episode.lockstep.running) break;  // over, decided on the receive thread
        wait_s = advance_lockstep(SteadyClock::now());
        if (wait_s < 0) {
          episode.lockstep.running = false;
          break;
        }
      }
      waitset.wait(wait_s);
    }
  }

  void realtime_tick(SteadyClock::time_point deadline) {
    drain_controls();
    drain_commands(0, false);
    apply_commands();
    step();
    publish_state();
    while (!stopping.load()) {
      const auto now = SteadyClock::now();
      if (now >= deadline) break;
      waitset.wait(std::chrono::duration<double>(deadline - now).count());
      drain_controls();
    }
  }

  ServerStats run() {
    publish_arena();
    event(herding_msgs::event::kStarted, 0,
          std::string("world started, ") +
              (config.clock == ClockMode::kLockstep ? "lockstep" : "real time"));
    const auto period =
        std::chrono::duration<double>(world->control_period_s() / config.realtime_factor);
    // Both clocks: a real-time world that published before the recorder had matched lost
    // ticks 0-19 from the record on the secured bus (issue 28).
    if (config.wait_for_start) wait_for_start();
    auto next = SteadyClock::now();
    if (config.clock == ClockMode::kRealtime) publish_state();
    if (config.clock == ClockMode::kLockstep) {
      run_lockstep();
    } else {
      while (!lockstep_over()) {
        next += std::chrono::duration_cast<SteadyClock::duration>(period);
        realtime_tick(next);
      }
    }
    {
      std::lock_guard<std::mutex> lock(tick_mutex);
      episode.lockstep.running = false;  // a command arriving from now on is not acted upon
      // The final state, unless it is out already (real time publishes after each step).
      if (episode.published_tick != world->tick()) publish_state();
      event(herding_msgs::event::kEnded, 0,
            "world stopped at tick " + std::to_string(world->tick()) + ", " +
                std::to_string(episode.stats.deadline_misses) + " deadline misses");
    }
    // The last samples reach every reader before the writers go away (the recorder wants the
    // final state and ENDED); readers that never acknowledge cost at most the timeout, once.
    // Not under tick_mutex: the agents answer the final state, the command listener then
    // takes that mutex on the receive thread, and while it waited there it read no
    // acknowledgement either (a Cyclone trace showed the world receiving acks sent at once
    // only after its 50 ms bound, in about a third of the episodes).
    const auto flush_deadline = SteadyClock::now() + std::chrono::milliseconds(50);
    auto flush = [&](auto& writer) {
      // Each writer gets a few ms even when an earlier one used up the budget, so the warning
      // names the writers whose readers really did not answer.
      const double left_s = std::max(
          0.005, std::chrono::duration<double>(flush_deadline - SteadyClock::now()).count());
      if (!writer.wait_for_acks(left_s)) {
        warn("not every reader of " + writer.topic_name() + " acknowledged the last samples (" +
             std::to_string(writer.matched_readers()) + " matched)");
      }
    };
    flush(state_writer);
    flush(clock_writer);
    flush(event_writer);
    note_runner_readers();
    return episode.stats;
  }

  ServerConfig config;
  std::unique_ptr<World> world;  // replaced for each episode of a reused server
  const herding_dds::Participant& participant;
  herding_dds::WaitSet waitset;  // before the entities whose callbacks wake it
  std::mutex tick_mutex;         // the world and everything below, in lockstep
  // Before the entities whose listeners use it (destroyed after them).
  Episode episode;
  std::atomic<bool> readers_joined{false};
  herding_dds::Writer<herding_msgs::WorldState> state_writer;
  herding_dds::Writer<herding_msgs::Clock> clock_writer;
  herding_dds::Writer<herding_msgs::ArenaInfo> arena_writer;
  herding_dds::Writer<herding_msgs::EpisodeEvent> event_writer;
  herding_dds::GatedReader<herding_msgs::VelocityCommand> command_reader;
  herding_dds::WriterTracker command_writers;  // which robots each command writer drives
  // Which identity each command writer presents (its partition): a robot's commands only
  // from its own identity's writers (herding_dds/writer_identities.hpp).
  herding_dds::WriterIdentities command_identities{[this](dds_instance_handle_t w) {
                                                     return herding_dds::writer_partitions(
                                                         command_reader.handle(), w);
                                                   },
                                                   participant.security().has_value()};
  herding_dds::Reader<herding_msgs::WorldControl> control_reader;
  std::vector<herding_msgs::RobotState> robots;  // publish_state()'s buffer
  std::atomic<bool> stopping{false};
  std::set<dds_instance_handle_t> last_episode_runner_readers;  // note_runner_readers()
};

WorldServer::WorldServer(const ServerConfig& config, const herding_dds::Participant& participant)
    : impl_(std::make_unique<Impl>(config, participant)) {}
WorldServer::~WorldServer() = default;
ServerStats WorldServer::run() { return impl_->run(); }
void WorldServer::stop() {
  impl_->stopping.store(true);
  impl_->waitset.wake();
}
const World& WorldServer::world() const { return *impl_->world; }
void WorldServer::start_episode(const ServerConfig& config) { impl_->start_episode(config); }

}  // namespace ode_world
