#include "dds_episode.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "bus_guard.hpp"
#include "duration_text.hpp"
#include "herding_dds/endpoint_identity.hpp"
#include "herding_dds/episode_channel.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/security.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_dds/writer_identities.hpp"
#include "herding_live/live_bus.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/bus_recorder.hpp"
#include "process_supervisor.hpp"
#include "result_writer.hpp"
#include "start_gate.hpp"

namespace experiment_runner {

namespace hm = herding_msgs;
using herding_dds::QosProfile;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

// Timed population events go out kControlLead_ticks early: the world holds a WorldControl
// until the step of its tick, and a lockstep round is far shorter than the runner's path
// from a tap to the world's reader, so a control sent one tick early arrived a tick late
// (found by the parity test). A joining dog's process starts one tick early: its robot
// appears a tick later and the world waits for its first command (architecture.md).
constexpr std::uint64_t kControlLead_ticks = 50;

// What a child counted (its --stats file) as faults of the episode: stale and refused
// commands, refused controls (the world's), peer waits that timed out and the samples an
// agent's validation dropped ("agent.<kind>") (docs/reliability.md).
void note_child_stats(const std::string& path, EpisodeMonitor* monitor) {
  std::ifstream in(path);
  if (!in) return;  // a child that was killed wrote none; its exit is the fault reported
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return;
  const double t = monitor->time_s();
  for (const char* k :
       {"stale_commands", "future_commands", "unknown_robot_commands", "foreign_commands",
        "wrong_identity_commands", "foreign_controls", "controls_rejected"}) {
    if (j.contains(k)) monitor->note_fault(k, j[k].get<std::uint64_t>(), t, {{"by", "ode_world"}});
  }
  const auto units = j.find("units");
  if (units == j.end() || !units->is_array()) return;
  for (const nlohmann::json& u : *units) {
    const std::string who = u.value("what", "agent");
    monitor->note_fault("peer_wait_timeouts", u.value("peer_wait_timeouts", 0ULL), t,
                        {{"by", who}});
    const auto dropped = u.find("dropped");
    if (dropped == u.end() || !dropped->is_object()) continue;
    for (auto it = dropped->begin(); it != dropped->end(); ++it) {
      // What the agent's validation dropped (docs/agents.md), under its own name.
      if (it.key() == "lockstep.peer_wait_timeout") continue;  // counted above
      // Tick 0 waits for the latched ArenaInfo: the start barrier, not a fault.
      if (it.key() == "arena_info.missing") continue;
      monitor->note_fault("agent." + it.key(), it.value().get<std::uint64_t>(), t, {{"by", who}});
    }
  }
}

// What a child that exited wrote as its controller's exception (--stats "controller_error";
// herding_agents' RuntimeStats), if it did: the episode then ends `error` with that text, as
// the in-process engine ends it (issue 28), not as a child that failed.
std::optional<std::string> controller_error(const std::string& stats_path) {
  std::ifstream in(stats_path);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("units") || !j["units"].is_array()) return std::nullopt;
  for (const nlohmann::json& u : j["units"]) {
    if (u.contains("controller_error") && u["controller_error"].is_string())
      return u["controller_error"].get<std::string>();
  }
  return std::nullopt;
}

// The --stats file of a child by its supervisor name ("dog_agent[3]" -> dog_3.stats.json).
std::string stats_file_of(const std::string& child) {
  const std::string dog = "dog_agent[";
  if (child.rfind(dog, 0) == 0)
    return "dog_" + child.substr(dog.size(), child.size() - dog.size() - 1) + ".stats.json";
  return child + ".stats.json";
}

// The credentials of a secured episode (`dir` empty: unsecured): the runner's own, after
// checking that every role of the episode has its files, so nothing starts without them.
std::optional<herding_dds::SecurityFiles> episode_security(const std::string& dir,
                                                           const Scenario& s) {
  if (dir.empty()) return std::nullopt;
  for (const std::string& role : {std::string("world"), std::string("sheep")})
    herding_dds::check_security_files({dir, role});
  for (const auto* d : s.dogs_list())
    herding_dds::check_security_files({dir, "dog_" + std::to_string(d->id)});
  return herding_dds::SecurityFiles{dir, "runner"};
}

// One participant: the runner reads WorldState and ImmuneSignal through the recorder's
// readers (taps), so the world and the dogs send each sample to this process once.
// Secured: every process presents its role's identity, and access control (the signed
// permissions) refuses any other writer before a sample of it arrives.
struct RunnerBus {
  explicit RunnerBus(const std::optional<herding_dds::SecurityFiles>& security)
      : participant(std::nullopt, security) {}
  herding_dds::Participant participant;
  herding_dds::Writer<hm::WorldControl> control{participant, hm::topics::kWorldControl,
                                                QosProfile::kEvents};
  herding_dds::Writer<hm::EpisodeEvent> events{participant, hm::topics::kEpisodeEvent,
                                               QosProfile::kEvents};
  herding_dds::WaitSet waitset{participant};  // woken by the taps when the episode is over
};

