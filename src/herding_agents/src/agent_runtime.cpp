#include "herding_agents/agent_runtime.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "herding_dds/endpoint_identity.hpp"

namespace herding_agents {

namespace {
herding_dds::QosOptions lease(double lease_s) {
  herding_dds::QosOptions o;
  o.liveliness_lease_s = lease_s;
  return o;
}
// A writer of commands or signals publishes in its identity's partition on a secured bus, so
// readers take its samples only for its own robots (herding_dds/writer_identities.hpp);
// unsecured, in the default partition only, as a ROS 2 node does.
std::vector<std::string> identity_partitions(const herding_dds::Participant& participant) {
  if (!participant.security()) return {};
  return herding_dds::identity_partitions(participant.security()->identity);
}
herding_dds::QosOptions signal_options(double lease_s) {
  herding_dds::QosOptions o;
  o.liveliness_lease_s = lease_s;
  // Several ticks per (sender, level): a slow dog must not lose a peer's tick k-1 signal
  // because tick k overwrote it before it was taken. Reader and writer share one topic
  // entity in this participant, so they must ask for the same QoS.
  o.depth = 16;
  // Our own broadcast is of no use to us, and its local delivery would run our listener on
  // the writing thread: with another thread inside that listener, Cyclone makes the write
  // wait for it while it waits for our lock (a deadlock seen in the lockstep benchmark).
  o.ignore_own_participant = true;
  return o;
}
double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

AgentRuntime::AgentRuntime(const herding_dds::Participant& participant, const AgentConfig& config,
                           std::unique_ptr<RobotController> controller, BusDiagnostics* diagnostics,
                           AnswerThread answer_thread)
    : config_(config),
      diag_(diagnostics),
      validator_(diagnostics, config.comm.world_robots),
      host_(std::make_unique<ControllerHost>(config, std::move(controller))),
      self_id_(host_->self_id()),
      answer_on_run_thread_(answer_thread == AnswerThread::kRunThread),
      // Readers request no lease (infinite) so they match writers of any lease.
      world_reader_(participant, herding_msgs::topics::kWorldState,
                    herding_dds::QosProfile::kState),
      arena_reader_(participant, herding_msgs::topics::kArenaInfo,
                    herding_dds::QosProfile::kLatched),
      // Batching: a process controlling several robots sends all their commands of a tick
      // in one packet per reader (docs/performance.md).
      command_writer_(
          participant, herding_msgs::topics::kVelocityCommand, herding_dds::QosProfile::kCommands,
          lease(config.comm.liveliness_lease_s),
          // A reader matching can complete the start barrier (command_readers).
          herding_dds::WriterCallbacks{
              [this](const dds_publication_matched_status_t&) { on_bus_data(); }, {}, {}},
          herding_dds::Batching::kOn, identity_partitions(participant)),
      waitset_(participant),
      episode_(config.control.default_dt_s) {
  if (host_->exchanges_signals()) {
    signal_reader_ = std::make_unique<herding_dds::Reader<herding_msgs::ImmuneSignal>>(
        participant, herding_msgs::topics::kImmuneSignal, herding_dds::QosProfile::kSignals,
        signal_options(config.comm.liveliness_lease_s));
    signal_writer_ = std::make_unique<herding_dds::Writer<herding_msgs::ImmuneSignal>>(
        participant, herding_msgs::topics::kImmuneSignal, herding_dds::QosProfile::kSignals,
        signal_options(config.comm.liveliness_lease_s),
        // A reader matching can complete the start barrier (signal_readers).
        herding_dds::WriterCallbacks{
            [this](const dds_publication_matched_status_t&) { on_bus_data(); }, {}, {}},
        herding_dds::Batching::kOn, identity_partitions(participant));
  }
  if (signal_reader_) {
    const dds_entity_t reader = signal_reader_->handle();
    signal_identities_ = std::make_unique<herding_dds::WriterIdentities>(
        [reader](dds_instance_handle_t w) { return herding_dds::writer_partitions(reader, w); },
        participant.security().has_value());
  }
  for (std::uint32_t id : config_.comm.start_with_dogs) {
    if (id != self_id_) ++start_peers_;
  }
  // Listeners last: they use every member. Samples that came before are picked up at once.
  const herding_dds::ReaderCallbacks on_data{[this] { on_bus_data(); }, {}, {}, {}};
  world_reader_.listen(on_data);
  arena_reader_.listen(on_data);
  if (signal_reader_) {
    // A peer appearing (or going) can complete the start barrier or end a peer wait.
    // A signal writer's identity is learnt when it matches (writer_identities.hpp), so the
    // last signals of a dog that then leaves are still judged by who wrote them.
    signal_reader_->listen(herding_dds::ReaderCallbacks{
        [this] { on_bus_data(); },
        [this, reader = signal_reader_->handle()](const dds_subscription_matched_status_t&) {
          signal_identities_->remember(herding_dds::matched_writers(reader));
        },
        [this](const dds_liveliness_changed_status_t& status) {
          signal_writers_.on_liveliness_changed(status);
          on_bus_data();
        },
        {}});
    signal_identities_->remember(herding_dds::matched_writers(signal_reader_->handle()));
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    live_ = true;
  }
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    wake_live_ = true;
  }
  on_bus_data();
}

AgentRuntime::~AgentRuntime() {
  // A listener already waiting for the lock returns at once; deleting the readers (members,
  // destroyed after this body) waits for it.
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    wake_live_ = false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  live_ = false;
}

void AgentRuntime::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    live_ = false;
  }
  stop_ = true;
  waitset_.wake();
}

