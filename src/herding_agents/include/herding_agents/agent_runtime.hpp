// The DDS side of an agent process: joins the domain, reads WorldState and ArenaInfo,
// exchanges ImmuneSignals (dogs), runs a RobotController once per lockstep tick and publishes
// one VelocityCommand per robot stamped with the tick. See docs/agents.md, "Lockstep timing".
//
// A tick is answered where its last input arrives: in the data-available listener, on
// Cyclone's receive thread, as ddsperf's pong answers a ping. Waking an application thread
// per sample instead cost about one ddsperf hop per wake-up on the 2-core reference machine
// (docs/performance.md). The calling thread of run() only times the peer wait and stops.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "herding_agents/bus_diagnostics.hpp"
#include "herding_agents/sample_validator.hpp"
#include "herding_control/agent_config.hpp"
#include "herding_control/controller_host.hpp"
#include "herding_control/peer_tracker.hpp"
#include "herding_control/robot_controller.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_dds/writer_identities.hpp"
#include "herding_dds/writer_tracker.hpp"
#include "herding_msgs/msgs.hpp"

namespace herding_agents {

// The control library's types the runtime carries over the bus.
using herding_control::AgentConfig;
using herding_control::ControllerHost;
using herding_control::PeerTracker;
using herding_control::RobotCommand;
using herding_control::RobotController;
using herding_control::WorldSnapshot;

struct RuntimeStats {
  std::uint64_t ticks_answered = 0;      // decisions made (one per tick per session)
  std::uint64_t resends = 0;             // cached answers re-sent for a republished tick
  std::uint64_t ticks_skipped = 0;       // a newer tick arrived before an older one was answered
  std::uint64_t peer_wait_timeouts = 0;  // decided without some live peer's previous signal
  std::uint64_t sessions = 0;            // world sessions seen (restarts + 1)
  std::uint64_t peers_joined = 0;
  std::uint64_t peers_left = 0;
  double decide_s = 0.0;  // wall time inside the strategy (RobotController::decide), all ticks
  // The controller threw (ControllerHost::Answer::error): the runtime stopped with it.
  std::string controller_error;
};

// Where a tick is answered. kReceiveThread is the fast path of a process with one runtime.
// Several runtimes in one process (dog_agent --robot-ids) need kRunThread: Cyclone delivers a
// sample to a reader of the same process on the writing thread, inside the write, so a runtime
// answering there while another runtime's thread writes to it could wait on each other's lock.
// With kRunThread a listener only wakes run()'s thread, which answers; no listener ever waits
// for a runtime's lock.
enum class AnswerThread { kReceiveThread, kRunThread };

class AgentRuntime {
 public:
  // `participant` must outlive the runtime. `diagnostics` (not null) must too. Ticks are
  // answered as soon as the runtime is constructed: from the bus listeners, or with
  // AnswerThread::kRunThread by run() (which must then be running).
  AgentRuntime(const herding_dds::Participant& participant, const AgentConfig& config,
               std::unique_ptr<RobotController> controller, BusDiagnostics* diagnostics,
               AnswerThread answer_thread = AnswerThread::kReceiveThread);
  ~AgentRuntime();
  AgentRuntime(const AgentRuntime&) = delete;
  AgentRuntime& operator=(const AgentRuntime&) = delete;

  // Runs the peer-wait timeouts until stop() is called (from any thread, e.g. a
  // ShutdownSignal callback) or, with comm.exit_with_world, the world left the bus. Rethrows
  // an error met on a bus thread (a failed write).
  void run();
  // No tick is answered after stop() returns.
  void stop();
  // One pass of run(): waits at most `timeout_s`, then answers a tick whose peer wait ran out.
  void spin_once(double timeout_s);

  // A process kept across the episodes of a batch (dog_agent --episodes). end_episode():
  // no tick is answered any more, and the last answers are acknowledged by their readers
  // (at most timeout_s), so none of them is still on its way once every process has ended.
  // start_episode(): the next episode with `config` and a fresh `controller` for the same
  // robots, from the state a new process starts in (no session, arena, peers or answers;
  // counters and `diagnostics` at zero); what arrived in between is dropped. run() keeps
  // running across both. Throws std::invalid_argument if `controller` drives other robots.
  void end_episode(double timeout_s = 0.05);
  void start_episode(const AgentConfig& config, std::unique_ptr<RobotController> controller);

  // Snapshots (the listeners keep changing the originals).
  RuntimeStats stats() const;
  // The controller and its peers' signals (to finish() the controller once run() returned).
  herding_control::ControllerHost& host() { return *host_; }
  PeerTracker peers() const;

