#include "episode_monitor.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

#include "duration_text.hpp"
#include "episode_report.hpp"

namespace experiment_runner {

namespace {
template <typename Integer>
void append_integer(std::string* out, Integer value) {
  char buf[24];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out->append(buf, ec == std::errc() ? end : buf);  // 24 digits hold any 64-bit integer
}

// printf's "%.<precision>f" of value.
void append_fixed(std::string* out, double value, int precision) {
  char buf[48];
  const auto [end, ec] =
      std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, precision);
  if (ec == std::errc()) {
    out->append(buf, end);
    return;
  }
  // Too long for buf (|value| above about 1e40, a robot far outside any arena): printf itself.
  const int n = std::snprintf(nullptr, 0, "%.*f", precision, value);
  std::string wide(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(wide.data(), wide.size(), "%.*f", precision, value);
  out->append(wide.data(), static_cast<std::size_t>(n));
}
}  // namespace

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::kRunning:
      return "running";
    case Outcome::kSuccess:
      return "success";
    case Outcome::kTimeLimit:
      return "time_limit";
    case Outcome::kChildFailed:
      return "child_failed";
    case Outcome::kInterrupted:
      return "interrupted";
    case Outcome::kError:
      return "error";
  }
  return "?";
}

std::string stall_reason(double timeout_s, std::uint64_t last_tick) {
  return "world stalled: no new tick for " + duration_text(timeout_s) +
         " of wall time (last tick " + std::to_string(last_tick) +
         "; a physics rate too high for this machine?)";
}

std::string agent_process_of(const Scenario& s, std::uint32_t robot_id) {
  const RobotSpec* r = s.find(robot_id);
  if (r != nullptr && r->role == Role::kSheep) return "sheep_agent";
  return "dog_agent[" + std::to_string(robot_id) + "]";
}

std::string agent_killed_reason(const Scenario& s, std::uint32_t robot_id, std::uint64_t tick) {
  return agent_process_of(s, robot_id) + " killed at tick " + std::to_string(tick) +
         " (events: kill_agent, robot " + std::to_string(robot_id) +
         "): the episode cannot go on without it";
}