RuntimeStats AgentRuntime::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return episode_.stats;
}

PeerTracker AgentRuntime::peers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return host_->peers();
}

void AgentRuntime::run() {
  while (!stop_) {
    spin_once(0.1);
    if (config_.comm.exit_with_world && world_left()) {
      diag_->info("[info] the world left the bus: exiting (--exit-with-world)");
      break;
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }
  // Our last answers reach the world and the recorder before the process goes.
  constexpr double kFlushTimeout_s = 0.05;
  command_writer_.wait_for_acks(kFlushTimeout_s);
  if (signal_writer_) signal_writer_->wait_for_acks(kFlushTimeout_s);
}

bool AgentRuntime::world_left() {
  const bool matched = world_reader_.matched_writers() > 0;
  saw_world_writer_ = saw_world_writer_ || matched;
  return saw_world_writer_ && !matched;
}

void AgentRuntime::spin_once(double timeout_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    if (episode_.pending && (host_->exchanges_signals() || in_start_barrier())) {
      const double left_s =
          pending_wait_limit_s() -
          std::chrono::duration<double>(SteadyClock::now() - episode_.pending_since).count();
      // At the limit process() answers; until then wake to re-check, never spin.
      timeout_s = std::clamp(left_s, 1e-3, timeout_s);
    }
  }
  waitset_.wait(timeout_s);
  if (stop_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_) process_locked();
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void AgentRuntime::end_episode(double timeout_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    live_ = false;
  }
  command_writer_.wait_for_acks(timeout_s);
  if (signal_writer_) {
    signal_writer_->wait_for_acks(timeout_s);
    // The signals are transient-local for peers that match late; kept across episodes they
    // reached the next episode's recorder, new each episode, as that episode's last ticks'
    // allocations (issue 28). Keyless: one instance, any sample names it.
    signal_writer_->unregister(herding_msgs::ImmuneSignal{});
  }
}