// How long a reused child may take to answer an episode command (reading its configuration,
// building a world) before it is taken for lost.
constexpr double kEpisodeCommandTimeout_s = 10.0;

}  // namespace

struct ReusedProcesses::State {
  std::string logs_dir;
  int sets = 0;
  std::optional<RunnerBus> bus;
  std::string security_dir;  // the bus's credentials
  ProcessSupervisor sup;
  std::map<std::string, herding_dds::LineChannel> channels;  // child name -> its channel
  bool running() const { return !channels.empty(); }
  // Every child stopped (SIGINT, then SIGKILL); their exits.
  std::vector<ChildExit> stop() {
    channels.clear();
    return sup.stop_all(3.0);
  }
  // Sends each (child, line), then waits for each child's answer; false, with `why`, unless
  // every one answered `expected`.
  bool command(const std::vector<std::pair<std::string, std::string>>& lines,
               const std::string& expected, std::string* why) {
    for (const auto& [name, line] : lines) {
      const auto it = channels.find(name);
      if (it == channels.end() || !it->second.send(line)) {
        *why = name + " is not there to take '" + line + "'";
        return false;
      }
    }
    for (const auto& [name, line] : lines) {
      bool closed = false;
      std::optional<std::string> answer;
      try {
        answer = channels.at(name).read_line(kEpisodeCommandTimeout_s, &closed);
      } catch (const std::exception& e) {
        *why = name + ": " + e.what();
        return false;
      }
      if (!answer || *answer != expected) {
        *why = name + " answered '" + line + "' with " +
               (answer   ? "'" + *answer + "'"
                : closed ? std::string("nothing (it closed its channel)")
                         : "nothing within " + duration_text(kEpisodeCommandTimeout_s));
        return false;
      }
    }
    return true;
  }
};

ReusedProcesses::ReusedProcesses(std::string logs_dir) : state(std::make_unique<State>()) {
  state->logs_dir = std::move(logs_dir);
}

ReusedProcesses::~ReusedProcesses() {
  if (state) state->stop();  // the children before the bus they talk to
}

int ReusedProcesses::sets_started() const { return state->sets; }

namespace {

// One DDS episode, in the phases run() names. The recorder's taps (its receive thread) and
// the runner's thread share the monitor and the progress state, under mutex_. Members are
// destroyed in reverse order: the recorder (and with it the taps) first, the bus last.
class DdsEpisode {
 public:
  DdsEpisode(const EpisodePlan& plan, const DdsEpisodeOptions& o, ReusedProcesses::State* reuse);
  EpisodeResult run();

 private:
  // Phases, in order.
  std::string find_executables();  // the error, empty if all are found
  void write_configs();
  std::optional<EpisodeResult> open_bus();
  std::optional<EpisodeResult> start_processes();
  bool continue_processes();  // reused children: the next episode on them
  void supervise();
  void end_episode();
  EpisodeResult finish(Outcome forced, const std::string& reason);

  // Parts of them.
  void start_dog(std::uint32_t id);
  void spawn(const std::string& name, std::vector<std::string> argv, const std::string& log_file,
             const std::map<std::string, std::string>& env);
  void end_children();  // reused: 'end' to each, or every child stopped
  void start_due_dogs();
  void dispatch_due_events();
  void send_control(const EventSpec& e);
  void kill_due_agents();
  void on_world_state(const hm::WorldState& w, dds_instance_handle_t writer);
  void on_immune_signal(const hm::ImmuneSignal& sig, dds_instance_handle_t writer);
  void on_episode_event(const hm::EpisodeEvent& ev, dds_instance_handle_t writer);
  // The environment that gives a child its role's identity (empty when unsecured).
  std::map<std::string, std::string> identity(const std::string& role) const;
  void note_faults_at_end();  // what the children and the guard counted
  bool watcher_ready();       // under mutex_: no live wait, or a client watches (or it timed out)
  bool keep_supervising();    // under mutex_; false sets forced_/reason_ or the monitor ended
  void flush_recorder();
  nlohmann::json note_cpu_times();