EpisodeMonitor::EpisodeMonitor(const EpisodePlan& plan, std::string mode,
                               std::uint64_t signal_lag_ticks)
    : scenario_(plan.scenario),
      seed_(plan.seeds.episode),
      strategy_(plan.strategy.name),
      mode_(std::move(mode)),
      signal_lag_ticks_(signal_lag_ticks) {
  // The first robot of an id is the one Scenario::find returns.
  for (const RobotSpec& r : scenario_.robots) names_by_id_.emplace_back(r.id, r.name);
  std::stable_sort(names_by_id_.begin(), names_by_id_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
}

bool EpisodeMonitor::in_zone(const RobotObs& r) const {
  const herding_geometry::Circle& zone = scenario_.arena.safety_zone;
  return std::hypot(r.x_m - zone.x_m, r.y_m - zone.y_m) <= zone.radius_m;
}

bool EpisodeMonitor::near_border(const RobotObs& r) const {
  const double reach = scenario_.robot_radius_m + scenario_.border_margin_m;
  const herding_geometry::Rect& b = scenario_.arena.bounds;
  return r.x_m - reach <= b.x_min_m || r.x_m + reach >= b.x_max_m || r.y_m - reach <= b.y_min_m ||
         r.y_m + reach >= b.y_max_m;
}

const std::string* EpisodeMonitor::scenario_name(std::uint32_t id) const {
  const auto it = std::lower_bound(
      names_by_id_.begin(), names_by_id_.end(), id,
      [](const std::pair<std::uint32_t, std::string>& e, std::uint32_t v) { return e.first < v; });
  return it != names_by_id_.end() && it->first == id ? &it->second : nullptr;
}

std::string EpisodeMonitor::name_of(std::uint32_t id) const {
  const std::string* name = scenario_name(id);
  return name ? *name : "R" + std::to_string(id);
}

void EpisodeMonitor::note_event(double time_s, const std::string& kind,
                                const nlohmann::json& detail) {
  nlohmann::json e = {{"time_s", time_s}, {"kind", kind}};
  if (!detail.is_null()) e["detail"] = detail;
  events_.push_back(e);
}

void EpisodeMonitor::note_decision(std::uint32_t dog_id, double time_s,
                                   std::uint32_t target_sheep_id, bool motion_level) {
  auto& t = tracks_[dog_id];
  t.role = Role::kDog;
  if (target_sheep_id != t.target) {
    if (t.target != kNone && target_sheep_id != kNone) ++t.allocation_switches;
    for (Failure& f : failures_) {
      if (!f.reallocated_s && dog_id != f.dog_id && target_sheep_id != kNone &&
          time_s >= f.failed_s - 1e-9) {
        f.reallocated_s = time_s - f.failed_s;
      }
    }
    note_event(time_s, "allocation",
               {{"dog", name_of(dog_id)},
                {"sheep", target_sheep_id == kNone ? "" : name_of(target_sheep_id)}});
    t.target = target_sheep_id;
  }
  t.motion = motion_level;
}

void EpisodeMonitor::note_signal(std::uint32_t dog_id, std::uint64_t tick, bool motion_level,
                                 std::uint32_t target_sheep_id, std::int32_t chosen_antibody) {
  if (finished()) return;
  held_signals_.push_back({tick, dog_id, motion_level, target_sheep_id, chosen_antibody});
  auto [it, fresh] = signalled_through_.emplace(dog_id, tick);
  if (fresh && expect_signal_every_tick_) {
    // The first signal of a dog present at start: lockstep has it answer every tick from 0,
    // so those before it are lost. A dog spawned later starts answering when its process is
    // up, some ticks after its robot appears: not counted.
    bool at_start = false;
    for (const auto* d : scenario_.dogs_list())
      at_start = at_start || (d->id == dog_id && d->present_at_start);
    if (at_start && tick > 0) {
      missing_signals_ += tick;
      note_event(static_cast<double>(tick) / scenario_.control_rate_hz, "signals_missing",
                 {{"dog", name_of(dog_id)}, {"first", 0}, {"last", tick - 1}});
    }
  }
  if (!fresh) {
    if (expect_signal_every_tick_ && tick > it->second + 1) {
      missing_signals_ += tick - it->second - 1;
      note_event(static_cast<double>(tick) / scenario_.control_rate_hz, "signals_missing",
                 {{"dog", name_of(dog_id)}, {"first", it->second + 1}, {"last", tick - 1}});
    }
    it->second = std::max(it->second, tick);
  }
}

bool EpisodeMonitor::signals_arrived_before(const WorldObs& w) const {
  // A dog's signals come from one reliable writer, in order: once it has signalled tick
  // w.tick or later, all its signals before w.tick (both levels) are here.
  for (const RobotObs& r : w.robots) {
    if (r.role != Role::kDog || lost_dogs_.count(r.id) != 0) continue;
    const auto first = dog_first_tick_.find(r.id);
    if (first != dog_first_tick_.end() && first->second >= w.tick) continue;
    const auto through = signalled_through_.find(r.id);
    if (through == signalled_through_.end() || through->second < w.tick) return false;
  }
  return true;
}

void EpisodeMonitor::apply_signals_before(std::uint64_t tick) {
  auto due = std::stable_partition(held_signals_.begin(), held_signals_.end(),
                                   [&](const HeldSignal& h) { return h.tick >= tick; });
  std::vector<HeldSignal> apply(due, held_signals_.end());
  held_signals_.erase(due, held_signals_.end());
  // In decision order, whatever the arrival order: by tick, dog, allocation before motion.
  std::sort(apply.begin(), apply.end(), [](const HeldSignal& a, const HeldSignal& b) {
    return std::tie(a.tick, a.dog_id, a.motion_level) < std::tie(b.tick, b.dog_id, b.motion_level);
  });
  for (const HeldSignal& h : apply) {
    const double time_s = static_cast<double>(h.tick) / scenario_.control_rate_hz;
    if (!h.motion_level) {
      note_decision(h.dog_id, time_s, h.target_sheep_id, false);
    } else if (h.chosen_antibody >= 0) {
      note_decision(h.dog_id, time_s, h.target_sheep_id, true);
    }
  }
}

namespace {
// The faults after which a result, even a success, was not reached by the controllers the
// scenario describes: one of them was gone or the world stepped without its command.
bool degrading(const std::string& kind) {
  return kind == "controller_lost" || kind == "deadline_missed";
}
}  // namespace

void EpisodeMonitor::note_fault(const std::string& kind, std::uint64_t count, double time_s,
                                const nlohmann::json& detail) {
  if (count == 0) return;
  if (kind == "controller_lost" && detail.is_object() && detail.contains("robot_id") &&
      detail["robot_id"].is_number_unsigned()) {
    lost_dogs_.insert(detail["robot_id"].get<std::uint32_t>());
  }
  faults_[kind] += count;
  if (fault_notes_[kind]++ >= kFaultEventsListed) return;
  nlohmann::json d = detail.is_null() ? nlohmann::json::object() : detail;
  d["fault"] = kind;
  d["count"] = count;
  note_event(time_s, "fault", d);
}

std::vector<std::string> EpisodeMonitor::degraded_by() const {
  std::vector<std::string> why;
  // Only a herding result can be degraded. An episode a fault ended has none, and what
  // followed that fault (the world reporting the controller of a process that stopped on an
  // exception as lost) is part of it: it ends alike in both engines (issue 28).
  if (outcome_ != Outcome::kRunning && outcome_ != Outcome::kSuccess &&
      outcome_ != Outcome::kTimeLimit) {
    return why;
  }
  for (const auto& [kind, n] : faults_) {
    if (n > 0 && degrading(kind)) why.push_back(kind);
  }
  // A record with a gap was judged on part of the episode (issue 28).
  if (missing_ticks_ > 0) why.emplace_back("missing_ticks");
  if (missing_signals_ > 0) why.emplace_back("missing_signals");
  return why;
}

bool EpisodeMonitor::degraded() const { return !degraded_by().empty(); }

void EpisodeMonitor::abort(Outcome outcome, const std::string& reason) {
  judge_held();  // what was observed counts, up to the end
  if (finished()) return;
  outcome_ = outcome;
  reason_ = reason;
  note_event(last_time_s_, "ended", {{"outcome", to_string(outcome)}, {"reason", reason}});
  if (!phases_.empty()) phases_.back().end_s = last_time_s_;
}

Outcome EpisodeMonitor::observe(const WorldObs& w) {
  if (finished()) return outcome_;
  const bool newer = held_states_.empty() ? (!last_tick_ || w.tick > *last_tick_)
                                          : w.tick > held_states_.back().tick;
  if (!newer) return outcome_;  // a repeat (republished tick) or out of order
  held_states_.push_back(w);
  for (const RobotObs& r : w.robots) {
    if (r.role == Role::kDog) dog_first_tick_.emplace(r.id, w.tick);
  }
  std::size_t judged = 0;
  while (judged < held_states_.size() && !finished() &&
         (held_states_[judged].tick + signal_lag_ticks_ <= w.tick ||
          signals_arrived_before(held_states_[judged]))) {
    judge(held_states_[judged++]);
  }
  held_states_.erase(held_states_.begin(),
                     held_states_.begin() + static_cast<std::ptrdiff_t>(judged));
  if (finished()) held_states_.clear();
  return outcome_;
}

void EpisodeMonitor::judge_held() {
  for (const WorldObs& w : held_states_) {
    if (finished()) break;
    judge(w);
  }
  held_states_.clear();
}

// One observed state is judged by rules whose order is the result's meaning: the tick's
// bookkeeping, each robot's (zone entries and exits, border contacts, its trajectory row), the
// phase, then the outcome checks.
void EpisodeMonitor::judge(const WorldObs& w) {
  const double step_s = note_tick(w);
  TickCounts counts;
  for (const auto& r : w.robots) observe_robot(w, r, &counts);
  const int outside = counts.sheep_total - counts.sheep_in;
  note_phase(w.time_s, outside, counts.any_motion, counts.dogs_alive);
  note_in_zone(w.time_s, counts.sheep_in, counts.sheep_total);
  note_stall(w.time_s, step_s, counts.dogs > 0 && outside > 0 && counts.dogs_still);
  check_outcome(w.time_s, counts.sheep_in, counts.sheep_total);
}

double EpisodeMonitor::note_tick(const WorldObs& w) {
  if (!last_tick_) note_event(w.time_s, "started", {{"tick", w.tick}});
  const double step_s = last_tick_ ? w.time_s - last_time_s_ : 0.0;
  const std::uint64_t expected_tick = last_tick_ ? *last_tick_ + 1 : 0;
  if (w.tick > expected_tick) {
    missing_ticks_ += w.tick - expected_tick;
    missing_ranges_.emplace_back(expected_tick, w.tick - 1);
    note_event(w.time_s, "ticks_missing", {{"first", expected_tick}, {"last", w.tick - 1}});
  }
  apply_signals_before(w.tick);
  last_tick_ = w.tick;
  ++ticks_;
  last_time_s_ = w.time_s;
  return step_s;
}

void EpisodeMonitor::observe_robot(const WorldObs& w, const RobotObs& r, TickCounts* counts) {
  auto& t = tracks_[r.id];
  t.role = r.role;
  const bool z = in_zone(r);
  const bool b = near_border(r);
  if (t.seen) {
    t.path_m += std::hypot(r.x_m - t.last_x, r.y_m - t.last_y);
    if (t.was_alive && !r.alive) {
      note_event(w.time_s, "robot_failed", {{"robot", name_of(r.id)}});
      if (r.role == Role::kDog) failures_.push_back({r.id, w.time_s, std::nullopt});
    }
    if (!t.was_alive && r.alive) note_event(w.time_s, "robot_revived", {{"robot", name_of(r.id)}});
  } else if (ticks_ > 1) {
    note_event(w.time_s, "robot_joined", {{"robot", name_of(r.id)}});
  }
  if (b && (!t.seen || !t.was_near_border)) ++t.border_contacts;
  if (r.role == Role::kSheep) {
    ++counts->sheep_total;
    if (z) ++counts->sheep_in;
    if (z && (!t.seen || !t.was_in_zone)) {
      if (!t.first_entry_s) t.first_entry_s = w.time_s;
      t.last_entry_s = w.time_s;
      ++t.zone_entries;
      note_event(w.time_s, "sheep_entered_zone", {{"sheep", name_of(r.id)}});
    } else if (!z && t.seen && t.was_in_zone) {
      ++t.zone_exits;
      note_event(w.time_s, "sheep_left_zone", {{"sheep", name_of(r.id)}});
    }
  } else {
    if (r.alive) ++counts->dogs_alive;
    counts->any_motion = counts->any_motion || t.motion;
    ++counts->dogs;
    counts->dogs_still = still(t, r, w.time_s) && counts->dogs_still;
  }
  t.seen = true;
  t.was_in_zone = z;
  t.was_near_border = b;
  t.was_alive = r.alive;
  t.last_x = r.x_m;
  t.last_y = r.y_m;
  if (!keep_trajectories_) return;
  if (rows_.capacity() == 0) {
    // The whole episode's rows at once: a vector grown by doubling copied each row about once
    // more and touched twice the pages (2-3 % of a 10/100 episode). Only the pages used are
    // ever touched; the bound keeps a scenario of hours from asking for more than 2 GB.
    const double ticks = scenario_.time_limit_s * scenario_.control_rate_hz + 2.0;
    const double rows = ticks * static_cast<double>(scenario_.robots.size());
    constexpr double kMaxReservedRows = 2e9 / sizeof(TrajectoryRow);
    rows_.reserve(static_cast<std::size_t>(std::clamp(rows, 1.0, kMaxReservedRows)));
  }
  rows_.push_back({w.tick, w.time_s, r.x_m, r.y_m, r.yaw_rad, r.id,
                   r.role == Role::kDog ? t.target : kNone, r.role, r.alive, z});
}

// Phases: T2 (cooperation) when dogs act on the motion level, or - for strategies without
// that level - when fewer sheep are left outside than dogs are alive; T1 otherwise.
void EpisodeMonitor::note_phase(double time_s, int outside, bool any_motion, int dogs_alive) {
  const bool t2 = any_motion || (outside > 0 && outside < dogs_alive);
  const std::string phase = outside == 0 ? "done" : (t2 ? "T2" : "T1");
  // A change counts once it lasted kMinPhaseS (one-tick flickers of the motion level are not
  // phases); "done" counts at once.
  constexpr double kMinPhaseS = 0.25;
  if (phases_.empty()) {
    phases_.push_back({phase, time_s, time_s});
  } else if (phase == phases_.back().name) {
    pending_phase_.clear();
    phases_.back().end_s = time_s;
  } else {
    if (phase != pending_phase_) {
      pending_phase_ = phase;
      pending_since_s_ = time_s;
    }
    if (phase == "done" || time_s - pending_since_s_ >= kMinPhaseS) {
      phases_.back().end_s = pending_since_s_;
      phases_.push_back({phase, pending_since_s_, time_s});
      pending_phase_.clear();
    } else {
      phases_.back().end_s = time_s;
    }
  }
}

// Success once every sheep has been in the zone for hold_time_s, else the time limit.
void EpisodeMonitor::check_outcome(double time_s, int sheep_in, int sheep_total) {
  if (sheep_total > 0 && sheep_in == sheep_total) {
    if (!all_in_since_s_) all_in_since_s_ = time_s;
    if (time_s - *all_in_since_s_ >= scenario_.hold_time_s - 1e-9) {
      time_to_herd_s_ = *all_in_since_s_;
      outcome_ = Outcome::kSuccess;
      reason_ = "every sheep in the zone for " + duration_text(scenario_.hold_time_s);
      note_event(time_s, "ended", {{"outcome", "success"}, {"time_to_herd_s", *time_to_herd_s_}});
    }
  } else {
    all_in_since_s_.reset();
  }
  if (!finished() && time_s >= scenario_.time_limit_s - 1e-9) {
    outcome_ = Outcome::kTimeLimit;
    reason_ = "time limit " + duration_text(scenario_.time_limit_s);
    note_event(time_s, "ended", {{"outcome", "time_limit"}});
  }
}

bool EpisodeMonitor::still(RobotTrack& t, const RobotObs& r, double time_s) {
  t.recent.push_back({time_s, r.x_m, r.y_m});
  // Keep the newest sample at or before the window's start, so the window is always full.
  while (t.recent.size() >= 2 && t.recent[1].time_s <= time_s - kStallWindowS + 1e-9) {
    t.recent.pop_front();
  }
  if (!r.alive) return true;
  const auto& from = t.recent.front();
  const double elapsed_s = time_s - from.time_s;
  if (elapsed_s < kStallWindowS - 1e-9) return false;  // too little history to say
  return std::hypot(r.x_m - from.x_m, r.y_m - from.y_m) < kStallSpeedMps * elapsed_s;
}

// A stalled state counts the step from the state before it, so stalled_s is a sum of steps.
void EpisodeMonitor::note_stall(double time_s, double step_s, bool stalled) {
  if (stalled) {
    stalled_s_ += step_s;
    if (!stalled_since_s_) {
      stalled_since_s_ = time_s - step_s;
      nlohmann::json targets = nlohmann::json::object();
      for (const auto& [id, t] : tracks_) {
        if (t.role == Role::kDog) targets[name_of(id)] = t.target == kNone ? "" : name_of(t.target);
      }
      note_event(time_s, "stall_started", {{"since_s", *stalled_since_s_}, {"targets", targets}});
    }
    longest_stall_s_ = std::max(longest_stall_s_, time_s - *stalled_since_s_);
  } else if (stalled_since_s_) {
    note_event(time_s, "stall_ended", {{"stalled_s", time_s - step_s - *stalled_since_s_}});
    stalled_since_s_.reset();
  }
}

void EpisodeMonitor::note_in_zone(double time_s, int sheep_in, int sheep_total) {
  sheep_in_ = sheep_in;
  sheep_total_ = sheep_total;
  for (int i = 0; i < 3; ++i) {
    if (!time_to_fraction_s_[i] && sheep_total > 0 &&
        sheep_in >= kFractions[i] * sheep_total - 1e-9) {
      time_to_fraction_s_[i] = time_s;
    }
  }
  if (time_s + 1e-9 >= next_sample_s_) {
    series_time_s_.push_back(time_s);
    series_in_.push_back(sheep_in);
    series_total_.push_back(sheep_total);
    while (next_sample_s_ <= time_s + 1e-9) next_sample_s_ += kSeriesPeriodS;
  }
}

// Stalls: every dog still (under kStallSpeedMps over kStallWindowS) while a sheep is out; dog
// failures with the first reallocation after each.
void EpisodeMonitor::add_stalls_and_failures(nlohmann::json* s) const {
  (*s)["stalled_s"] = stalled_s_;
  (*s)["stalled_longest_s"] = longest_stall_s_;
  nlohmann::json failures = nlohmann::json::array();
  for (const Failure& f : failures_) {
    failures.push_back({{"dog", name_of(f.dog_id)},
                        {"failed_s", f.failed_s},
                        {"first_reallocation_after_s",
                         f.reallocated_s ? nlohmann::json(*f.reallocated_s) : nlohmann::json()}});
  }
  (*s)["reallocations_after_failure"] = failures;
}

nlohmann::json EpisodeMonitor::summary() const {
  nlohmann::json s;
  s["scenario"] = scenario_.name;
  s["scenario_file"] = scenario_.source;
  s["seed"] = seed_;
  s["strategy"] = strategy_;
  s["mode"] = mode_;
  s["outcome"] = to_string(outcome_);
  s["success"] = outcome_ == Outcome::kSuccess;
  s["reason"] = reason_;
  s["degraded"] = degraded();
  s["degraded_by"] = degraded_by();
  s["faults"] = faults_;
  s["time_to_herd_s"] = time_to_herd_s_ ? nlohmann::json(*time_to_herd_s_) : nlohmann::json();
  s["sim_time_s"] = last_time_s_;
  s["ticks"] = ticks_;
  // Partial success (all-or-nothing is `success`): the flock's share in the zone at the end,
  // when 50/90/100% were first in (null: never), and the count over time.
  s["sheep_in_zone_at_end"] = sheep_in_;
  s["sheep_total_at_end"] = sheep_total_;
  s["fraction_in_zone_at_end"] =
      sheep_total_ > 0 ? static_cast<double>(sheep_in_) / sheep_total_ : 0.0;
  nlohmann::json reached = nlohmann::json::object();
  for (int i = 0; i < 3; ++i) {
    reached[std::to_string(static_cast<int>(100 * kFractions[i]))] =
        time_to_fraction_s_[i] ? nlohmann::json(*time_to_fraction_s_[i]) : nlohmann::json();
  }
  s["time_to_fraction_s"] = reached;
  s["in_zone_over_time"] = {{"period_s", kSeriesPeriodS},
                            {"time_s", series_time_s_},
                            {"in_zone", series_in_},
                            {"sheep", series_total_}};
  add_stalls_and_failures(&s);
  s["missing_ticks"] = missing_ticks_;
  s["missing_tick_ranges"] = missing_ranges_;
  s["missing_signals"] = missing_signals_;
  const herding_geometry::ArenaConfig& arena = scenario_.arena;
  s["zone"] = {{"x_m", arena.safety_zone.x_m},
               {"y_m", arena.safety_zone.y_m},
               {"radius_m", arena.safety_zone.radius_m}};
  s["arena"] = {{"x_min_m", arena.bounds.x_min_m},
                {"x_max_m", arena.bounds.x_max_m},
                {"y_min_m", arena.bounds.y_min_m},
                {"y_max_m", arena.bounds.y_max_m}};
  nlohmann::json sheep = nlohmann::json::object(), dogs = nlohmann::json::object();
  double dog_path_total = 0.0;
  int border_total = 0, switches_total = 0;
  for (const auto& [id, t] : tracks_) {
    if (!t.seen) continue;
    border_total += t.border_contacts;
    if (t.role == Role::kSheep) {
      sheep[name_of(id)] = {
          {"id", id},
          {"first_entry_s", t.first_entry_s ? nlohmann::json(*t.first_entry_s) : nlohmann::json()},
          {"last_entry_s", t.last_entry_s ? nlohmann::json(*t.last_entry_s) : nlohmann::json()},
          {"zone_entries", t.zone_entries},
          {"zone_exits", t.zone_exits},
          {"in_zone_at_end", t.was_in_zone},
          {"path_length_m", t.path_m},
          {"border_contacts", t.border_contacts}};
    } else {
      dog_path_total += t.path_m;
      switches_total += t.allocation_switches;
      dogs[name_of(id)] = {{"id", id},
                           {"path_length_m", t.path_m},
                           {"border_contacts", t.border_contacts},
                           {"allocation_switches", t.allocation_switches}};
    }
  }
  s["sheep"] = sheep;
  s["dogs"] = dogs;
  s["dog_path_length_total_m"] = dog_path_total;
  s["border_contacts_total"] = border_total;
  s["allocation_switches_total"] = switches_total;
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& p : phases_) {
    phases.push_back({{"phase", p.name}, {"start_s", p.start_s}, {"end_s", p.end_s}});
  }
  s["phases"] = phases;
  return s;
}