void AgentRuntime::start_episode(const AgentConfig& config,
                                 std::unique_ptr<RobotController> controller) {
  auto host = std::make_unique<ControllerHost>(config, std::move(controller));
  if (host->self_id() != self_id_ || host->exchanges_signals() != host_->exchanges_signals()) {
    throw std::invalid_argument("start_episode: the controller of robot " +
                                std::to_string(host->self_id()) + " replaces that of robot " +
                                std::to_string(self_id_));
  }
  std::unique_lock<std::mutex> lock(mutex_);
  // Left from the last episode; its peers had every answer acknowledged before this one began.
  const auto discard = [](const auto&, const dds_sample_info_t&) {};
  world_reader_.take(discard);
  arena_reader_.take(discard);
  if (signal_reader_) signal_reader_->take(discard);
  (void)signal_writers_.take_lost();
  config_ = config;
  validator_ = SampleValidator(diag_, config_.comm.world_robots);
  host_ = std::move(host);
  start_peers_ = 0;
  for (std::uint32_t id : config_.comm.start_with_dogs) {
    if (id != self_id_) ++start_peers_;
  }
  diag_->reset();
  episode_ = Episode(config_.control.default_dt_s);
  live_ = true;
  lock.unlock();
  on_bus_data();  // what came meanwhile, as after construction
}

void AgentRuntime::on_bus_data() {
  if (answer_on_run_thread_) {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    if (wake_live_) waitset_.wake();  // spin_once() drains and answers
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!live_) return;
  const bool was_pending = episode_.pending.has_value();
  process_locked();
  // Left waiting for a peer's signal: the run() thread must time that wait out.
  if (episode_.pending && !was_pending) waitset_.wake();
}

void AgentRuntime::process_locked() {
  try {
    process(SteadyClock::now());
  } catch (...) {
    // Never into Cyclone's thread: run() rethrows it and the process ends with the error.
    error_ = std::current_exception();
    stop_ = true;
    waitset_.wake();
  }
}

void AgentRuntime::process(SteadyClock::time_point now) {
  drain_arena();
  drain_signals();
  drain_world();
  note_missing_arena(now);
  if (episode_.pending && ready_to_answer(now)) answer(now);
}

void AgentRuntime::drain_arena() {
  arena_reader_.take([&](const herding_msgs::ArenaInfo& msg, const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    if (auto a = validator_.arena_info(msg)) episode_.arena = std::move(*a);
  });
}

double AgentRuntime::estimated_time_s(std::uint64_t tick) const {
  return episode_.last_time_s +
         (static_cast<double>(tick) - static_cast<double>(episode_.last_tick)) *
             episode_.dt_estimate_s;
}

void AgentRuntime::drain_signals() {
  if (!signal_reader_) return;
  signal_reader_->take([&](const herding_msgs::ImmuneSignal& msg, const dds_sample_info_t& info) {
    // No data: the last writer went away; each writer's loss comes from signal_writers_.
    if (!info.valid_data) return;
    if (msg.sender == self_id_) {
      // Our own broadcast never comes back (ignore_own_participant): this is another writer
      // using our id. Judged forged, so it is no peer to wait for: counted live and never
      // heard, it made this dog wait out its peer timeout on every tick.
      episode_.forged_signal_writers.insert(info.publication_handle);
      diag_->drop("immune_signal.own_id",
                  "sender " + std::to_string(msg.sender) + " (this dog) from another writer");
      return;
    }
    auto signal = validator_.immune_signal(msg);
    if (!signal || !from_pinned_sender(msg.sender, info.publication_handle)) return;
    // Only the sender's own writer speaks for it: a forger's writer must not keep a dead dog
    // "alive" in the tracker.
    signal_writers_.saw(info.publication_handle, msg.sender);
    if (signal->tick > episode_.last_tick + 1000 && episode_.have_session) {
      diag_->drop("immune_signal.future_tick",
                  "sender " + std::to_string(msg.sender) + " tick " + std::to_string(msg.tick));
      return;
    }
    if (host_->hear(*signal, estimated_time_s(signal->tick))) {
      ++episode_.stats.peers_joined;
      char line[128];
      std::snprintf(line, sizeof line, "[info] peer dog %u joined monotonic_s=%.6f", msg.sender,
                    monotonic_s());
      diag_->info(line);
    }
  });
  // Keyless topic: a peer is gone when the writer that spoke for it lost liveliness or was
  // deleted (the reader's liveliness-changed status names it).
  for (std::uint32_t sender : signal_writers_.take_lost()) {
    episode_.signal_senders.erase(sender);  // a restarted dog's new writer takes the id over
    if (!host_->forget(sender)) continue;
    ++episode_.stats.peers_left;
    char line[160];
    std::snprintf(line, sizeof line,
                  "[info] peer dog %u left (liveliness lost or writer gone) monotonic_s=%.6f",
                  sender, monotonic_s());
    diag_->info(line);
  }
}