  const EpisodePlan& plan_;
  const Scenario& s_;  // plan_.scenario
  const DdsEpisodeOptions& o_;
  const Clock::time_point wall_start_ = Clock::now();
  rusage self_at_start_{};  // this process may run several episodes
  EpisodeMonitor monitor_;
  ResultWriter results_;
  std::string world_exe_, dog_exe_, sheep_exe_;
  std::string cfg_dir_, logs_;
  // Lockstep episodes are throughput work: children run SCHED_BATCH, so a process that wakes
  // a peer with a sample is not preempted by it before its own next send (herding_dds
  // scheduling.hpp). In real time they keep the default policy.
  std::string sched_;
  std::set<std::uint32_t> dogs_at_start_;  // ids of the dogs present at tick 0
  const bool wait_for_start_;              // recorded episodes: START once the recorder matched
  std::optional<StartGate> start_gate_;    // with wait_for_start_, once the bus is open
  EpisodeResult result_;
  std::optional<Clock::time_point> first_state_at_, finished_at_;
  std::vector<ChildExit> reaped_;  // every child that has exited, for its CPU time
  // Reused children: what they had used when this episode began (subtracted), and what they
  // had used when it ended, still running.
  std::vector<ChildExit> cpu_at_start_, cpu_at_end_;
  ReusedProcesses::State* const reuse_;  // null: this episode's own processes and bus
  std::optional<RunnerBus> own_bus_;
  RunnerBus* bus_ = nullptr;
  // The children follow this episode's world session only, and the world obeys only the
  // runner's participant's WorldControl: another episode or a rogue on the domain cannot
  // steer them.
  const std::uint32_t session_ = BusGuard::new_session_id();
  const std::vector<std::string> session_args_{"--session", std::to_string(session_)};
  ProcessSupervisor own_sup_;
  ProcessSupervisor& sup_;
  // Shared with the taps.
  std::mutex mutex_;
  std::size_t next_event_ = 0;
  Clock::time_point last_progress_ = Clock::now();
  bool got_first_ = false;
  std::uint64_t tick_ = 0;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> dog_starts_;   // (control tick, dog id)
  std::vector<std::pair<std::uint64_t, std::uint32_t>> agent_kills_;  // (tick, robot id)
  std::shared_ptr<herding_dds::WriterIdentities> signal_identities_;  // guard_'s
  std::optional<BusGuard> guard_;  // outlives the recorder, whose taps consult it
  // How the runner's thread ended the episode, if it did.
  Outcome forced_ = Outcome::kRunning;
  std::string reason_;
  // The live view outlives the recorder, whose taps serve it.
  std::optional<herding_live::LiveBus> live_;
  std::optional<Clock::time_point> watcher_wait_since_;
  bool watcher_gave_up_ = false;
  std::optional<herding_recording::BusRecorder> recorder_;
};

DdsEpisode::DdsEpisode(const EpisodePlan& plan, const DdsEpisodeOptions& o,
                       ReusedProcesses::State* reuse)
    : plan_(plan),
      s_(plan.scenario),
      o_(o),
      monitor_(plan, plan.realtime ? "dds-realtime" : "dds-lockstep",
               EpisodeMonitor::kSignalLagTicks),
      results_(o.out_dir),
      cfg_dir_(o.out_dir + "/config"),
      logs_(o.out_dir + "/logs/"),
      sched_(plan.realtime ? "default" : "batch"),
      wait_for_start_(plan.recorded),
      reuse_(reuse),
      sup_(reuse ? reuse->sup : own_sup_) {
  getrusage(RUSAGE_SELF, &self_at_start_);
  monitor_.expect_signal_every_tick(!plan.realtime);
  std::set<std::uint32_t> dog_ids;
  for (const auto* d : s_.dogs_list()) {
    if (d->present_at_start) dogs_at_start_.insert(d->id);
    dog_ids.insert(d->id);
  }
  std::set<std::uint32_t> robot_ids;
  for (const auto& r : s_.robots) robot_ids.insert(r.id);
  // Dog N's signals only from dog_N's writers (herding_dds/writer_identities.hpp).
  signal_identities_ = std::make_shared<herding_dds::WriterIdentities>(
      [this](dds_instance_handle_t w) {
        return recorder_ ? recorder_->writer_partitions(hm::topics::kImmuneSignal, w)
                         : std::nullopt;
      },
      !o_.security_dir.empty());
  guard_.emplace(
      session_, dog_ids, robot_ids,
      [this](const std::string& topic, dds_instance_handle_t w) {
        return recorder_ ? recorder_->writer_participant(topic, w) : std::nullopt;
      },
      [ids = signal_identities_](dds_instance_handle_t w, std::uint32_t dog) {
        return ids->speaks_for(w, herding_dds::dog_identity(dog));
      });
}

EpisodeResult DdsEpisode::run() {
  std::filesystem::create_directories(o_.out_dir + "/logs");
  if (std::string error = find_executables(); !error.empty()) return finish(Outcome::kError, error);
  write_configs();
  if (auto failed = open_bus()) return *failed;
  if (auto failed = start_processes()) return *failed;
  supervise();
  end_episode();
  std::lock_guard<std::mutex> lock(mutex_);
  return finish(forced_, reason_);
}

// Executables first: nothing starts if one is missing.
std::string DdsEpisode::find_executables() {
  world_exe_ = o_.world_exe.empty() ? find_executable("ode_world", "ode_world") : o_.world_exe;
  dog_exe_ = o_.dog_exe.empty() ? find_executable("herding_agents", "dog_agent") : o_.dog_exe;
  sheep_exe_ =
      o_.sheep_exe.empty() ? find_executable("herding_agents", "sheep_agent") : o_.sheep_exe;
  for (const auto& [what, path, variable] :
       {std::tuple<std::string, std::string, std::string>{"ode_world", world_exe_, "ODE_WORLD"},
        {"dog_agent", dog_exe_, "DOG_AGENT"},
        {"sheep_agent", sheep_exe_, "SHEEP_AGENT"}}) {
    if (path.empty()) {
      return what +
             " executable not found (build its package, source install/setup.bash, or set "
             "HERDING_" +
             variable + "_EXE)";
    }
  }
  return {};
}

void DdsEpisode::write_configs() { ProcessConfigs::make(plan_).write(cfg_dir_); }

// The runner's writers, then the recorder, whose taps drive the monitor and the events.
std::optional<EpisodeResult> DdsEpisode::open_bus() {
  try {
    auto security = episode_security(o_.security_dir, s_);
    if (reuse_ == nullptr) {
      bus_ = &own_bus_.emplace(security);
    } else {
      if (!reuse_->bus || reuse_->security_dir != o_.security_dir) {
        reuse_->stop();
        reuse_->bus.reset();
        reuse_->bus.emplace(security);
        reuse_->security_dir = o_.security_dir;
      }
      bus_ = &*reuse_->bus;
    }
  } catch (const std::exception& e) {
    return finish(Outcome::kError, e.what());
  }
  last_progress_ = Clock::now();  // the start-up timeout counts from here
  // The world publishes tick 0 only once its writers have matched our readers in turn (the
  // other side of the match; ode_world's clock.wait_for_start).
  if (wait_for_start_) {
    start_gate_.emplace(bus_->control, dogs_at_start_, [this] { bus_->waitset.wake(); });
  }
  herding_recording::RecorderTaps taps;
  taps.on_world_state = [this](const hm::WorldState& w, dds_instance_handle_t writer) {
    on_world_state(w, writer);
  };
  taps.on_immune_signal = [this](const hm::ImmuneSignal& sig, dds_instance_handle_t writer) {
    on_immune_signal(sig, writer);
  };
  taps.on_episode_event = [this](const hm::EpisodeEvent& ev, dds_instance_handle_t writer) {
    on_episode_event(ev, writer);
  };
  auto topics = herding_recording::herding_topics(taps);
  if (o_.live) {
    try {
      herding_live::FoxgloveServerOptions server;
      server.name = "experiment_runner " + s_.name;
      server.address = o_.live->address;
      server.port = o_.live->port;
      live_.emplace(server);
      live_->serve(&topics);
    } catch (const std::exception& e) {
      return finish(Outcome::kError, e.what());
    }
    // Said even with --quiet: it is what the user opens (and what tests wait for).
    std::cerr << "experiment_runner: live view on " << live_->url()
              << " (Foxglove: Open connection, Foxglove WebSocket; layout "
                 "docs/foxglove_layout.json)\n";
  }
  try {
    recorder_.emplace(bus_->participant, o_.record ? o_.out_dir + "/bus.mcap" : std::string(),
                      std::move(topics),
                      herding_recording::BusRecorderOptions{"experiment_runner"});
  } catch (const std::exception& e) {
    for (const auto& exit : sup_.stop_all()) reaped_.push_back(exit);
    return finish(Outcome::kError, std::string("bus recorder: ") + e.what());
  }
  return std::nullopt;
}

std::map<std::string, std::string> DdsEpisode::identity(const std::string& role) const {
  if (o_.security_dir.empty()) return {};
  return {{herding_dds::kSecurityDirEnv, o_.security_dir}, {herding_dds::kIdentityEnv, role}};
}

void DdsEpisode::start_dog(std::uint32_t id) {
  const std::string dog = "dog_" + std::to_string(id);
  std::vector<std::string> argv = {dog_exe_,     "--config",         cfg_dir_ + "/dogs.yaml",
                                   "--robot-id", std::to_string(id), "--sched",
                                   sched_,       "--stats",          logs_ + dog + ".stats.json"};
  // The strategy and its parameters come from dogs.yaml alone (ProcessConfigs), so reused
  // processes serve every strategy of a batch the way fresh ones do.
  argv.insert(argv.end(), session_args_.begin(), session_args_.end());
  if (o_.security_dir.empty()) argv.push_back("--insecure");  // agents default to secured
  spawn("dog_agent[" + std::to_string(id) + "]", argv, dog + ".log", identity(dog));
}

// Reused: the child serves episodes (--episodes) on a channel kept here, its log in the
// worker's folder; else its log in this episode's.
void DdsEpisode::spawn(const std::string& name, std::vector<std::string> argv,
                       const std::string& log_file, const std::map<std::string, std::string>& env) {
  if (reuse_ == nullptr) {
    sup_.start(name, argv, logs_ + log_file, env);
    return;
  }
  argv.push_back("--episodes");
  auto [channel, child_end] = herding_dds::LineChannel::socket_pair();
  const std::string stem = log_file.substr(0, log_file.rfind('.'));
  const std::string log =
      reuse_->logs_dir + "/" + stem + "." + std::to_string(reuse_->sets) + ".log";
  try {
    sup_.start(name, argv, log, env, child_end);
  } catch (...) {
    ::close(child_end);
    throw;
  }
  ::close(child_end);
  reuse_->channels.insert_or_assign(name, std::move(channel));
}

std::optional<EpisodeResult> DdsEpisode::start_processes() {
  if (reuse_ != nullptr && reuse_->running()) {
    if (continue_processes()) return std::nullopt;
    reuse_->stop();  // a fresh set below; the old one's CPU is none of this episode's
    cpu_at_start_.clear();
  }
  if (reuse_ != nullptr) {
    ++reuse_->sets;
    std::filesystem::create_directories(reuse_->logs_dir);
  }
  std::unique_lock<std::mutex> start_lock(mutex_);  // a tap may start a dog too
  try {
    // The seed, like everything else about the world, is in its files (physics.seed).
    std::vector<std::string> wargv = {world_exe_,
                                      "--config",
                                      cfg_dir_ + "/world.yaml",
                                      "--sched",
                                      sched_,
                                      "--control-from",
                                      herding_dds::participant_guid(bus_->participant),
                                      "--stats",
                                      logs_ + "ode_world.stats.json"};
    wargv.insert(wargv.end(), session_args_.begin(), session_args_.end());
    if (plan_.realtime) wargv.push_back("--realtime");
    spawn("ode_world", wargv, "ode_world.log", identity("world"));
    for (const auto* d : s_.dogs_list())
      if (d->present_at_start) start_dog(d->id);
    std::string sheep_ids;
    for (const auto* sh : s_.sheep_list())
      sheep_ids += (sheep_ids.empty() ? "" : ",") + std::to_string(sh->id);
    std::vector<std::string> sargv = {sheep_exe_,    "--config", cfg_dir_ + "/sheep.yaml",
                                      "--robot-ids", sheep_ids,  "--sched",
                                      sched_,        "--stats",  logs_ + "sheep_agent.stats.json"};
    sargv.insert(sargv.end(), session_args_.begin(), session_args_.end());
    if (o_.security_dir.empty()) sargv.push_back("--insecure");
    spawn("sheep_agent", sargv, "sheep_agent.log", identity("sheep"));
  } catch (const std::exception& e) {
    for (const auto& exit : reuse_ ? reuse_->stop() : sup_.stop_all()) reaped_.push_back(exit);
    start_lock.unlock();  // stop() waits for running taps, which take the lock
    recorder_->stop();
    start_lock.lock();
    return finish(Outcome::kError, e.what());
  }
  start_lock.unlock();
  if (o_.verbose) {
    std::cerr << "experiment_runner: started " << sup_.running() << " processes (logs in " << logs_
              << ")\n";
  }
  return std::nullopt;
}

// The agents first, then the world: once the world has its episode it publishes the new
// session, and every agent must follow it by then. Each was ended with the last episode, its
// last answers acknowledged, so nothing of that one reaches this one.
bool DdsEpisode::continue_processes() {
  auto line = [&](const std::string& config, const std::string& stats) {
    herding_dds::EpisodeCommand c;
    c.kind = herding_dds::EpisodeCommand::Kind::kEpisode;
    c.session_id = session_;
    c.config_path = cfg_dir_ + "/" + config;
    c.stats_path = logs_ + stats;
    return herding_dds::format_episode_command(c);
  };
  std::vector<std::pair<std::string, std::string>> agents = {
      {"sheep_agent", line("sheep.yaml", "sheep_agent.stats.json")}};
  for (const auto* d : s_.dogs_list()) {
    const std::string id = std::to_string(d->id);
    agents.emplace_back("dog_agent[" + id + "]", line("dogs.yaml", "dog_" + id + ".stats.json"));
  }
  std::string why;
  bool ok = reuse_->channels.size() == agents.size() + 1;
  if (!ok) why = "the kept processes are not this episode's";
  cpu_at_start_ = sup_.cpu_so_far();
  ok = ok && reuse_->command(agents, "ready", &why) &&
       reuse_->command({{"ode_world", line("world.yaml", "ode_world.stats.json")}}, "ready", &why);
  if (!ok && o_.verbose) {
    std::cerr << "experiment_runner: reused processes: " << why << "; starting new ones\n";
  }
  return ok;
}

void DdsEpisode::start_due_dogs() {
  for (auto it = dog_starts_.begin(); it != dog_starts_.end();) {
    if (tick_ + 1 >= it->first) {
      start_dog(it->second);
      it = dog_starts_.erase(it);
    } else {
      ++it;
    }
  }
}

void DdsEpisode::dispatch_due_events() {
  start_due_dogs();
  while (next_event_ < s_.events.size() &&
         tick_ + kControlLead_ticks >= tick_at(s_, s_.events[next_event_].at_s)) {
    const EventSpec& e = s_.events[next_event_++];
    if (e.kind == EventKind::kKillAgent) {
      agent_kills_.emplace_back(tick_at(s_, e.at_s), e.robot_id);  // at its very tick
      continue;
    }
    if (e.kind == EventKind::kCommLoss || e.kind == EventKind::kSensorNoise) {
      monitor_.note_event(e.at_s, to_string(e.kind), {{"duration_s", e.duration_s}});
      continue;  // applied by the agents from their config (faults)
    }
    send_control(e);
  }
  start_due_dogs();
}

// A kill_agent event due: the process is killed and the episode ends child_failed at that
// tick, as the in-process engine ends it (the states after it are not judged).
void DdsEpisode::kill_due_agents() {
  for (const auto& [tick, robot_id] : agent_kills_) {
    if (tick_ < tick || monitor_.finished()) continue;
    const std::string name = agent_process_of(s_, robot_id);
    monitor_.note_event(static_cast<double>(tick) / s_.control_rate_hz, "kill_agent",
                        {{"process", name}});
    sup_.kill(name, SIGKILL);
    monitor_.note_fault("agent_killed", 1, monitor_.time_s(), {{"robot_id", robot_id}});
    forced_ = Outcome::kChildFailed;  // the others are stopped, not asked to end
    reason_ = agent_killed_reason(s_, robot_id, tick);
    monitor_.abort(forced_, reason_);
  }
}

void DdsEpisode::send_control(const EventSpec& e) {
  hm::WorldControl c{};
  c.tick = tick_at(s_, e.at_s);
  c.robot_id = e.robot_id;
  const RobotSpec* r = s_.find(e.robot_id);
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
      for (const auto& p : plan_.placements) {
        if (p.id == e.robot_id) {
          c.x = p.pose.x_m;
          c.y = p.pose.y_m;
          c.yaw = p.pose.yaw_rad;
        }
      }
      if (r && r->role == Role::kDog) dog_starts_.emplace_back(c.tick, e.robot_id);
    }
  }
  bus_->control.write(c);
  monitor_.note_event(e.at_s, to_string(e.kind),
                      {{"robot", r ? r->name : std::to_string(e.robot_id)}});
}

