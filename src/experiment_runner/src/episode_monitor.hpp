// Judges an episode from the world's states, whatever runs it (DDS processes or in-process):
// success when every sheep in the world is inside the safety zone for hold_time_s, else the
// time limit. Collects what summary.json reports: per-sheep entry times, dog path lengths,
// border contacts, allocation switches, the phase timeline (Fig. 9's T1 "each dog chases one
// sheep" and T2 "dogs cooperate on the remaining sheep"), trajectories and events.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "herding_scenario/episode_plan.hpp"

namespace experiment_runner {

// The runner speaks the scenario library's vocabulary: Scenario, EpisodePlan, Placement, ...
using namespace herding_scenario;  // NOLINT(google-build-using-namespace)

struct RobotObs {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  bool alive = true;
};

struct WorldObs {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  std::vector<RobotObs> robots;
};

enum class Outcome { kRunning, kSuccess, kTimeLimit, kChildFailed, kInterrupted, kError };
const char* to_string(Outcome outcome);

// The reason a world that stalls ends its episode with (`error`), the same words in both
// engines: no tick after `last_tick` within `timeout_s` of wall time.
std::string stall_reason(double timeout_s, std::uint64_t last_tick);

// A scenario's kill_agent event: the process that controls `robot_id` (its supervisor name,
// "dog_agent[1]" or "sheep_agent") and the reason both engines end the episode with.
std::string agent_process_of(const Scenario& s, std::uint32_t robot_id);
std::string agent_killed_reason(const Scenario& s, std::uint32_t robot_id, std::uint64_t tick);

class EpisodeMonitor {
 public:
  // `signal_lag_ticks`: a world state is judged once every dog in it (but one whose
  // controller was reported lost, or that appeared in this very state) has signalled its tick
  // or a later one, or once a state this many ticks newer has been observed, or at
  // the end. So every dog signal of the ticks before it has arrived even when the bus
  // delivers it behind the states of other writers (Cyclone does not order samples across
  // writers; seen 2+ ticks behind under load, and more than 25 ticks when a lost packet was
  // repaired on a saturated machine). Both engines use kSignalLagTicks, so their results do
  // not depend on arrival order; 0 judges at once.
  static constexpr std::uint64_t kSignalLagTicks = 250;
  // A stall: a sheep is outside the zone and every dog (a failed one counts as still) moved
  // less than kStallSpeedMps * kStallWindowS over the last kStallWindowS. Net displacement,
  // not speed per tick, so a dog turning or jittering on the spot is still; 2 cm/s is well
  // under any herding dog's pace and above physics settling. summary.json stalled_s.
  static constexpr double kStallSpeedMps = 0.02;
  static constexpr double kStallWindowS = 1.0;
  // Judges the episode `plan` describes (its scenario, seed and strategy; kept as a copy).
  EpisodeMonitor(const EpisodePlan& plan, std::string mode, std::uint64_t signal_lag_ticks = 0);