void AgentRuntime::drain_world() {
  world_reader_.take([&](const herding_msgs::WorldState& msg, const dds_sample_info_t& info) {
    if (!info.valid_data || !from_our_world(msg.session_id, info.publication_handle)) return;
    if (auto w = validator_.world_state(msg)) accept_world(*w);
  });
}

bool AgentRuntime::from_our_world(std::uint32_t session_id, dds_instance_handle_t writer) {
  const std::uint32_t ours = config_.comm.session_id;
  if (ours == 0) return true;  // no session handed out: follow any world (restarts included)
  if (session_id != ours) {
    diag_->drop("world_state.foreign_session",
                "session " + std::to_string(session_id) + ", expected " + std::to_string(ours));
    return false;
  }
  // The first writer of our session is the world: the session id is random per episode, so
  // nobody could know it before the world's first sample carried it.
  if (episode_.world_writer == 0) episode_.world_writer = writer;
  if (writer == episode_.world_writer) return true;
  diag_->drop("world_state.foreign_writer",
              "a second writer of session " + std::to_string(ours) + " (not the world's)");
  return false;
}

bool AgentRuntime::from_pinned_sender(std::uint32_t sender, dds_instance_handle_t writer) {
  // Dog N's signals only from a writer of identity dog_N: on a secured bus another dog's
  // valid key cannot sign as it, whoever comes first.
  if (!signal_identities_->speaks_for(writer, herding_dds::dog_identity(sender))) {
    episode_.forged_signal_writers.insert(writer);
    diag_->drop("immune_signal.wrong_identity", "sender " + std::to_string(sender) +
                                                    " from a writer not of identity dog_" +
                                                    std::to_string(sender));
    return false;
  }
  // A dog id belongs to the first writer heard sending it, until that writer is gone (a
  // restarted dog is a new writer): a forged signal "as dog 2" from elsewhere is dropped.
  auto [it, first] = episode_.signal_senders.emplace(sender, writer);
  if (first || it->second == writer) return true;
  if (!herding_dds::matches_writer(signal_reader_->handle(), it->second)) {
    it->second = writer;
    return true;
  }
  episode_.forged_signal_writers.insert(writer);
  diag_->drop("immune_signal.foreign_writer",
              "sender " + std::to_string(sender) + " from a second writer");
  return false;
}

