#include "robot_bridge/bridge.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "herding_dds/endpoint_identity.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_dds/writer_identities.hpp"
#include "herding_live/live_bus.hpp"
#include "herding_msgs/arena_info_builder.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/bus_recorder.hpp"
#include "robot_bridge/bridge_topics.hpp"
#include "robot_bridge/ros2_fleet.hpp"
#include "robot_bridge/ros2_types.hpp"

namespace robot_bridge {

namespace {
constexpr dds_attach_t kTokenCommands = 1;
constexpr dds_attach_t kTokenEStop = 2;
constexpr dds_attach_t kTokenRos2 = 3;

// Agents' command writers carry a liveliness lease; the reader does not need one.
herding_dds::Participant make_participant(const BridgeOptions& o) {
  if (o.domain_id) return herding_dds::Participant(static_cast<dds_domainid_t>(*o.domain_id));
  return herding_dds::Participant();
}
}  // namespace

struct Bridge::Impl {
  Impl(const FleetConfig& c, BridgeOptions o)
      : config(c),
        options(std::move(o)),
        start(std::chrono::steady_clock::now()),
        participant(make_participant(options)),
        world_state_writer(participant, herding_msgs::topics::kWorldState,
                           herding_dds::QosProfile::kState),
        clock_writer(participant, herding_msgs::topics::kClock, herding_dds::QosProfile::kState),
        arena_writer(participant, herding_msgs::topics::kArenaInfo,
                     herding_dds::QosProfile::kLatched),
        command_reader(participant, herding_msgs::topics::kVelocityCommand,
                       herding_dds::QosProfile::kCommands),
        estop_reader(participant, kEStopTopic, herding_dds::QosProfile::kEvents),
        waitset(participant),
        tracker(c.robots, c.safety.stale_frames,
                static_cast<double>(c.safety.stale_frames) / c.udp.camera_rate_hz),
        safety(c.safety, c.robots) {
    for (const auto& r : config.robots) robot_roles[r.id] = r.role;
    if (!options.log) {
      options.log = [](const std::string& m) {
        std::fprintf(stderr, "robot_bridge: %s\n", m.c_str());
      };
    }
    if (!options.record_path.empty() || options.live) {
      // A participant of its own: the recorder's readers keep deeper histories than the
      // bridge's topics, and one topic cannot have two QoS in one participant. Created before
      // anything is published, so the recording starts with the first sample. The live view
      // rides on its taps (no file without --record).
      recorder_participant = std::make_unique<herding_dds::Participant>(make_participant(options));
      auto topics = bridge_topics(c);
      if (options.live) {
        herding_live::FoxgloveServerOptions server;
        server.name = "robot_bridge";
        server.address = options.live->address;
        server.port = options.live->port;
        live = std::make_unique<herding_live::LiveBus>(server);
        live->serve(&topics);
        options.log("live view on " + live->url() +
                    " (Foxglove: Open connection, Foxglove WebSocket; docs/live_view.md)");
      }
      recorder = std::make_unique<herding_recording::BusRecorder>(
          *recorder_participant, options.record_path, std::move(topics),
          herding_recording::BusRecorderOptions{"robot_bridge"});
    }
    if (c.has_transport(Transport::kUdp)) link = std::make_unique<UdpFleetLink>(c.udp);
    if (c.has_transport(Transport::kRos2)) {
      ros2 = std::make_unique<Ros2Fleet>(participant, c.robots);
      ros2->attach(&waitset, kTokenRos2);
    }
    waitset.attach_reader(command_reader.handle(), kTokenCommands);
    waitset.attach_reader(estop_reader.handle(), kTokenEStop);
    // A command writer's identity is learnt when it matches, so the commands of a writer that
    // writes and leaves before the control loop takes them are still judged by who wrote them.
    command_reader.listen(herding_dds::ReaderCallbacks{
        {},
        [this, reader = command_reader.handle()](const dds_subscription_matched_status_t&) {
          command_identities.remember(herding_dds::matched_writers(reader));
        },
        {},
        {}});
    command_identities.remember(herding_dds::matched_writers(command_reader.handle()));
    std::random_device rd;
    session_id = rd();
    publish_arena();
    // A robot is stopped from the first radio frame on: nothing moves before a command.
    const std::lock_guard<std::mutex> lock(mutex);
    send_outputs(safety.update(now()));
  }

  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void publish_arena() {
    const herding_msgs::ArenaInfoBuilder info{herding_geometry::Arena(config.arena)};
    arena_writer.write(info.message());
  }