void DdsEpisode::on_world_state(const hm::WorldState& w, dds_instance_handle_t writer) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!guard_->accept_world_state(w, writer)) return;
  }
  WorldObs obs;
  obs.tick = w.tick;
  obs.time_s = hm::to_seconds(w.stamp);
  for (uint32_t i = 0; i < w.robots._length; ++i) {
    const auto& r = w.robots._buffer[i];
    obs.robots.push_back(
        {r.robot_id, r.role == hm::kRoleDog ? Role::kDog : Role::kSheep, r.x, r.y, r.yaw, r.alive});
  }
  if (start_gate_) start_gate_->on_world_state(w.tick);
  std::lock_guard<std::mutex> lock(mutex_);
  if (monitor_.finished()) return;
  if (!got_first_ || w.tick > tick_) last_progress_ = Clock::now();
  // The episode phase starts with tick 1: tick 0 is republished until every controller has
  // answered it, which is the start barrier, so start-up.
  if (!first_state_at_ && w.tick >= 1) first_state_at_ = last_progress_;
  got_first_ = true;
  tick_ = std::max(tick_, static_cast<std::uint64_t>(w.tick));
  monitor_.observe(obs);
  try {
    dispatch_due_events();
    kill_due_agents();
  } catch (const std::exception& e) {
    monitor_.abort(Outcome::kError, std::string("timed event: ") + e.what());
  }
  if (monitor_.finished()) bus_->waitset.wake();
}