void AgentRuntime::accept_world(const WorldSnapshot& w) {
  const auto now = SteadyClock::now();
  if (!episode_.have_session || w.session_id != episode_.session_id) {
    // A (re)started world: new episode, ticks start over; answer it from scratch.
    if (episode_.have_session) {
      diag_->info("[info] world session changed " + std::to_string(episode_.session_id) + " -> " +
                  std::to_string(w.session_id) + " at tick " + std::to_string(w.tick) +
                  ": rejoining lockstep");
    }
    ++episode_.stats.sessions;
    episode_.have_session = true;
    episode_.session_id = w.session_id;
    episode_.have_answered = false;
    host_->start_session(w.tick);
    episode_.pending = w;
    episode_.pending_since = now;
    episode_.last_tick = w.tick;
    episode_.last_time_s = w.time_s;
    episode_.dt_estimate_s = config_.control.default_dt_s;
    return;
  }
  const std::uint64_t newest = episode_.pending
                                   ? episode_.pending->tick
                                   : (episode_.have_answered ? episode_.answered_tick : w.tick);
  if (episode_.have_answered && !episode_.pending && w.tick == episode_.answered_tick) {
    // The world republishes a tick until it has every command: re-send, never re-decide.
    if (std::chrono::duration<double>(now - episode_.answered_at).count() >=
        config_.comm.resend_interval_s) {
      // Signals too: a dog that joined after our first answer still gets our tick-k signal.
      publish_signals(&episode_.answered_signals);
      publish(episode_.answered_commands, episode_.answered_tick);
      episode_.answered_at = now;
      ++episode_.stats.resends;
    }
    return;
  }
  if ((episode_.have_answered && w.tick <= episode_.answered_tick) ||
      (episode_.pending && w.tick < newest)) {
    diag_->drop("world_state.out_of_order",
                "tick " + std::to_string(w.tick) + " after tick " +
                    std::to_string(std::max(newest, episode_.answered_tick)));
    return;
  }
  if (episode_.pending && w.tick == episode_.pending->tick)
    return;  // republished while we wait for peers
  if (episode_.pending)
    ++episode_.stats.ticks_skipped;  // real-time world moved on before we answered
  if (w.tick > episode_.last_tick && w.time_s > episode_.last_time_s) {
    episode_.dt_estimate_s =
        (w.time_s - episode_.last_time_s) / static_cast<double>(w.tick - episode_.last_tick);
  }
  episode_.last_tick = w.tick;
  episode_.last_time_s = w.time_s;
  // The peer wait counts from the oldest unanswered state: a real-time world that publishes
  // faster than the peers answer must not restart the wait forever.
  if (!episode_.pending) episode_.pending_since = now;
  episode_.pending = w;
}

void AgentRuntime::note_missing_arena(SteadyClock::time_point now) {
  // Every agent's first WorldState comes before the latched ArenaInfo: a late-joining reader
  // gets the world's history a discovery round trip after it matched (heartbeat, acknack,
  // data), the next WorldState at once. That start-up wait is normal and says nothing; only a
  // tick still waiting kArenaWaitWarnS later does (no world publishing it, or an invalid one,
  // which the validator also names).
  constexpr double kArenaWaitWarnS = 1.0;
  if (episode_.arena || !episode_.pending ||
      episode_.pending->tick == episode_.arena_missing_noted_tick ||
      std::chrono::duration<double>(now - episode_.pending_since).count() < kArenaWaitWarnS)
    return;
  episode_.arena_missing_noted_tick = episode_.pending->tick;
  diag_->drop("arena_info.missing",
              "no valid ArenaInfo 1 s after tick " + std::to_string(episode_.pending->tick) +
                  " arrived, which waits for it: is the world publishing rt/herding/arena_info?");
}

bool AgentRuntime::ready_to_answer(SteadyClock::time_point now) const {
  // No answer at all before the arena is known, not even a zero command: a lockstep world
  // takes any command stamped with tick k as the answer and steps on, so a placeholder would
  // let the episode depend on when the latched ArenaInfo happened to arrive (measured against
  // ode_world: a dog stood still for 103 ticks). The tick stays pending and is decided the
  // moment the ArenaInfo arrives, without waiting for the world to republish it. A real-time
  // world brakes the robots after its command timeout meanwhile.
  if (!episode_.arena) return false;
  if (in_start_barrier()) {
    // The session's first tick: wait (bounded) until every dog of start_with_dogs is heard
    // and the command writer reaches its readers (the recorder's too).
    return std::chrono::duration<double>(now - episode_.pending_since).count() >=
           config_.comm.startup_peer_wait_s;
  }
  if (!host_->exchanges_signals() || episode_.pending->tick == 0 || !episode_.have_answered)
    return true;
  // Lockstep determinism: decide tick k on every live peer's signal of tick k - 1. Each peer
  // sent it before its command of k - 1, which the world had before it published k, so it is
  // on its way; a dead peer is dropped by liveliness within the lease, and the timeout bounds
  // the wait meanwhile.
  // A peer that is live on the bus but not heard yet (it joined a moment ago, its first signal
  // is on its way) counts too: the reader's alive writers, minus our own.
  const std::uint64_t prev = episode_.pending->tick - 1;
  if (host_->peers().has_all(prev) && host_->peers().count_at(prev) >= live_peer_writers())
    return true;
  return std::chrono::duration<double>(now - episode_.pending_since).count() >= peer_wait_s();
}