 private:
  using SteadyClock = std::chrono::steady_clock;
  void on_bus_data();
  void process_locked();
  void process(SteadyClock::time_point now);
  void drain_arena();
  void drain_signals();
  void drain_world();
  void accept_world(const WorldSnapshot& w);
  bool from_our_world(std::uint32_t session_id, dds_instance_handle_t writer);
  bool from_pinned_sender(std::uint32_t sender, dds_instance_handle_t writer);
  bool ready_to_answer(SteadyClock::time_point now) const;
  bool in_start_barrier() const;
  double pending_wait_limit_s() const;
  // How long a lockstep tick waits for live peers' previous-tick signals: first_peer_wait_s
  // for tick 1, peer_wait_timeout_s after.
  double peer_wait_s() const;
  void note_missing_arena(SteadyClock::time_point now);
  // A WorldState writer was matched and none is now (run()'s thread only).
  bool world_left();
  std::size_t live_peer_writers() const;
  void answer(SteadyClock::time_point now);
  void publish(const std::vector<RobotCommand>& commands, std::uint64_t tick);
  void publish_signals(std::vector<immune_core::PeerSignal>* signals);
  double estimated_time_s(std::uint64_t tick) const;

  AgentConfig config_;
  BusDiagnostics* diag_;
  SampleValidator validator_;
  // The controller and its peers' signals, as in-process runs host them; replaced per episode.
  std::unique_ptr<ControllerHost> host_;
  std::uint32_t self_id_;
  std::size_t start_peers_ = 0;  // other dogs of comm.start_with_dogs

  // Guards everything below against the listeners (receive, lease and writer threads). Not
  // re-entered: nothing we write is read back in this participant (the signal topic ignores
  // its own participant). Declared before the readers, whose deletion waits for listeners.
  mutable std::mutex mutex_;
  bool live_ = false;         // listeners may work (constructed and not stopped)
  std::exception_ptr error_;  // from a listener, rethrown by run()/spin_once()
  // kRunThread: listeners only wake run(). This lock guards just that flag and is never held
  // while writing, so a listener called inside another runtime's write cannot block on it.
  const bool answer_on_run_thread_;
  std::mutex wake_mutex_;
  bool wake_live_ = false;

  // Which dog each peer's signal writer speaks for; before the readers (their listeners use it).
  herding_dds::WriterTracker signal_writers_;
  // Which identity each peer's signal writer presents: dog N's signals only from dog_N's.
  std::unique_ptr<herding_dds::WriterIdentities> signal_identities_;
  herding_dds::Reader<herding_msgs::WorldState> world_reader_;
  herding_dds::Reader<herding_msgs::ArenaInfo> arena_reader_;
  herding_dds::Writer<herding_msgs::VelocityCommand> command_writer_;
  std::unique_ptr<herding_dds::Reader<herding_msgs::ImmuneSignal>> signal_reader_;
  std::unique_ptr<herding_dds::Writer<herding_msgs::ImmuneSignal>> signal_writer_;
  herding_dds::WaitSet waitset_;
  std::atomic<bool> stop_{false};
  bool saw_world_writer_ = false;  // world_left()
  // Everything one episode accumulates, from nothing: the constructor and start_episode()
  // each set it by one assignment, so a reused process starts every episode as a new one.
  struct Episode {
    explicit Episode(double default_dt_s) : dt_estimate_s(default_dt_s) {}
    RuntimeStats stats;
    std::optional<herding_geometry::ArenaConfig> arena;
    dds_instance_handle_t world_writer = 0;  // comm.session_id: the writer of our session
    std::map<std::uint32_t, dds_instance_handle_t> signal_senders;  // dog id -> its writer
    std::set<dds_instance_handle_t> forged_signal_writers;          // a second writer of a dog id
    std::set<dds_instance_handle_t> unknown_sender_writers;         // no dog at the last answer
    bool have_session = false;
    std::uint32_t session_id = 0;
    std::optional<WorldSnapshot> pending;  // newest tick not answered yet
    std::uint64_t arena_missing_noted_tick = UINT64_MAX;
    SteadyClock::time_point pending_since{};
    bool have_answered = false;
    std::uint64_t answered_tick = 0;
    std::vector<RobotCommand> answered_commands;
    std::vector<immune_core::PeerSignal> answered_signals;
    SteadyClock::time_point answered_at{};
    std::uint64_t last_tick = 0;  // of the newest WorldState accepted, for signal times
    double last_time_s = 0.0;
    double dt_estimate_s;
  };
  Episode episode_;
};

}  // namespace herding_agents
