#include "immune_core/immune_plus_dog.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "immune_core/paper_sheep.hpp"

namespace immune_core {

ParameterBinder ImmunePlusParams::binder(ImmunePlusParams* p, const std::string& owner) {
  ParameterBinder b(owner);
  const double inf = 1e300;
  b.bind("alpha", &p->network.alpha)
      .bind("beta", &p->network.beta)
      .bind("K", &p->network.natural_death_rate)
      .bind("m_same_target", &p->m_same_target, -inf, 0.0)
      .bind("k_a", &p->field.k_a, 0.0, inf)
      .bind("k_r", &p->field.k_r, 0.0, inf)
      .bind("rho_0_m", &p->field.rho_0_m, 1e-6, 100.0)
      .bind("wall_rho_0_m", &p->field.wall_rho_0_m, 1e-6, 100.0)
      .bind("F_max", &p->field.F_max, 1e-9, inf)
      .bind("band_half_width_m", &p->field.band_half_width_m, 0.0, 100.0)
      .bind("drive_offset_m", &p->field.drive_offset_m, 0.0, 100.0)
      .bind("wall_margin_m", &p->field.wall_margin_m, 0.0, 100.0)
      .bind("drive_cone_rad", &p->field.drive_cone_rad, 0.0, 3.14159)
      .bind("drive_cone_blend_rad", &p->field.drive_cone_blend_rad, 0.0, 3.14159)
      .bind("standoff_m", &p->field.standoff_m, 0.0, 100.0)
      .bind("sheep_clearance_m", &p->field.sheep_clearance_m, 0.0, 100.0)
      .bind("max_speed_mps", &p->max_speed_mps, 1e-6, 100.0)
      .bind("lookahead_s", &p->lookahead_s, 1e-6, 100.0)
      .bind_int("peer_timeout_ticks", &p->peer_timeout_ticks, 0, 1000000000)
      .bind("group_link_m", &p->group_link_m, 0.0, 100.0)
      .bind_int("sheep_per_dog", &p->sheep_per_dog, 1, 1000000)
      .bind("switch_cost", &p->switch_cost, 0.0, inf)
      .bind("scare_radius_m", &p->scare_radius_m, 0.0, 100.0)
      .bind("stall_window_s", &p->stall_window_s, 1e-3, 1e6)
      .bind("stall_progress_m", &p->stall_progress_m, 0.0, 100.0)
      .bind("engage_radius_m", &p->engage_radius_m, 0.0, 1e6)
      .bind("reach_window_s", &p->reach_window_s, 0.0, 1e6)
      .bind("exhaustion_s", &p->exhaustion_s, 0.0, 1e6)
      .bind("standstill_s", &p->standstill_s, 1e-3, 1e6)
      .bind("standstill_m", &p->standstill_m, 0.0, 100.0)
      .bind("drive_gain_per_s", &p->drive_gain_per_s, 0.0, 1e6)
      .bind("contact_rho_0_m", &p->contact_rho_0_m, 1e-6, 100.0)
      .bind("wall_clearance_m", &p->wall_clearance_m, 0.0, 100.0)
      .bind("aim_clearance_m", &p->aim_clearance_m, 0.0, 100.0)
      .bind("approach_radius_m", &p->approach_radius_m, 0.0, 100.0)
      .bind("approach_angle_rad", &p->approach_angle_rad, 0.0, 3.14159)
      .bind("approach_step_rad", &p->approach_step_rad, 1e-3, 3.14159)
      .bind("wall_escape_m", &p->wall_escape_m, 0.0, 100.0)
      .bind("sheep_wall_slide_m", &p->sheep_wall_slide_m, 0.0, 100.0)
      .bind("pen_clearance_m", &p->pen_clearance_m, 0.0, 100.0)
      .bind("pen_keep_out_m", &p->pen_keep_out_m, 0.0, 100.0)
      .bind("pen_step_rad", &p->pen_step_rad, 1e-3, 3.14159)
      .bind_bool("mutate_failed_responses", &p->mutate_failed_responses)
      .bind("detour_hysteresis_rad", &p->detour_hysteresis_rad, 0.0, 3.14159)
      .bind_bool("wait_clear_of_pen", &p->wait_clear_of_pen)
      .bind("gap_open_m", &p->gap_open_m, 0.0, 100.0);
  ResponseMemoryParams::bind(b, &p->response_memory);
  return b;
}

ImmunePlusParams ImmunePlusParams::from_parameters(const Parameters& params,
                                                   const std::string& owner) {
  ImmunePlusParams p;
  binder(&p, owner).apply(params);
  return p;
}

std::vector<SheepGroup> group_sheep(const Observation& obs, double link_m) {
  SheepGrouping work;
  std::vector<SheepGroup> groups;
  group_sheep(obs, link_m, &work, &groups);
  return groups;
}

namespace {
std::size_t find_root(std::vector<std::size_t>* parent, std::size_t i) {
  std::vector<std::size_t>& p = *parent;
  while (p[i] != i) i = p[i] = p[p[i]];
  return i;
}

// Union-find over work->position_m: work->parent joins every two within link_m. The pairs are
// found by a sweep along x (every pair was a tenth of a 10/100 episode's CPU, and grows with
// the square of the flock); the groups do not depend on the order of the unions. Sorted as
// (x, index) pairs over a copy of the positions, the comparisons and the sweep read
// contiguous memory instead of reaching into the observation through two indices.
void link_within(double link_m, SheepGrouping* work) {
  const std::vector<Eigen::Vector2d>& pos = work->position_m;
  std::vector<std::size_t>& parent = work->parent;
  parent.resize(pos.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  std::vector<std::pair<double, std::size_t>>& by_x = work->by_x;
  by_x.resize(pos.size());
  for (std::size_t a = 0; a < pos.size(); ++a) by_x[a] = {pos[a].x(), a};
  std::sort(by_x.begin(), by_x.end());
  // A margin far above rounding: a pair the norm below links is never skipped.
  const double reach_m = link_m + 1e-9;
  for (std::size_t i = 0; i < by_x.size(); ++i) {
    const std::size_t a = by_x[i].second;
    const Eigen::Vector2d& pa = pos[a];
    for (std::size_t j = i + 1; j < by_x.size(); ++j) {
      const std::size_t b = by_x[j].second;
      const Eigen::Vector2d& pb = pos[b];
      if (pb.x() - pa.x() > reach_m) break;
      if (std::abs(pb.y() - pa.y()) > reach_m) continue;
      if ((pa - pb).norm() <= link_m) parent[find_root(&parent, a)] = find_root(&parent, b);
    }
  }
}

// A group's centre and its rear member (furthest from the zone centre, ties to the lower id).
void rear_and_centre(const Observation& obs, SheepGroup* g) {
  double rear_m = -1.0;
  for (std::size_t i : g->members) {
    const SeenAgent& s = obs.sheep[i];
    g->centre_m += s.position_m;
    const double d = (s.position_m - centre_of(obs.arena.safety_zone)).norm();
    if (d > rear_m + 1e-12 || (std::abs(d - rear_m) <= 1e-12 && s.id < g->rear_id)) {
      rear_m = d;
      g->rear_id = s.id;
    }
  }
  g->centre_m /= static_cast<double>(g->members.size());
}
}  // namespace

void group_sheep(const Observation& obs, double link_m, SheepGrouping* work,
                 std::vector<SheepGroup>* groups) {
  std::vector<std::size_t>& out = work->outside;
  out.clear();
  for (std::size_t i = 0; i < obs.sheep.size(); ++i) {
    if (!obs.arena.safety_zone.contains(obs.sheep[i].position_m.x(), obs.sheep[i].position_m.y()))
      out.push_back(i);
  }
  work->position_m.resize(out.size());
  for (std::size_t a = 0; a < out.size(); ++a) work->position_m[a] = obs.sheep[out[a]].position_m;
  link_within(link_m, work);
  // The groups' vectors are kept (resize, not clear) so their members' storage is reused.
  std::size_t count = 0;
  std::vector<std::size_t>& group_of_root = work->group_of_root;
  group_of_root.assign(out.size(), out.size());
  for (std::size_t a = 0; a < out.size(); ++a) {
    std::size_t& g = group_of_root[find_root(&work->parent, a)];
    if (g == out.size()) {
      g = count++;
      if (groups->size() < count) groups->emplace_back();
      SheepGroup& fresh = (*groups)[g];
      fresh.members.clear();
      fresh.rear_id = 0;
      fresh.centre_m.setZero();
    }
    (*groups)[g].members.push_back(out[a]);
  }
  groups->resize(count);
  for (SheepGroup& g : *groups) rear_and_centre(obs, &g);
  std::sort(groups->begin(), groups->end(),
            [](const SheepGroup& a, const SheepGroup& b) { return a.rear_id < b.rear_id; });
}

namespace {
const SeenAgent* find_sheep(const Observation& obs, std::uint32_t id) {
  for (const auto& s : obs.sheep) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

// The point 1.05 R_m from C on the tangent to the circle (C, R_m) from a point dog_m from C at
// angle dog_rad, on `side` (+1 counter-clockwise): the way round a disc or the pen.
Eigen::Vector2d tangent_point(const Eigen::Vector2d& C, double R_m, double dog_rad, double dog_m,
                              int side) {
  const double a = dog_rad + side * std::acos(std::min(1.0, R_m / dog_m));
  return C + 1.05 * R_m * Eigen::Vector2d(std::cos(a), std::sin(a));
}

// Seen from a disc's centre, how far the goal (to_goal from it) is off straight behind it from
// the dog (to_dog): near 0 both ways round are as long.
double off_behind_rad(const Eigen::Vector2d& to_dog, const Eigen::Vector2d& to_goal) {
  const double cross = to_dog.x() * to_goal.y() - to_dog.y() * to_goal.x();
  return M_PI - std::abs(std::atan2(cross, to_dog.dot(to_goal)));
}

int index_of(const std::vector<std::int32_t>& ids, std::int32_t id) {
  const auto it = std::find(ids.begin(), ids.end(), id);
  return it == ids.end() ? -1 : static_cast<int>(it - ids.begin());
}
}  // namespace

ImmunePlusDog::ImmunePlusDog(const ImmunePlusParams& params)
    : params_(params),
      field_(params.field),
      contact_field_([&params] {
        PotentialFieldParams p = params.field;
        p.rho_0_m = params.contact_rho_0_m;
        return p;
      }()),
      network_(params.network),
      response_memory_(params.response_memory),
      zone_entries_(params.aim_clearance_m) {}

void ImmunePlusDog::reset() {
  last_g_.clear();
  last_target_ = kNoSheep;
  progress_target_ = kNoSheep;
  exhausted_until_s_.clear();
  failed_responses_.clear();
  approach_side_ = 0;
  pen_side_ = 0;
  detour_side_ = 0;
  zone_entries_.clear();
  response_memory_.consolidate();  // the episode's evidence counts from the next one
}

double ImmunePlusDog::group_affinity(const Observation& obs, const Eigen::Vector2d& X,
                                     const Eigen::Vector2d& sheep_m) const {
  // The attractive part of the field alone: |F_at| = k_a |X - X_goal| grows with the way to
  // the driving point and nothing else, so a dog held still by repulsions is not "close".
  const Eigen::Vector2d goal = driving_point(obs, sheep_m);
  const double F_at = field_.attractive_force(X, goal).norm();
  return field_.affinity(std::min(F_at, field_.params().F_max));
}

void ImmunePlusDog::collect_fresh_peers(const Observation& obs,
                                        const std::vector<PeerSignal>& peers) {
  fresh_.clear();
  for (const auto& p : peers) {
    if (p.sender == obs.self_id || p.level != SignalLevel::kAllocation) continue;
    if (p.tick + static_cast<std::uint64_t>(params_.peer_timeout_ticks) < obs.tick) continue;
    fresh_.push_back(&p);
  }
}

void ImmunePlusDog::affinities(const Observation& obs, Antibodies* ab) const {
  // ab is decide()'s scratch from the last tick: what the others do not overwrite starts empty.
  ab->ids.clear();
  ab->g.clear();
  ab->memory_K.clear();
  group_sheep(obs, params_.group_link_m, &grouping_, &ab->groups);
  for (const SheepGroup& grp : ab->groups) {
    ab->ids.push_back(static_cast<std::int32_t>(grp.rear_id));
    ab->g.push_back(group_affinity(obs, obs.position_m, find_sheep(obs, grp.rear_id)->position_m));
  }
}

bool ImmunePlusDog::peer_waiting(std::int32_t id) const {
  for (const PeerSignal* p : fresh_) {
    if (p->chosen_antibody < 0 && index_of(p->antibody_ids, id) >= 0) return true;
  }
  return false;
}

bool ImmunePlusDog::admits(const SheepGroup& group, int dogs) const {
  const int cap = static_cast<int>(
      (group.members.size() + static_cast<std::size_t>(params_.sheep_per_dog) - 1) /
      static_cast<std::size_t>(params_.sheep_per_dog));
  return dogs < std::max(1, cap);
}

void ImmunePlusDog::concentrations(const Observation& obs, Antibodies* ab) const {
  const std::size_t n = ab->ids.size();
  ab->A.assign(n, 0.0);
  ab->coupled.assign(n, 0);
  ab->exhausted.assign(n, false);
  const auto& net = params_.network;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t id = ab->ids[i];
    // Eq. 2 over the peers that chose this antigen and are better placed: both sides compare
    // the affinities of the same (last) tick, so exactly one of two equal dogs yields.
    const auto last = std::lower_bound(
        last_g_.begin(), last_g_.end(), id,
        [](const std::pair<std::int32_t, double>& e, std::int32_t v) { return e.first < v; });
    const double mine = last != last_g_.end() && last->first == id ? last->second : ab->g[i];
    double S = 0.0;
    int coupled = 0;
    for (const PeerSignal* p : fresh_) {
      if (p->chosen_antibody != id) continue;
      const int j = index_of(p->antibody_ids, id);
      if (j < 0 || static_cast<std::size_t>(j) >= p->affinities.size()) continue;
      const double g_p = p->affinities[static_cast<std::size_t>(j)];
      if (g_p > mine + 1e-9 || (std::abs(g_p - mine) <= 1e-9 && p->sender < obs.self_id)) {
        S += params_.m_same_target * g_p;
        ++coupled;
      }
    }
    ab->coupled[i] = coupled;
    const bool suppressed = !admits(ab->groups[i], coupled);
    // N of eq. 1: the B-cells coupled to this antibody, not the number of antigens.
    const double stimulation = suppressed && coupled > 0 ? net.beta / coupled * S : 0.0;
    double K = net.natural_death_rate;
    bool expressed = false, exhausted = false;
    for (std::size_t m : ab->groups[i].members) {
      const std::uint32_t sid = obs.sheep[m].id;
      expressed = expressed || sid == last_target_;
      const auto e = exhausted_until_s_.find(sid);
      exhausted = exhausted || (e != exhausted_until_s_.end() && obs.time_s < e->second);
    }
    if (!expressed) K += params_.switch_cost;
    if (exhausted) K += params_.field.F_max;
    if (!ab->memory_K.empty()) K += ab->memory_K[i];
    ab->exhausted[i] = exhausted;
    ab->A[i] = net.alpha * ab->g[i] + stimulation - K;
  }
}

void ImmunePlusDog::recall_responses(const Observation& obs, Antibodies* ab) {
  // Only antigens not expressed last tick: the memory weighs which response to take up; one
  // running is judged by its progress (exhaustion), as without memory.
  bool any = false;
  std::vector<double> shift(ab->ids.size(), 0.0);
  for (std::size_t i = 0; i < ab->ids.size(); ++i) {
    const SheepGroup& grp = ab->groups[i];
    const bool expressed = std::any_of(grp.members.begin(), grp.members.end(), [&](std::size_t m) {
      return obs.sheep[m].id == last_target_;
    });
    if (expressed) continue;
    const Eigen::Vector2d& rear_m = find_sheep(obs, grp.rear_id)->position_m;
    shift[i] = response_memory_.death_rate_shift(
        ResponseMemory::situation(obs, obs.position_m, rear_m, grp.members.size()));
    any = any || shift[i] != 0.0;
  }
  if (any) ab->memory_K = std::move(shift);
}

void ImmunePlusDog::note_memory_decision(const Antibodies& ab, int best) {
  std::vector<double> without(ab.A);
  for (std::size_t i = 0; i < without.size(); ++i) without[i] += ab.memory_K[i];
  response_memory_.note_decision(ImmuneNetwork::select(without) != best);
}

void ImmunePlusDog::track_remembered_progress(const Observation& obs, const SheepGroup& group,
                                              std::uint32_t target) {
  // A new target begins a response; exhaustion in track_progress ends it as failed.
  if (target != last_target_) {
    const Eigen::Vector2d& rear_m = find_sheep(obs, group.rear_id)->position_m;
    response_memory_.begin(
        ResponseMemory::situation(obs, obs.position_m, rear_m, group.members.size()), target,
        (find_sheep(obs, target)->position_m - centre_of(obs.arena.safety_zone)).norm());
  }
  const auto before = exhausted_until_s_.find(target);
  const double until_before_s = before != exhausted_until_s_.end() ? before->second : -1.0;
  track_progress(obs, target);
  const auto after = exhausted_until_s_.find(target);
  if (after != exhausted_until_s_.end() && after->second != until_before_s) {
    response_memory_.exhausted(target);
  }
}

std::uint32_t ImmunePlusDog::slice_target(const Observation& obs, const SheepGroup& group,
                                          std::int32_t group_id) const {
  // The dogs on this antigen (peers by their last choice, this dog by its current one), in
  // lateral order across the group-to-zone line; the group's members in the same order, cut
  // into as many slices; this dog drives the rear member of its own slice.
  const Eigen::Vector2d u = (centre_of(obs.arena.safety_zone) - group.centre_m).normalized();
  const Eigen::Vector2d nrm(-u.y(), u.x());
  const auto lateral = [&](const Eigen::Vector2d& p) { return (p - group.centre_m).dot(nrm); };
  std::vector<std::pair<double, std::uint32_t>> dogs{{lateral(obs.position_m), obs.self_id}};
  for (const PeerSignal* p : fresh_) {
    if (p->chosen_antibody != group_id) continue;
    for (const auto& d : obs.dogs) {
      if (d.id == p->sender) dogs.emplace_back(lateral(d.position_m), d.id);
    }
  }
  const std::size_t m = group.members.size();
  const std::size_t k = std::min(dogs.size(), m);
  if (k <= 1) return group.rear_id;
  std::sort(dogs.begin(), dogs.end());
  std::size_t rank = 0;
  while (dogs[rank].second != obs.self_id) ++rank;
  rank = std::min(rank, k - 1);
  std::vector<std::pair<double, std::size_t>> members;
  for (std::size_t i : group.members) members.emplace_back(lateral(obs.sheep[i].position_m), i);
  std::sort(members.begin(), members.end());
  std::uint32_t target = group.rear_id;
  double rear_m = -1.0;
  for (std::size_t s = rank * m / k; s < (rank + 1) * m / k; ++s) {
    const SeenAgent& sheep = obs.sheep[members[s].second];
    const double d = (sheep.position_m - centre_of(obs.arena.safety_zone)).norm();
    if (d > rear_m) {
      rear_m = d;
      target = sheep.id;
    }
  }
  return target;
}

void ImmunePlusDog::track_progress(const Observation& obs, std::uint32_t target) {
  const SeenAgent* s = find_sheep(obs, target);
  const double d = (s->position_m - centre_of(obs.arena.safety_zone)).norm();
  if (target != progress_target_ || (obs.position_m - still_dog_m_).norm() > params_.standstill_m ||
      (s->position_m - still_sheep_m_).norm() > params_.standstill_m) {
    still_since_s_ = obs.time_s;
    still_dog_m_ = obs.position_m;
    still_sheep_m_ = s->position_m;
  }
  // The no-progress clock runs only while the dog is within reach of its sheep: a dog still on
  // its way to a far sheep has not failed on it yet. Counting the journey exhausted the antigen
  // of a lone dog before it arrived, and it ran between two sheep for the rest of the episode.
  const double reach_m = (obs.position_m - s->position_m).norm();
  const bool engaged = reach_m <= params_.engage_radius_m;
  // On the way there the dog's own approach is the progress: a dog that comes no nearer its
  // sheep for reach_window_s is held on its way (a detour round the zone against a way round
  // the sheep, each undoing the other at a wall: gen 3/5 seed 213 circled 110 s 0.47 m off
  // its sheep while two peers waited for it).
  if (target != progress_target_ || engaged || reach_m < reach_best_m_ - params_.stall_progress_m) {
    reach_best_m_ = reach_m;
    reach_time_s_ = obs.time_s;
  }
  const bool held_on_way = params_.reach_window_s > 0.0 && !engaged &&
                           obs.time_s - reach_time_s_ >= params_.reach_window_s;
  if (target != progress_target_ || !engaged ||
      d < progress_distance_m_ - params_.stall_progress_m) {
    const bool same = target == progress_target_;
    if (same && engaged) failed_responses_.erase(target);
    progress_target_ = target;
    progress_distance_m_ = d;
    progress_time_s_ = obs.time_s;
    if (!same) return;
  }
  // A stalled scene: no progress for stall_window_s, or the dog standing (at its goal, or held
  // there, near or far) and the sheep not answering for standstill_s: a jammed square sheep, a
  // balance.
  const bool standing = obs.time_s - still_since_s_ >= params_.standstill_s;
  if (obs.time_s - progress_time_s_ >= params_.stall_window_s || standing || held_on_way) {
    still_since_s_ = obs.time_s;
    reach_time_s_ = obs.time_s;
    // No progress on this antigen: its antibody dies off for a while (K_i raised).
    exhausted_until_s_[target] = obs.time_s + params_.exhaustion_s;
    ++failed_responses_[target];
    progress_time_s_ = obs.time_s;
    progress_distance_m_ = d;
  }
}

const std::vector<Eigen::Vector2d>& ImmunePlusDog::penned_sheep(const Observation& obs) const {
  if (filled_for_ != &obs) zone_entries_.observe(obs);  // decide() found them for this tick
  return zone_entries_.penned();
}

Eigen::Vector2d ImmunePlusDog::aim_point(const Observation& obs,
                                         const Eigen::Vector2d& sheep_m) const {
  // Where in the zone to send a sheep: the centre, unless sheep already in the zone stand on
  // the way (a dog pushing a sheep into a penned one is a force balance nothing resolves);
  // ZoneEntries has the rest.
  penned_sheep(obs);
  if (const auto exit = gap_exit(obs, sheep_m)) return *exit;
  return zone_entries_.aim_point(obs, sheep_m);
}

std::optional<Eigen::Vector2d> ImmunePlusDog::gap_exit(const Observation& obs,
                                                       const Eigen::Vector2d& sheep_m) const {
  // A sheep at a wall flees along it; beside the zone, where the zone's edge is nearer the
  // wall than a dog can pass, no dog gets behind it to push it in, and pushes along the wall
  // from either end only move it to and fro (docs/immune_model.md 11.14). Its way in starts
  // where the gap has opened: along the wall, past the zone's edge.
  if (!(params_.gap_open_m > 0)) return std::nullopt;
  const auto& zone = obs.arena.safety_zone;
  const auto& b = obs.arena.bounds;
  const double r = zone.radius_m;
  const Eigen::Vector2d c(zone.x_m, zone.y_m);
  // Each wall: the inward normal, and its distance along it from the wall to a point.
  struct Wall {
    Eigen::Vector2d inward;
    double at;  // the wall's coordinate along inward
  };
  const Wall walls[4] = {
      {{1, 0}, b.x_min_m}, {{-1, 0}, -b.x_max_m}, {{0, 1}, b.y_min_m}, {{0, -1}, -b.y_max_m}};
  for (const Wall& w : walls) {
    const double sheep_to_wall = sheep_m.dot(w.inward) - w.at;
    const double centre_to_wall = c.dot(w.inward) - w.at;
    if (sheep_to_wall >= params_.sheep_wall_slide_m || centre_to_wall - r >= params_.gap_open_m) {
      continue;
    }
    // Along the wall, the zone's edge is gap_open_m from it beyond |t| = half.
    const double inner = std::max(0.0, centre_to_wall - params_.gap_open_m);
    const double half = std::sqrt(std::max(0.0, r * r - inner * inner));
    const Eigen::Vector2d along(-w.inward.y(), w.inward.x());
    const double t = (sheep_m - c).dot(along);
    if (std::abs(t) >= half) continue;  // out of the gap already
    const double side = t >= 0 ? 1.0 : -1.0;
    const double exit_t = side * (half + params_.sheep_wall_slide_m);
    // On the sheep's line along the wall, past the gap's end.
    return Eigen::Vector2d(sheep_m + (exit_t - t) * along);
  }
  return std::nullopt;
}

Eigen::Vector2d ImmunePlusDog::driving_point(const Observation& obs,
                                             const Eigen::Vector2d& sheep_m) const {
  // drive_offset_m behind the sheep on the far side from its aim point, inside the walls: the
  // sheep flees straight away from the dog, so this is where its flight points at the zone.
  Eigen::Vector2d u = aim_point(obs, sheep_m) - sheep_m;
  u = u.norm() > 1e-9 ? Eigen::Vector2d(u.normalized()) : Eigen::Vector2d(1, 0);
  const double r = params_.field.drive_offset_m;
  const double m = params_.wall_clearance_m;
  const Eigen::Vector2d ideal = sheep_m - r * u;
  const double w = params_.sheep_wall_slide_m;
  const bool near_wall = inward_normals(obs.arena.bounds, sheep_m, w).norm() > 0;
  if (obs.arena.bounds.contains(ideal.x(), ideal.y(), m) && !near_wall) return ideal;
  // Near a wall the sheep slides along it (or bolts out of a corner) instead of fleeing
  // straight: of the places round it where the dog fits, the one whose flight, so changed,
  // points best at the aim. Clamping the ideal point to the walls put it inside the sheep or
  // on the side that presses it into the wall, where it stays for good.
  Eigen::Vector2d best = ideal;
  double best_score = -1e300;
  for (const Eigen::Vector2d& direction : ring_directions()) {
    const Eigen::Vector2d c = sheep_m + r * direction;
    if (!obs.arena.bounds.contains(c.x(), c.y(), m)) continue;
    const Eigen::Vector2d straight = (sheep_m - c).normalized();
    Eigen::Vector2d flight, bolt = Eigen::Vector2d::Zero();
    if (!slide_along_walls(straight, sheep_m, c, obs.arena.bounds, w, &flight, &bolt))
      flight = bolt;
    // Ties (several slides along the same wall) go to the point nearest the ideal one.
    const double score = flight.dot(u) - 1e-3 * (c - ideal).norm();
    if (score > best_score) {
      best_score = score;
      best = c;
    }
  }
  return best_score > -1e300 ? best : clamped(obs.arena.bounds, ideal, m);
}

Eigen::Vector2d ImmunePlusDog::approach_waypoint(const Observation& obs,
                                                 const Eigen::Vector2d& sheep_m,
                                                 const Eigen::Vector2d& goal) {
  const double R = params_.approach_radius_m;
  const Eigen::Vector2d to_dog = obs.position_m - sheep_m, to_goal = goal - sheep_m;
  if (R <= 0.0 || to_dog.norm() < 1e-9 || to_goal.norm() < 1e-9) return goal;
  const double dog_rad = std::atan2(to_dog.y(), to_dog.x());
  const double delta = std::remainder(std::atan2(to_goal.y(), to_goal.x()) - dog_rad, 2 * M_PI);
  if (std::abs(delta) <= params_.approach_angle_rad) {
    approach_side_ = 0;
    return goal;
  }
  // A point a step further round the sheep on the circle of radius R, on the side kept from
  // the last tick.
  const double step_rad = std::min(std::abs(delta), params_.approach_step_rad);
  const auto round = [&](int side) {
    const double a = dog_rad + side * step_rad;
    return clamped(obs.arena.bounds, sheep_m + R * Eigen::Vector2d(std::cos(a), std::sin(a)),
                   params_.wall_clearance_m);
  };
  // The shorter arc even where the walls cut it: a dog squeezing between a sheep and the wall
  // sends it away from the wall, where the longer way round the front would drive it into it.
  if (approach_side_ == 0) approach_side_ = delta > 0 ? 1 : -1;
  return round(approach_side_);
}

Eigen::Vector2d ImmunePlusDog::out_of_pen(const Observation& obs, const Eigen::Vector2d& p) const {
  // The way round a sheep beside a zone wider than that way's radius (scaled cells: 0.6 m
  // against approach_radius_m 0.35 m) ran through the penned flock; its points are kept out
  // of the keep-out circle.
  const double Rk = obs.arena.safety_zone.radius_m + params_.pen_keep_out_m;
  const Eigen::Vector2d& C = centre_of(obs.arena.safety_zone);
  const Eigen::Vector2d d = p - C;
  if (params_.pen_keep_out_m <= 0.0 || d.norm() >= Rk || penned_sheep(obs).empty()) return p;
  const Eigen::Vector2d u =
      d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
  return clamped(obs.arena.bounds, C + 1.05 * Rk * u, params_.wall_clearance_m);
}

Eigen::Vector2d ImmunePlusDog::pen_detour(const Observation& obs, const Eigen::Vector2d& goal) {
  // A dog whose straight way to its goal crosses the pen (the zone and pen_clearance_m round
  // it) while sheep are penned goes round it by the tangent on the goal's side: running
  // through the zone scared penned sheep out again (most exits from the zone at 3/5).
  if (params_.pen_clearance_m <= 0.0 || penned_sheep(obs).empty()) {
    pen_side_ = 0;
    return goal;
  }
  const double Rp = obs.arena.safety_zone.radius_m + params_.pen_clearance_m;
  const Eigen::Vector2d& C = centre_of(obs.arena.safety_zone);
  const Eigen::Vector2d to_dog = obs.position_m - C, to_goal = goal - C;
  const double dog_m = to_dog.norm();
  const double dog_rad = std::atan2(to_dog.y(), to_dog.x());
  const double cross = to_dog.x() * to_goal.y() - to_dog.y() * to_goal.x();
  const double m = params_.wall_clearance_m;
  const auto inside_walls = [&](const Eigen::Vector2d& p) {
    return obs.arena.bounds.contains(p.x(), p.y(), m);
  };
  const double way_m = segment_distance(obs.position_m, goal, C);
  if (dog_m > Rp && to_goal.norm() > Rp && way_m < Rp) {
    pen_side_ = 0;
    const int side = cross >= 0 ? 1 : -1;
    const Eigen::Vector2d first = tangent_point(C, Rp, dog_rad, dog_m, side);
    if (inside_walls(first)) return first;
    const Eigen::Vector2d other = tangent_point(C, Rp, dog_rad, dog_m, -side);
    return inside_walls(other) ? other : clamped(obs.arena.bounds, first, m);
  }
  // The zone itself and pen_keep_out_m round it, for every dog and every goal outside it (a
  // dog bringing a sheep over the edge has its goal behind that sheep, outside, and its way
  // there does not cross). Far off, the tangent; near it or inside, a point pen_step_rad
  // further round, so the dog walks round the edge instead of standing at a tangent point
  // beside itself.
  // A dog already inside the circle whose way leads out (nowhere nearer the centre than the
  // dog) takes it: detoured, it stood at the zone's edge turning from one side to the other
  // (scaled 6/50 seed 15, 27 s).
  const double Rk = obs.arena.safety_zone.radius_m + params_.pen_keep_out_m;
  if (params_.pen_keep_out_m <= 0.0 || to_goal.norm() <= Rk || way_m >= Rk ||
      way_m >= dog_m - 0.005) {
    pen_side_ = 0;
    return goal;
  }
  int side = cross >= 0 ? 1 : -1;
  // A goal nearly opposite the dog is as near both ways round: the side kept from last tick
  // holds there (afresh each tick it flipped with every step, as round a failed robot).
  if (pen_side_ != 0 && side != pen_side_ &&
      off_behind_rad(to_dog, to_goal) < params_.detour_hysteresis_rad) {
    side = pen_side_;
  }
  const auto round = [&](int s) -> Eigen::Vector2d {
    if (dog_m > 1.3 * Rk) return tangent_point(C, Rk, dog_rad, dog_m, s);
    const double a = dog_rad + s * params_.pen_step_rad;
    return C + std::max(dog_m, 1.05 * Rk) * Eigen::Vector2d(std::cos(a), std::sin(a));
  };
  Eigen::Vector2d way = round(side);
  if (!inside_walls(way) && inside_walls(round(-side))) {
    side = -side;
    way = round(side);
  }
  pen_side_ = side;
  return inside_walls(way) ? way : clamped(obs.arena.bounds, way, m);
}

Eigen::Vector2d ImmunePlusDog::obstacle_detour(const Observation& obs,
                                               const Eigen::Vector2d& goal) const {
  // The dog's centre keeps wall_clearance_m from a body as from a wall. Of the discs whose
  // clearance the straight way to the goal crosses, the nearest to the dog is gone round by
  // the tangent on the goal's side; a dog heading straight at a goal beyond a failed peer
  // stood where the peer's repulsion balanced the goal's attraction (dog_failure, issue 27).
  std::vector<herding_geometry::Circle> discs;
  for (const auto& o : obs.arena.obstacles) discs.push_back(o.circle);
  discs.insert(discs.end(), obs.failed_robots.begin(), obs.failed_robots.end());
  const Eigen::Vector2d& X = obs.position_m;
  double nearest_m = 1e300;
  Eigen::Vector2d way = goal;
  int side = 0;
  Eigen::Vector2d disc = Eigen::Vector2d::Constant(1e300);
  for (const auto& c : discs) {
    const Eigen::Vector2d C(c.x_m, c.y_m);
    const double R = c.radius_m + params_.wall_clearance_m;
    const Eigen::Vector2d to_dog = X - C, to_goal = goal - C;
    const double dog_m = to_dog.norm();
    if (dog_m <= R || to_goal.norm() <= R || segment_distance(X, goal, C) >= R) continue;
    if (dog_m >= nearest_m) continue;
    nearest_m = dog_m;
    const double cross = to_dog.x() * to_goal.y() - to_dog.y() * to_goal.x();
    side = cross >= 0 ? 1 : -1;
    disc = C;
    // The side kept from the last tick yields only to one clearly shorter (chosen afresh each
    // tick, the side flipped and the dog stood turning beside a failed peer: dog_failure,
    // issue 27).
    if (detour_side_ != 0 && side != detour_side_ && (C - detour_disc_m_).norm() < 0.02 &&
        off_behind_rad(to_dog, to_goal) < params_.detour_hysteresis_rad) {
      side = detour_side_;
    }
    way = clamped(obs.arena.bounds,
                  tangent_point(C, R, std::atan2(to_dog.y(), to_dog.x()), dog_m, side),
                  params_.wall_clearance_m);
  }
  detour_side_ = side;
  detour_disc_m_ = disc;
  return way;
}

Eigen::Vector2d ImmunePlusDog::wall_guard(const Observation& obs, const Eigen::Vector2d& v) const {
  // Nearer a wall than wall_escape_m a 7.5 cm square robot cannot turn on the spot (its
  // corners reach 5.3 cm out), and one flush with the wall cannot turn at all: facing the wall
  // it backs straight out, beside it it drives on along the wall arcing away from it, facing
  // away it goes where it was going but not into the wall.
  Eigen::Vector2d n = inward_normals(obs.arena.bounds, obs.position_m, params_.wall_escape_m);
  if (v.norm() < 1e-9 || n.norm() < 1e-9) return v;
  n.normalize();
  const Eigen::Vector2d h(std::cos(obs.yaw_rad), std::sin(obs.yaw_rad));
  const double speed = 0.5 * params_.max_speed_mps;
  const double facing = h.dot(n);  // -1: facing the wall, +1: facing away
  if (facing < -0.3) return speed * n;
  if (facing > 0.3) return v.dot(n) >= 0 ? v : Eigen::Vector2d(v - v.dot(n) * n);
  Eigen::Vector2d along = h - facing * n;
  along.normalize();
  if (v.dot(along) < 0) along = -along;
  return speed * (along + 0.6 * n).normalized();
}

Eigen::Vector2d ImmunePlusDog::drive(const Observation& obs, const SheepGroup& group,
                                     std::uint32_t target) {
  // Section 4.2's field with the sheep as the goal's anchor: F_at towards the driving point,
  // F_rep from the other dogs (rho_0) and, only at contact range (contact_rho_0_m), from the
  // group's own sheep, so once behind its sheep the dog comes straight in (approach_waypoint
  // takes it round first when it is not).
  // Walls do not repel (the driving point is kept inside them): their repulsion balanced the
  // attraction of a point near a wall. Sheep of other groups repel as discs reaching out to
  // scare_radius_m, so a passing dog does not set them off.
  const Eigen::Vector2d& X = obs.position_m;
  const Eigen::Vector2d& sheep_m = find_sheep(obs, target)->position_m;
  Eigen::Vector2d drive_at = driving_point(obs, sheep_m);
  const auto failed = failed_responses_.find(target);
  if (params_.mutate_failed_responses && failed != failed_responses_.end() && failed->second > 0 &&
      inward_normals(obs.arena.bounds, sheep_m, params_.sheep_wall_slide_m).norm() > 0) {
    const double turns[4] = {0.0, M_PI_2, -M_PI_2, M_PI};
    const double a = turns[failed->second % 4];
    const Eigen::Vector2d off = drive_at - sheep_m;
    const Eigen::Vector2d turned =
        sheep_m + Eigen::Vector2d(std::cos(a) * off.x() - std::sin(a) * off.y(),
                                  std::sin(a) * off.x() + std::cos(a) * off.y());
    if (obs.arena.bounds.contains(turned.x(), turned.y(), params_.wall_clearance_m)) {
      drive_at = turned;
    }
  }
  Eigen::Vector2d way = approach_waypoint(obs, sheep_m, drive_at);
  if (way != drive_at) way = out_of_pen(obs, way);
  const Eigen::Vector2d goal = obstacle_detour(obs, pen_detour(obs, way));
  Eigen::Vector2d F = params_.drive_gain_per_s * field_.attractive_force(X, goal);
  for (const auto& dog : obs.dogs) F += field_.repulsive_force_point(X, dog.position_m);
  // Obstacles (a failed robot among them) repel as the paper's field has them do: a dog that
  // ignored a failed peer drove into its body and stood there, its sheep left waiting.
  for (const auto& o : obs.arena.obstacles) F += field_.repulsive_force_circle(X, o.circle);
  for (const auto& c : obs.failed_robots) F += field_.repulsive_force_circle(X, c);
  std::vector<bool> in_group(obs.sheep.size(), false);
  for (std::size_t i : group.members) {
    in_group[i] = true;
    F += contact_field_.repulsive_force_point(X, obs.sheep[i].position_m);
  }
  const double disc_m = std::max(0.0, params_.scare_radius_m - params_.field.rho_0_m);
  for (std::size_t i = 0; i < obs.sheep.size(); ++i) {
    const Eigen::Vector2d& seen_m = obs.sheep[i].position_m;
    if (in_group[i] || obs.arena.safety_zone.contains(seen_m.x(), seen_m.y())) continue;
    F += field_.repulsive_force_circle(X, {seen_m.x(), seen_m.y(), disc_m});
  }
  const double n = F.norm();
  if (n > params_.max_speed_mps) F *= params_.max_speed_mps / n;
  return wall_guard(obs, F);
}

Eigen::Vector2d ImmunePlusDog::wait_clear(const Observation& obs) const {
  // A dog no antigen admits stays out of every sheep's flight range and otherwise stands.
  Eigen::Vector2d away = Eigen::Vector2d::Zero();
  for (const auto& s : obs.sheep) {
    const Eigen::Vector2d d = obs.position_m - s.position_m;
    const bool skip_penned = obs.arena.safety_zone.contains(s.position_m.x(), s.position_m.y()) &&
                             !params_.wait_clear_of_pen;
    if (skip_penned || d.norm() >= params_.scare_radius_m) continue;
    away += d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
  }
  if (away.norm() < 1e-9) return Eigen::Vector2d::Zero();
  return wall_guard(obs, params_.max_speed_mps * away.normalized());
}

Decision ImmunePlusDog::decide(const Observation& obs, const std::vector<PeerSignal>& peers) {
  // The penned sheep once for the whole tick (aim_point is asked once per antigen), forgotten
  // when decide returns: another observation may later stand at the same address.
  struct PenScope {
    const Observation*& filled_for;
    ~PenScope() { filled_for = nullptr; }
  } pen_scope{filled_for_};
  penned_sheep(obs);
  filled_for_ = &obs;
  const bool remembers = params_.response_memory.enabled;
  if (remembers) response_memory_.observe(obs);
  collect_fresh_peers(obs, peers);
  Antibodies& ab = ab_;
  affinities(obs, &ab);
  Decision d;
  d.target_m = obs.position_m;
  d.has_target = true;
  d.has_velocity = true;
  d.level = SignalLevel::kAllocation;
  PeerSignal alloc;
  alloc.sender = obs.self_id;
  alloc.tick = obs.tick;
  alloc.level = SignalLevel::kAllocation;
  alloc.antibody_ids = ab.ids;
  alloc.affinities = ab.g;
  if (ab.ids.empty()) {
    if (remembers) response_memory_.leave();
    last_g_.clear();
    last_target_ = kNoSheep;
    d.signals.push_back(std::move(alloc));
    return d;
  }
  if (remembers) recall_responses(obs, &ab);
  concentrations(obs, &ab);
  last_g_.clear();
  // The ids are the groups' rear sheep: unique, and in id order as the groups are.
  for (std::size_t i = 0; i < ab.ids.size(); ++i) last_g_.emplace_back(ab.ids[i], ab.g[i]);
  std::sort(last_g_.begin(), last_g_.end());
  alloc.concentrations = ab.A;
  const int best = ImmuneNetwork::select(ab.A);
  const std::size_t b = static_cast<std::size_t>(best);
  const std::int32_t chosen = ab.ids[b];
  if (!ab.memory_K.empty()) note_memory_decision(ab, best);
  if (!admits(ab.groups[b], ab.coupled[b]) || (ab.exhausted[b] && peer_waiting(ab.ids[b]))) {
    // Every antigen already has its dogs, or the best one left is the antigen this dog's
    // response failed on (the only one it sees, or all are) and a peer waits: wait outside
    // the flock, choosing none, so no peer counts this dog among those driving a group.
    // Holding an exhausted antigen kept every other dog suppressed while nothing moved: a
    // deadlock, not herding. A dog alone keeps it (standing aside would only idle).
    if (remembers) response_memory_.leave();
    last_target_ = kNoSheep;
    progress_target_ = kNoSheep;  // back on it, the dog gets a full stall window again
    d.velocity_mps = wait_clear(obs);
    d.target_m = obs.position_m + d.velocity_mps * params_.lookahead_s;
    alloc.target_sheep_id = kNoSheep;
    d.signals.push_back(std::move(alloc));
    return d;
  }
  alloc.chosen_antibody = chosen;
  d.chosen_antibody = chosen;
  const std::uint32_t target = slice_target(obs, ab.groups[b], chosen);
  if (remembers) {
    track_remembered_progress(obs, ab.groups[b], target);
  } else {
    track_progress(obs, target);
  }
  if (target != last_target_) approach_side_ = 0;
  last_target_ = target;
  alloc.target_sheep_id = target;
  d.target_sheep_id = target;
  d.velocity_mps = drive(obs, ab.groups[b], target);
  d.target_m = obs.position_m + d.velocity_mps * params_.lookahead_s;
  d.signals.push_back(std::move(alloc));
  return d;
}

}  // namespace immune_core