double AgentRuntime::peer_wait_s() const {
  return episode_.pending && episode_.pending->tick == 1 ? config_.comm.first_peer_wait_s
                                                         : config_.comm.peer_wait_timeout_s;
}

bool AgentRuntime::in_start_barrier() const {
  if (!episode_.pending || episode_.have_answered) return false;
  const bool peers_missing =
      host_->exchanges_signals() && start_peers_ > 0 && live_peer_writers() < start_peers_;
  const bool readers_missing = config_.comm.command_readers > 0 &&
                               command_writer_.matched_readers() < config_.comm.command_readers;
  const bool signal_readers_missing =
      signal_writer_ && config_.comm.signal_readers > 0 &&
      signal_writer_->matched_readers() < start_peers_ + config_.comm.signal_readers;
  return peers_missing || readers_missing || signal_readers_missing;
}

double AgentRuntime::pending_wait_limit_s() const {
  return in_start_barrier() ? config_.comm.startup_peer_wait_s : peer_wait_s();
}

std::size_t AgentRuntime::live_peer_writers() const {
  dds_liveliness_changed_status_t status;
  if (!signal_reader_ ||
      dds_get_liveliness_changed_status(signal_reader_->handle(), &status) != DDS_RETCODE_OK) {
    return 0;
  }
  // Our own writer does not match our reader (ignore_own_participant). A writer that sent
  // only forged or unknown senders is no peer to wait for.
  std::set<dds_instance_handle_t> rejected = episode_.forged_signal_writers;
  rejected.insert(episode_.unknown_sender_writers.begin(), episode_.unknown_sender_writers.end());
  std::size_t still_matched = 0;
  for (dds_instance_handle_t w : rejected) {
    if (herding_dds::matches_writer(signal_reader_->handle(), w)) ++still_matched;
  }
  const auto alive = static_cast<std::size_t>(status.alive_count);
  const std::size_t live = alive > still_matched ? alive - still_matched : 0;
  // Peers are dogs, not writers: on a secured bus two writers of one identity (a leaked key
  // beside its dog, silent until it forges) are one peer, heard when that dog is, and a
  // writer of this dog's own identity is none.
  std::set<std::string> identities;
  const std::string own = herding_dds::dog_identity(self_id_);
  for (dds_instance_handle_t w : herding_dds::matched_writers(signal_reader_->handle())) {
    if (rejected.count(w)) continue;
    const std::optional<std::string> identity = signal_identities_->identity_of(w);
    if (!identity) return live;  // unsecured, or not judged: count writers
    if (*identity != own) identities.insert(*identity);
  }
  return std::min(live, identities.size());
}