  // Feeds one world state (ticks in increasing order; repeats are ignored). Returns the
  // outcome so far (kRunning, kSuccess or kTimeLimit).
  Outcome observe(const WorldObs& world);
  // What a dog chose this tick: allocation target (kNone for nothing) and whether it acted
  // on the motion level (cooperating on one sheep, Fig. 6).
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  void note_decision(std::uint32_t dog_id, double time_s, std::uint32_t target_sheep_id,
                     bool motion_level);
  // A dog's ImmuneSignal of `tick`, the one source of every per-dog decision figure in both
  // engines: an allocation-level signal (the heartbeat of a strategy that broadcasts nothing
  // included) names the sheep it chose; a motion-level one with a chosen antibody says it
  // cooperates on that sheep. Held until the world state of a later tick is observed, so a
  // row of tick k always shows what the dogs decided up to tick k - 1, whether the signal came
  // before or after the state of tick k (over DDS both orders happen at tick 0).
  void note_signal(std::uint32_t dog_id, std::uint64_t tick, bool motion_level,
                   std::uint32_t target_sheep_id, std::int32_t chosen_antibody);
  // Lockstep: every dog signals every tick it answers (its strategy's signals or the
  // heartbeat), in order on one reliable writer, so a tick skipped between two of a dog's
  // signals is a signal lost on the way (a writer's history overrun under load): counted in
  // summary.json's missing_signals, and the episode is degraded. Off in real time, where a
  // dog may skip ticks.
  void expect_signal_every_tick(bool on) { expect_signal_every_tick_ = on; }
  std::uint64_t missing_signals() const { return missing_signals_; }
  // A free-form event for events.jsonl (kind e.g. "robot_failed", "child_exited").
  void note_event(double time_s, const std::string& kind, const nlohmann::json& detail = {});
  // A fault of the run rather than of the herding, `count` times (a lost controller, a missed
  // command deadline, stale commands, a rejected bus sample, an unknown sender): counted in
  // summary.json's "faults" and listed in events.jsonl (each kind's first kFaultEventsListed
  // notes). A lost controller, a missed deadline or a world state that never reached the
  // monitor (missing_ticks) marks the episode "degraded": its outcome may still be success,
  // but not a plain one (summary.json "degraded" and "degraded_by", the text summary, the
  // episode figures and batch tables say so). An episode a fault ended (error, child_failed,
  // interrupted) has no result to degrade: its outcome says it, its faults are still listed.
  static constexpr std::size_t kFaultEventsListed = 100;
  void note_fault(const std::string& kind, std::uint64_t count, double time_s,
                  const nlohmann::json& detail = {});
  bool degraded() const;
  std::vector<std::string> degraded_by() const;  // what degraded it: fault kinds, missing_ticks
  const std::map<std::string, std::uint64_t>& faults() const { return faults_; }
  // Ends the episode for a reason other than success/time limit.
  void abort(Outcome outcome, const std::string& reason);

  Outcome outcome() const { return outcome_; }
  double time_s() const { return last_time_s_; }
  std::uint64_t ticks() const { return ticks_; }
  // World states that never reached the monitor: ticks skipped between two observed ones, and
  // before the first (the world starts at tick 0). A record with gaps is marked, not passed
  // off as complete: summary.json's missing_ticks and missing_tick_ranges, the text summary.
  std::uint64_t missing_ticks() const { return missing_ticks_; }
  bool finished() const { return outcome_ != Outcome::kRunning; }

  // false: no trajectory rows are kept, trajectories_csv() is its header alone (for runs that
  // write summary.json only: formatting every robot's row every tick was a tenth of a 10/100
  // episode's CPU). Nothing else the monitor reports changes.
  void set_keep_trajectories(bool keep) { keep_trajectories_ = keep; }

  nlohmann::json summary() const;
  // trajectories.csv: tick,time_s,id,name,role,x_m,y_m,yaw_rad,alive,in_zone,target
  std::string trajectories_csv() const;
  // events.jsonl: one JSON object a line.
  std::string events_jsonl() const;
  // The one-screen text summary.
  std::string text_summary() const;

 private:
  void judge(const WorldObs& world);  // what observe() did before states were held
  // judge()'s steps, in order.
  struct TickCounts {
    int sheep_total = 0, sheep_in = 0, dogs_alive = 0, dogs = 0;
    bool any_motion = false, dogs_still = true;
  };
  double note_tick(const WorldObs& world);  // the time step since the last state
  void observe_robot(const WorldObs& world, const RobotObs& robot, TickCounts* counts);
  void note_phase(double time_s, int sheep_outside, bool any_motion, int dogs_alive);
  void check_outcome(double time_s, int sheep_in, int sheep_total);
  void judge_held();  // every held state, at once (the end)
  bool in_zone(const RobotObs& r) const;
  bool near_border(const RobotObs& r) const;
  std::string name_of(std::uint32_t id) const;
  // The scenario's robot of `id`'s name, nullptr for none: a lookup in names_by_id_.
  const std::string* scenario_name(std::uint32_t id) const;