void DdsEpisode::on_immune_signal(const hm::ImmuneSignal& sig, dds_instance_handle_t writer) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!guard_->accept_signal(sig, writer)) return;
    if (sig.level != hm::kLevelAllocation && sig.level != hm::kLevelMotion) return;
    monitor_.note_signal(sig.sender, sig.tick, sig.level == hm::kLevelMotion, sig.target_sheep_id,
                         sig.chosen_antibody);
  }
  if (start_gate_) start_gate_->on_signal(sig.sender, sig.tick);
}

// A lost controller or a missed deadline, as the world reports it, is a fault of the episode.
void DdsEpisode::on_episode_event(const hm::EpisodeEvent& ev, dds_instance_handle_t writer) {
  const bool lost = ev.kind == hm::event::kControllerLost;
  if (!lost && ev.kind != hm::event::kCommandDeadlineMissed) return;  // the runner's own too
  std::lock_guard<std::mutex> lock(mutex_);
  // After the end every child is stopped at once: a controller lost then is the teardown.
  if (monitor_.finished() || !guard_->accept_event(ev, writer)) return;
  monitor_.note_fault(lost ? "controller_lost" : "deadline_missed", 1, hm::to_seconds(ev.stamp),
                      {{"tick", ev.tick}, {"robot_id", ev.robot_id}, {"detail", ev.detail}});
  if (!lost) return;
  // A controller that threw: its process wrote the exception to its stats file before its
  // writers went away, and the world steps on without it, so a lockstep episode reached its
  // time limit before the process's exit was polled. It ends `error` here, as in process.
  const std::string child = agent_process_of(s_, ev.robot_id);
  if (const auto threw = controller_error(logs_ + stats_file_of(child))) {
    monitor_.note_fault("controller_exception", 1, monitor_.time_s(), {{"by", child}});
    forced_ = Outcome::kError;
    reason_ = *threw;
    monitor_.abort(forced_, reason_);
    bus_->waitset.wake();
  }
}