  // Caller holds the mutex.
  void sync_poses() {
    for (const TrackedRobot& r : tracker.robots()) {
      if (r.alive) {
        safety.set_pose(r.id, SafetyFilter::Pose{r.x_m, r.y_m, r.yaw_rad});
      } else {
        safety.set_pose(r.id, std::nullopt);
      }
    }
  }

  // Caller holds the mutex.
  void publish_world_state() {
    states.clear();
    for (const TrackedRobot& r : tracker.robots()) {
      herding_msgs::RobotState s{};
      s.robot_id = r.id;
      s.role = r.role == Role::kDog ? herding_msgs::kRoleDog : herding_msgs::kRoleSheep;
      s.x = r.x_m;
      s.y = r.y_m;
      s.yaw = r.yaw_rad;
      s.linear_velocity = r.linear_mps;
      s.angular_velocity = r.angular_radps;
      s.alive = r.alive;
      states.push_back(s);
    }
    herding_msgs::WorldState ws{};
    ws.tick = tick++;
    // ROS time (the system clock, as a ROS 2 node without use_sim_time stamps), not the
    // bridge's own monotonic time, so ROS 2 tools can line the states up with other data.
    ws.stamp = herding_msgs::to_time(
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count());
    ws.session_id = session_id;
    ws.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(states);
    world_state_writer.write(ws);
    herding_msgs::Clock clock{};
    clock.clock = ws.stamp;
    clock_writer.write(clock);
    ++stats.world_states;
  }

  // Caller holds the mutex. A ROS 2 robot gets a Twist for each fresh command of its own
  // (`fresh`) and, on the bridge's ticks (`changes`), when the safety filter changed its output
  // (watchdog, e-stop, geofence, staleness, rate limit): never a copy for every pose or every
  // other robot's command (measured before: about 160 Twists/s per robot for 50 commands/s).
  // `fresh` null: every robot (start and stop).
  void send_outputs(const std::vector<SafeCommand>& out,
                    const std::set<std::uint32_t>* fresh = nullptr, bool changes = true) {
    if (link) {
      radio.commands.clear();
      radio.flags = safety.estop_engaged() ? RadioFrame::kFlagEStop : 0;
      radio.send_time_ns = static_cast<std::uint64_t>(now() * 1e9);
      for (const SafeCommand& c : out) {
        const RobotConfig* rc = config.robot(c.robot_id);
        if (rc->transport != Transport::kUdp) continue;
        radio.commands.push_back(
            to_wheels(c.robot_id, c.linear_mps, c.angular_radps, rc->wheel_separation_m));
      }
      link->send(&radio);
    }
    if (ros2) {
      for (const SafeCommand& c : out) {
        const std::pair<double, double> twist{c.linear_mps, c.angular_radps};
        const auto last = last_twist.find(c.robot_id);
        const bool changed = last == last_twist.end() || last->second != twist;
        if (fresh && !fresh->count(c.robot_id) && !(changes && changed)) continue;
        if (ros2->send(c.robot_id, c.linear_mps, c.angular_radps)) {
          ++stats.twists_sent;
          last_twist[c.robot_id] = twist;
        }
      }
    }
  }

  // A thread that fails (a DDS or socket error) stops the bridge instead of terminating the
  // process; the robots are stopped by stop() and by their firmware's radio timeout.
  template <typename Loop>
  void guarded(const char* name, Loop loop) {
    try {
      loop();
    } catch (const std::exception& e) {
      options.log(std::string(name) + " thread failed: " + e.what());
      failed.store(true);
    }
  }

  // Publishes a WorldState per fresh frame, but never more often than
  // bridge.world_state_max_rate_hz: frames in between are folded into the next one.
  void camera_loop() {
    const double min_period_s = 1.0 / config.bridge.world_state_max_rate_hz;
    bool pending = false;
    while (running.load()) {
      const double timeout_s =
          pending ? std::max(0.0, last_camera_state_s + min_period_s - now()) : 0.05;
      const VisionFrame* frame = link->receive(timeout_s);
      const std::lock_guard<std::mutex> lock(mutex);
      link_rx = link->counters();  // snapshot: receive counters are this thread's alone
      const double t = now();
      if (frame) {
        tracker.on_vision_frame(*frame, static_cast<double>(frame->capture_time_ns) * 1e-9, t);
        sync_poses();
        if (pending) ++stats.frames_coalesced;
        pending = true;
      }
      if (pending && t - last_camera_state_s >= min_period_s) {
        publish_world_state();
        last_camera_state_s = t;
        pending = false;
      }
    }
  }