std::string EpisodeMonitor::trajectories_csv() const {
  std::string csv = "tick,time_s,id,name,role,x_m,y_m,yaw_rad,alive,in_zone,target\n";
  csv.reserve(csv.size() + 64 * rows_.size());
  // The rows printf's "%llu,%.4f,%u,%s,%s,%.5f,%.5f,%.4f,%d,%d,%s\n" gave, built in place:
  // std::to_chars prints a double as printf does at the same precision, byte for byte, at a
  // fraction of its cost (printf was 5 % of a 10/100 episode's CPU).
  for (const TrajectoryRow& r : rows_) {
    append_integer(&csv, r.tick);
    csv += ',';
    append_fixed(&csv, r.time_s, 4);
    csv += ',';
    append_integer(&csv, r.id);
    csv += ',';
    csv += name_of(r.id);
    csv += ',';
    csv += to_string(r.role);
    csv += ',';
    append_fixed(&csv, r.x_m, 5);
    csv += ',';
    append_fixed(&csv, r.y_m, 5);
    csv += ',';
    append_fixed(&csv, r.yaw_rad, 4);
    csv += r.alive ? ",1," : ",0,";
    csv += r.in_zone ? "1," : "0,";
    if (r.target != kNone) csv += name_of(r.target);
    csv += '\n';
  }
  return csv;
}

std::string EpisodeMonitor::events_jsonl() const {
  std::string out;
  for (const auto& e : events_) out += e.dump() + "\n";
  return out;
}

// Over 80 lines on purpose: the report a user reads, line by line in printed order; split, the
// layout would be spread over helpers that each print a fragment.
std::string EpisodeMonitor::text_summary() const { return episode_text_summary(summary()); }

}  // namespace experiment_runner