// The lockstep or real-time episode: the taps drive it; this thread sends START, watches
// the children, Ctrl-C and the clock, and flushes the recording.
void DdsEpisode::supervise() {
  auto last_flush = Clock::now();
  for (;;) {
    bool starting = true, watched = true;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!keep_supervising()) break;
      starting = !got_first_;
      watched = watcher_ready();
    }
    // START and RECORDED are written here, without mutex_ (as the end's EpisodeEvent): the
    // recorder delivers each to its own reader on this thread under its tap lock, which a
    // WorldState tap on Cyclone's thread may hold while it waits for mutex_, or while it told
    // the gate about tick 0. Written from a tap, RECORDED beside a resent START deadlocked so.
    if (start_gate_) start_gate_->poll(*recorder_, !starting, watched);
    bus_->waitset.wait(starting ? 0.002 : 0.05);  // start-up: START goes out as soon as it can
    // A killed runner keeps everything up to the last flush: flush twice a second.
    if (seconds_since(last_flush) > 0.5) {
      flush_recorder();
      if (forced_ != Outcome::kRunning) break;
      last_flush = Clock::now();
    }
  }
  finished_at_ = Clock::now();
}

bool DdsEpisode::keep_supervising() {
  if (monitor_.finished()) return false;
  if (o_.interrupted()) {
    forced_ = Outcome::kInterrupted;
    reason_ = "interrupted (Ctrl-C): every child stopped, partial results kept";
    return false;
  }
  for (const auto& exit : sup_.poll()) {
    reaped_.push_back(exit);
    if (const auto threw = controller_error(logs_ + stats_file_of(exit.name))) {
      forced_ = Outcome::kError;
      reason_ = *threw;
      monitor_.note_fault("controller_exception", 1, monitor_.time_s(), {{"by", exit.name}});
    } else if (forced_ == Outcome::kRunning) {
      forced_ = Outcome::kChildFailed;
      reason_ = exit.describe() + " during the episode; last lines of its log:\n" +
                sup_.log_tail(exit.name);
    }
  }
  if (forced_ != Outcome::kRunning) return false;
  const double quiet_s = seconds_since(last_progress_);
  if (!got_first_ && quiet_s > o_.startup_timeout_s) {
    forced_ = Outcome::kError;
    reason_ =
        "no WorldState within " + duration_text(o_.startup_timeout_s) +
        " of start (recorder matched " +
        std::to_string(recorder_->matched_writers(hm::topics::kWorldState)) + " world, " +
        std::to_string(recorder_->matched_writers(hm::topics::kVelocityCommand)) + " command and " +
        std::to_string(recorder_->matched_writers(hm::topics::kImmuneSignal)) + " signal writers)";
    return false;
  }
  if (got_first_ && quiet_s > o_.stall_timeout_s) {
    forced_ = Outcome::kError;
    reason_ = stall_reason(o_.stall_timeout_s, tick_);
    return false;
  }
  return true;
}