  void control_loop() {
    const double period_s = 1.0 / config.bridge.rate_hz;
    double next_tick_s = now() + period_s;
    std::vector<std::pair<std::uint32_t, std::pair<double, double>>> commands;
    std::set<std::uint32_t> fresh;
    while (running.load()) {
      const auto tokens = waitset.wait(std::max(0.0, next_tick_s - now()));
      if (!running.load()) break;
      bool changed = false;
      commands.clear();
      const std::uint64_t wrong_identity = take_commands(&commands);
      std::vector<bool> estops;
      estop_reader.take_valid([&](const Bool& b) { estops.push_back(b.data); });
      std::vector<Ros2Measurement> poses;
      if (ros2) ros2->take([&](const Ros2Measurement& m) { poses.push_back(m); });

      const std::lock_guard<std::mutex> lock(mutex);
      const double t = now();
      fresh.clear();
      note_wrong_identity(wrong_identity);
      for (const auto& [id, twist] : commands) {
        ++stats.commands;
        fresh.insert(id);
        const CommandVerdict v = safety.submit(id, twist.first, twist.second, t);
        if (v == CommandVerdict::kNotFinite || v == CommandVerdict::kOutOfRange ||
            v == CommandVerdict::kUnknownRobot) {
          if (warnings_logged++ < 20) {
            options.log("command for robot " + std::to_string(id) + " " + to_string(v));
          }
        }
        changed = true;
      }
      for (const bool engaged : estops) {
        ++stats.estop_messages;
        if (engaged != safety.estop_engaged()) {
          options.log(engaged ? "E-STOP engaged: every robot stopped (latched)"
                              : "e-stop cleared: robots move again on fresh commands");
        }
        safety.set_estop(engaged, t);
        changed = true;
      }
      for (const Ros2Measurement& m : poses) {
        ++stats.ros2_measurements;
        tracker.on_pose(m.robot_id, m.x_m, m.y_m, m.yaw_rad, m.linear_mps, m.angular_radps, t);
      }
      const bool tick_due = t >= next_tick_s;
      if (tick_due) {
        next_tick_s += period_s;
        if (next_tick_s < t) next_tick_s = t + period_s;  // fell behind: do not burst
        tracker.refresh(t);
      }
      if (changed || tick_due || !poses.empty()) {
        sync_poses();
        send_outputs(safety.update(t), &fresh, tick_due);
      }
      // The camera's states count, not this loop's own: comparing with the last state of
      // either made a silent camera's fleet publish every other tick (rate_hz / 2).
      if (tick_due && t - last_camera_state_s > 1.5 * period_s) publish_world_state();
      // What is recorded reaches the file twice a second, so a killed bridge keeps it; a
      // recording error (a full disk) stops the bridge like any other failure.
      if (recorder && t - last_flush_s >= 0.5) {
        recorder->flush();
        last_flush_s = t;
      }
      (void)tokens;
    }
  }

  // Appends the commands taken to `commands`; returns how many were refused as not of their
  // robot's identity.
  std::uint64_t take_commands(
      std::vector<std::pair<std::uint32_t, std::pair<double, double>>>* commands) {
    std::uint64_t wrong_identity = 0;
    command_reader.take([&](const herding_msgs::VelocityCommand& c, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      if (!from_robots_identity(c.robot_id, info.publication_handle)) {
        ++wrong_identity;
        return;
      }
      commands->push_back({c.robot_id, {c.linear, c.angular}});
    });
    return wrong_identity;
  }

  // Caller holds the mutex.
  void note_wrong_identity(std::uint64_t n) {
    if (n == 0) return;
    stats.wrong_identity_commands += n;
    if (warnings_logged++ < 20) {
      options.log(std::to_string(n) +
                  " command(s) from a writer not of the robot's identity dropped");
    }
  }

  // A dog is driven only by its identity (dog_<id>), a sheep only by the sheep's; a robot not
  // of the fleet passes here and is refused by the safety filter as unknown.
  bool from_robots_identity(std::uint32_t robot_id, dds_instance_handle_t writer) {
    const auto role = robot_roles.find(robot_id);
    if (role == robot_roles.end()) return true;
    return command_identities.speaks_for(writer, role->second == Role::kDog
                                                     ? herding_dds::dog_identity(robot_id)
                                                     : herding_dds::kSheepIdentity);
  }