void AgentRuntime::answer(SteadyClock::time_point now) {
  const WorldSnapshot w = std::move(*episode_.pending);
  episode_.pending.reset();
  if (host_->exchanges_signals() && w.tick > 0 && episode_.have_answered) {
    const auto missing = host_->peers().missing(w.tick - 1);
    const std::size_t heard = host_->peers().count_at(w.tick - 1);
    const std::size_t live = live_peer_writers();
    if (!missing.empty() || heard < live) {
      ++episode_.stats.peer_wait_timeouts;
      std::string who;
      for (std::uint32_t id : missing) {
        who += " " + std::to_string(id) + " (heard ticks " + host_->peers().heard_range(id) + ")";
      }
      if (heard < live) who += " (+" + std::to_string(live - heard) + " live but unheard)";
      diag_->drop("lockstep.peer_wait_timeout",
                  "tick " + std::to_string(w.tick) + " decided without the tick " +
                      std::to_string(w.tick - 1) + " signal of peer(s)" + who);
    }
  }
  const auto decide_start = SteadyClock::now();
  ControllerHost::Answer a = host_->answer(w, *episode_.arena);
  // Timed so a benchmark can tell the decisions from the bus in a lockstep round.
  episode_.stats.decide_s +=
      std::chrono::duration<double>(SteadyClock::now() - decide_start).count();
  // A sender that is no dog of this world is no peer to wait for: not counted among the live
  // writers, nor awaited by the tracker (heard again, it is judged again: a dog spawned a tick
  // later is one at the next tick).
  episode_.unknown_sender_writers.clear();
  for (std::uint32_t sender : a.unknown_senders) {
    const auto pinned = episode_.signal_senders.find(sender);
    if (pinned != episode_.signal_senders.end())
      episode_.unknown_sender_writers.insert(pinned->second);
    host_->forget(sender);
  }
  for (std::uint32_t sender : a.unknown_senders) {
    diag_->drop("immune_signal.unknown_sender", "sender " + std::to_string(sender) +
                                                    " is no dog in the WorldState of tick " +
                                                    std::to_string(w.tick));
  }
  for (std::uint32_t id : a.absent_robots) {
    // Its command is a stop; say so, or a wrong id looks like a robot that will not move.
    diag_->drop("world_state.own_robot_absent",
                "robot " + std::to_string(id) + " is not in the WorldState of tick " +
                    std::to_string(w.tick) +
                    " (not spawned yet, despawned, or a wrong robot id): it is told to stop");
  }
  if (!a.error.empty()) {
    // The episode ends `error`, as in process (issue 28): run() rethrows it, the process exits
    // 1 with it in its --stats file, and the runner ends the episode with this very text.
    episode_.stats.controller_error = a.error;
    throw std::runtime_error(a.error);
  }
  std::vector<RobotCommand> commands = std::move(a.commands);
  std::vector<immune_core::PeerSignal> signals = std::move(a.signals);
  // Signals of tick k go out before the commands of tick k (architecture.md, lockstep step 2):
  // on loopback they are then in each peer's socket before the world can publish k + 1, so a
  // peer never decides k + 1 on part of our broadcast. Measured: sending the commands first
  // did not shorten the round and broke the bit-identical lockstep test.
  publish_signals(&signals);
  publish(commands, w.tick);
  episode_.have_answered = true;
  episode_.answered_tick = w.tick;
  episode_.answered_commands = std::move(commands);
  episode_.answered_signals = std::move(signals);
  episode_.answered_at = now;
  ++episode_.stats.ticks_answered;
}

void AgentRuntime::publish_signals(std::vector<immune_core::PeerSignal>* signals) {
  if (!signal_writer_) return;
  for (immune_core::PeerSignal& s : *signals) {
    const herding_msgs::ImmuneSignal msg = to_message(s);
    signal_writer_->queue(msg);
  }
  signal_writer_->flush();  // both levels of this tick in one packet per peer
}

void AgentRuntime::publish(const std::vector<RobotCommand>& commands, std::uint64_t tick) {
  for (const RobotCommand& c : commands) {
    herding_msgs::VelocityCommand msg{};
    msg.robot_id = c.robot_id;
    msg.tick = tick;
    msg.linear = c.twist.linear_mps;
    msg.angular = c.twist.angular_radps;
    command_writer_.queue(msg);
  }
  command_writer_.flush();
}

}  // namespace herding_agents