// --live-wait: the episode starts once someone watches it (a Foxglove client subscribed to the
// scene), or after live_wait_s, within the world's own start-up timeout.
bool DdsEpisode::watcher_ready() {
  if (!live_ || !o_.live_wait || watcher_gave_up_) return true;
  if (live_->scene_subscribers() > 0) return true;
  if (!watcher_wait_since_) {
    watcher_wait_since_ = Clock::now();
    std::cerr << "experiment_runner: waiting up to " << duration_text(o_.live_wait_s)
              << " for a Foxglove client to subscribe to " << herding_live::LiveBus::kSceneTopic
              << "\n";
  }
  if (seconds_since(*watcher_wait_since_) <= o_.live_wait_s) return false;
  std::cerr << "experiment_runner: nobody watches; starting\n";
  watcher_gave_up_ = true;
  return true;
}

void DdsEpisode::flush_recorder() {
  try {
    recorder_->flush();
  } catch (const std::exception& e) {
    forced_ = Outcome::kError;
    reason_ = e.what();
  }
}

// Tells the bus the episode ended, stops the children, closes the recording.
void DdsEpisode::end_episode() {
  hm::EpisodeEvent ev{};
  std::string detail;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ev.tick = tick_;
    ev.stamp = hm::to_time(monitor_.time_s());
    ev.kind = hm::event::kEnded;
    detail = monitor_.finished() ? to_string(monitor_.outcome()) : to_string(forced_);
  }
  // Written without mutex_: the recorder delivers our own EpisodeEvent to its tap at once, on
  // this thread, under its tap lock, while a tap on Cyclone's thread may hold that lock and
  // wait for mutex_ (a deadlock the attack tests met).
  ev.detail = detail.data();
  bus_->events.write(ev);
  // Every child waits, before it exits, until its last samples are acknowledged (by the
  // recorder among others), so stopping them at once loses nothing. All at once: the agents
  // need nothing from the world after the end, and stopping the world first cost its whole
  // shutdown (~15-20 ms) on top of theirs.
  bus_->events.wait_for_acks(0.5);
  if (reuse_ != nullptr) {
    end_children();
  } else {
    for (const auto& exit : sup_.stop_all(3.0)) reaped_.push_back(exit);
  }
  try {
    recorder_->stop();
  } catch (const std::exception& e) {
    if (forced_ == Outcome::kRunning) {
      forced_ = Outcome::kError;
      reason_ = e.what();
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  note_faults_at_end();
}

// Reused children stay for the next episode once they have ended this one: their stats are
// written and their last answers acknowledged. After a fault (a child gone, Ctrl-C, a stall)
// or a child that does not end, every child is stopped and the next episode starts new ones.
void DdsEpisode::end_children() {
  Outcome forced;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    forced = forced_;
  }
  std::vector<std::pair<std::string, std::string>> ends;
  for (const auto& [name, channel] : reuse_->channels) ends.emplace_back(name, "end");
  std::string why;
  if (forced == Outcome::kRunning && reuse_->running() && reuse_->command(ends, "ended", &why)) {
    cpu_at_end_ = sup_.cpu_so_far();
    return;
  }
  if (!why.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    monitor_.note_fault("reused_process_not_ended", 1, monitor_.time_s(),
                        {{"by", "experiment_runner"}, {"detail", why}});
  }
  for (const auto& exit : reuse_->stop()) reaped_.push_back(exit);
}