  const Scenario scenario_;
  std::uint64_t seed_;
  std::string strategy_, mode_;
  Outcome outcome_ = Outcome::kRunning;
  std::string reason_;
  std::optional<std::uint64_t> last_tick_;
  std::uint64_t ticks_ = 0;
  std::uint64_t missing_ticks_ = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> missing_ranges_;  // first, last tick
  double last_time_s_ = 0.0;
  std::optional<double> all_in_since_s_;
  std::optional<double> time_to_herd_s_;
  // Partial success: sheep in the zone now, the first time 50/90/100% were in, and the count
  // every kSeriesPeriodS (summary.json's in_zone_over_time).
  void note_in_zone(double time_s, int sheep_in, int sheep_total);
  static constexpr double kSeriesPeriodS = 0.5;
  static constexpr double kFractions[3] = {0.5, 0.9, 1.0};
  int sheep_in_ = 0, sheep_total_ = 0;
  std::optional<double> time_to_fraction_s_[3];
  double next_sample_s_ = 0.0;
  std::vector<double> series_time_s_;
  std::vector<int> series_in_, series_total_;

  struct RobotTrack {
    Role role = Role::kSheep;
    double path_m = 0.0;
    double last_x = 0.0, last_y = 0.0;
    bool seen = false, was_in_zone = false, was_near_border = false, was_alive = true;
    std::optional<double> first_entry_s, last_entry_s;
    int zone_entries = 0, zone_exits = 0, border_contacts = 0;
    std::uint32_t target = kNone;
    int allocation_switches = 0;
    bool motion = false;
    struct Sample {
      double time_s, x_m, y_m;
    };
    std::deque<Sample> recent;  // a dog's positions over the last kStallWindowS and one more
  };
  // Whether this dog moved less than the stall speed over the stall window ending now.
  static bool still(RobotTrack& t, const RobotObs& r, double time_s);
  void note_stall(double time_s, double step_s, bool stalled);
  void add_stalls_and_failures(nlohmann::json* s) const;  // summary()'s stalled_s, ...
  double stalled_s_ = 0.0, longest_stall_s_ = 0.0;
  // Dog failures, and how long after each the first other dog took a (new) sheep: the
  // reallocation through the network (summary.json reallocations_after_failure).
  struct Failure {
    std::uint32_t dog_id;
    double failed_s;
    std::optional<double> reallocated_s;
  };
  std::vector<Failure> failures_;
  std::optional<double> stalled_since_s_;
  std::map<std::uint32_t, RobotTrack> tracks_;
  struct HeldSignal {
    std::uint64_t tick;
    std::uint32_t dog_id;
    bool motion_level;
    std::uint32_t target_sheep_id;
    std::int32_t chosen_antibody;
  };
  std::vector<HeldSignal> held_signals_;  // note_signal() until a later tick is observed
  std::uint64_t signal_lag_ticks_ = 0;
  std::vector<WorldObs> held_states_;  // observed, not judged yet (signal_lag_ticks)
  std::map<std::uint32_t, std::uint64_t> signalled_through_;  // dog -> newest tick signalled
  bool expect_signal_every_tick_ = false;
  std::uint64_t missing_signals_ = 0;                      // ticks skipped between a dog's signals
  std::map<std::uint32_t, std::uint64_t> dog_first_tick_;  // dog -> first state it was in
  std::set<std::uint32_t> lost_dogs_;  // controller_lost faults: no more signals to wait for
  void apply_signals_before(std::uint64_t tick);
  bool signals_arrived_before(const WorldObs& w) const;
  struct Phase {
    std::string name;
    double start_s, end_s;
  };
  std::vector<Phase> phases_;
  std::string pending_phase_;
  double pending_since_s_ = 0.0;
  std::vector<nlohmann::json> events_;
  std::map<std::string, std::uint64_t> faults_;     // kind -> count
  std::map<std::string, std::size_t> fault_notes_;  // kind -> notes listed in events_
  // One trajectories.csv row per robot and tick, as observed; formatted only when asked for
  // (a batch that keeps failed episodes only never formats a successful one's rows).
  struct TrajectoryRow {
    std::uint64_t tick;
    double time_s, x_m, y_m, yaw_rad;
    std::uint32_t id, target;  // target: a dog's allocation target, kNone for none
    Role role;
    bool alive, in_zone;
  };
  std::vector<TrajectoryRow> rows_;
  bool keep_trajectories_ = true;
  // The scenario's robots' names by id, in id order (name_of is asked for every row).
  std::vector<std::pair<std::uint32_t, std::string>> names_by_id_;
};

}  // namespace experiment_runner