  FleetConfig config;
  BridgeOptions options;
  std::chrono::steady_clock::time_point start;
  herding_dds::Participant participant;
  // Before command_reader: its listener uses this until the reader is deleted.
  herding_dds::WriterIdentities command_identities{[this](dds_instance_handle_t w) {
                                                     return herding_dds::writer_partitions(
                                                         command_reader.handle(), w);
                                                   },
                                                   participant.security().has_value()};
  herding_dds::Writer<herding_msgs::WorldState> world_state_writer;
  herding_dds::Writer<herding_msgs::Clock> clock_writer;
  herding_dds::Writer<herding_msgs::ArenaInfo> arena_writer;
  herding_dds::Reader<herding_msgs::VelocityCommand> command_reader;
  herding_dds::Reader<Bool> estop_reader;
  std::map<std::uint32_t, Role> robot_roles;  // the fleet's, from config
  herding_dds::WaitSet waitset;
  std::unique_ptr<UdpFleetLink> link;
  std::unique_ptr<Ros2Fleet> ros2;
  std::unique_ptr<herding_live::LiveBus> live;  // outlives the recorder, whose taps serve it
  std::unique_ptr<herding_dds::Participant> recorder_participant;
  std::unique_ptr<herding_recording::BusRecorder> recorder;  // deleted before its participant
  double last_flush_s = 0.0;                                 // control thread only

  mutable std::mutex mutex;  // guards everything below
  FleetTracker tracker;
  SafetyFilter safety;
  BridgeStats stats;
  RadioFrame radio;
  std::map<std::uint32_t, std::pair<double, double>> last_twist;  // sent per ROS 2 robot
  std::vector<herding_msgs::RobotState> states;
  std::uint64_t tick = 0;
  std::uint32_t session_id = 0;
  double last_camera_state_s = -1e9;  // camera thread's last publication
  int warnings_logged = 0;
  LinkCounters link_rx;

  std::atomic<bool> running{false};
  std::atomic<bool> failed{false};
  std::thread camera_thread;
  std::thread control_thread;
};

Bridge::Bridge(const FleetConfig& config, BridgeOptions options)
    : impl_(std::make_unique<Impl>(config, std::move(options))) {}

Bridge::~Bridge() { stop(); }

void Bridge::start() {
  if (impl_->running.exchange(true)) return;
  if (impl_->link) {
    impl_->camera_thread =
        std::thread([this] { impl_->guarded("camera", [this] { impl_->camera_loop(); }); });
  }
  impl_->control_thread =
      std::thread([this] { impl_->guarded("control", [this] { impl_->control_loop(); }); });
}

void Bridge::stop() {
  if (!impl_->running.exchange(false)) return;
  impl_->waitset.wake();
  if (impl_->camera_thread.joinable()) impl_->camera_thread.join();
  if (impl_->control_thread.joinable()) impl_->control_thread.join();
  {
    // Leave every robot commanded to zero.
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->safety.set_estop(true, impl_->now());
    try {
      impl_->send_outputs(impl_->safety.update(impl_->now()));
    } catch (const std::exception& e) {
      impl_->options.log(std::string("final stop frame failed: ") + e.what());
    }
  }
  // After the final Twists, so the recording ends with them.
  if (impl_->recorder) {
    try {
      impl_->recorder->stop();
      if (!impl_->options.record_path.empty())
        impl_->options.log("recorded " + std::to_string(impl_->recorder->stats().messages) +
                           " messages to " + impl_->options.record_path);
    } catch (const std::exception& e) {
      impl_->options.log(std::string("recording failed: ") + e.what());
      impl_->failed.store(true);
    }
  }
}

BridgeStats Bridge::stats() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  BridgeStats s = impl_->stats;
  if (impl_->link) {
    s.link = impl_->link_rx;
    s.link.radio_sent = impl_->link->counters().radio_sent;  // written under the mutex
    s.link.radio_errors = impl_->link->counters().radio_errors;
  }
  s.tracker = impl_->tracker.counters();
  s.safety = impl_->safety.counters();
  s.estop_engaged = impl_->safety.estop_engaged();
  if (impl_->recorder) s.recorded_messages = impl_->recorder->stats().messages;
  return s;
}

std::vector<SafeCommand> Bridge::last_output() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->safety.last_output();
}

std::vector<TrackedRobot> Bridge::tracked() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->tracker.robots();
}

std::uint16_t Bridge::vision_port() const { return impl_->link ? impl_->link->vision_port() : 0; }

std::uint16_t Bridge::live_port() const { return impl_->live ? impl_->live->port() : 0; }

double Bridge::now_s() const { return impl_->now(); }

bool Bridge::failed() const { return impl_->failed.load(); }

}  // namespace robot_bridge