void DdsEpisode::note_faults_at_end() {
  note_child_stats(logs_ + "ode_world.stats.json", &monitor_);
  note_child_stats(logs_ + "sheep_agent.stats.json", &monitor_);
  for (const auto* d : s_.dogs_list())
    note_child_stats(logs_ + "dog_" + std::to_string(d->id) + ".stats.json", &monitor_);
  for (const auto& [kind, n] : guard_->rejected())
    monitor_.note_fault("rejected." + kind, n, monitor_.time_s(), {{"by", "experiment_runner"}});
}

// The result and the episode's files. Called with mutex_ held or with no tap running.
EpisodeResult DdsEpisode::finish(Outcome forced, const std::string& reason) {
  if (forced != Outcome::kRunning) monitor_.abort(forced, reason);
  result_.outcome = monitor_.outcome();
  const auto now = Clock::now();
  result_.wall_time_s = seconds_between(wall_start_, now);
  result_.sim_time_s = monitor_.time_s();
  result_.realtime_factor = result_.wall_time_s > 0 ? result_.sim_time_s / result_.wall_time_s : 0;
  // An episode that never reached tick 1 (a stall at tick 0) ran for no time, not for minus
  // its start-up ("episode -3.00 s", issue 28).
  const auto run_end = finished_at_.value_or(now);
  const auto run_start = std::min(first_state_at_.value_or(run_end), run_end);
  result_.startup_s = seconds_between(wall_start_, run_start);
  result_.run_s = seconds_between(run_start, run_end);
  result_.teardown_s = seconds_between(run_end, now);
  nlohmann::json cpu = note_cpu_times();
  nlohmann::json extra = {
      {"cpu_s", cpu},
      {"wall_time_s", result_.wall_time_s},
      {"realtime_factor", result_.realtime_factor},
      {"wall_phases_s",
       {{"startup", result_.startup_s}, {"run", result_.run_s}, {"teardown", result_.teardown_s}}}};
  results_.write_episode(monitor_, extra);
  result_.report = monitor_.text_summary();
  return result_;
}

// CPU time of every reaped child, in the order started, and of this process since start.
nlohmann::json DdsEpisode::note_cpu_times() {
  nlohmann::json cpu = nlohmann::json::object();
  result_.cpu_s.clear();
  auto note_cpu = [&](const std::string& name, double user_s, double system_s) {
    cpu[name] = {{"user", user_s}, {"system", system_s}};
    result_.cpu_s.emplace_back(name, user_s + system_s);
  };
  std::vector<ChildExit> used = reaped_;
  used.insert(used.end(), cpu_at_end_.begin(), cpu_at_end_.end());
  std::sort(used.begin(), used.end(),
            [](const ChildExit& a, const ChildExit& b) { return a.pid < b.pid; });
  for (const ChildExit& e : used) {
    double user_s = e.user_cpu_s, system_s = e.system_cpu_s;
    for (const ChildExit& before : cpu_at_start_) {  // a reused child: this episode's share
      if (before.pid != e.pid) continue;
      user_s -= before.user_cpu_s;
      system_s -= before.system_cpu_s;
    }
    note_cpu(e.name, user_s, system_s);
  }
  rusage self{};
  if (getrusage(RUSAGE_SELF, &self) == 0) {
    note_cpu("experiment_runner", seconds(self.ru_utime) - seconds(self_at_start_.ru_utime),
             seconds(self.ru_stime) - seconds(self_at_start_.ru_stime));
  }
  return cpu;
}

}  // namespace

EpisodeResult run_dds_episode(const EpisodePlan& plan, const DdsEpisodeOptions& o,
                              ReusedProcesses* reuse) {
  bool reusable = reuse != nullptr && !plan.realtime;
  for (const auto* d : plan.scenario.dogs_list()) reusable = reusable && d->present_at_start;
  if (reuse != nullptr && !reusable) reuse->state->stop();  // nothing of theirs is of use
  return DdsEpisode(plan, o, reusable ? reuse->state.get() : nullptr).run();
}

}  // namespace experiment_runner
