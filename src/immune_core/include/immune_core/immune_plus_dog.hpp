// "immune_plus": the immune agent of Section 3 with the changes the failure analysis of
// docs/immune_model.md section 11 asks for. It still decides by the idiotypic network of
// eqs. 1-2 at the allocation level (Section 4.3, first step), then drives by the potential
// field (Section 4.2):
//
// * antigens are groups of sheep (single linkage at group_link_m), not single sheep; a group's
//   antibody id is its rear member (the one furthest from the zone), which is also driven;
// * affinity g_c = F_max - |F_at| with F_at the attractive force towards the group's driving
//   point: the composite force's balance points (a dog stalled between repulsions) no longer
//   look like the best placed dog;
// * suppression couples only to peers that chose the same antigen and are better placed
//   (m_ij = m_same_target for them, 0 otherwise), N of eq. 1 is the number of such peers, so it
//   does not fade with the number of sheep; a group of k sheep admits ceil(k / sheep_per_dog)
//   dogs before it suppresses more;
// * K_i (natural death) is switch_cost for every antibody but the one expressed last tick, so
//   near-ties do not flip the choice every tick; an antigen on which the dog made no progress
//   for stall_window_s, or on which dog and driven sheep both stood still for standstill_s
//   (a response that failed: a jammed sheep, a force balance), gets K_i += F_max for
//   exhaustion_s (its antibody dies off); a dog whose chosen antibody is so dying while a
//   peer waits releases the antigen (expresses none, waits clear of the sheep) instead of
//   holding it and keeping that peer suppressed: the peer is free to take it (the stalls of
//   issue 27); a dog alone keeps it; the no-progress clock runs only while the dog is within
//   engage_radius_m of its sheep (the way there is not a failure);
// * a sheep is aimed at the zone centre unless sheep already in the zone block the way, then at
//   the nearest free point inside the zone;
// * dogs sharing a group split it laterally, each driving the rear member of its slice;
// * the dog keeps out of the flight range of sheep it is not driving (scare_radius_m), so
//   passing dogs do not push other sheep into walls, and a dog suppressed everywhere waits
//   outside every sheep's flight range;
// * a dog that is not behind its sheep (seen from the sheep, more than approach_angle_rad
//   from the driving point) goes round it at approach_radius_m instead of through its flight
//   range: coming in from the front drove the sheep away from the zone, often into a wall
//   (the physics failures of docs/results.md);
// * the dog's own body: its goals keep its centre wall_clearance_m inside the walls (a 7.5 cm
//   square robot nearer than its half-diagonal cannot turn); nearer than wall_escape_m a dog
//   facing the wall backs away from it, one beside it drives on arcing away from it;
// * near a wall the driving point is where the sheep's flight, sliding along the wall as
//   PaperSheep's does, points best at the zone (not the ideal point clamped to the walls);
// * penned sheep flee a dog like any other: a dog whose way crosses the zone goes round it
//   (pen_clearance_m outside its edge), and a waiting dog keeps out of their flight range;
// * a dog whose way crosses an obstacle or a failed robot goes round it by the tangent.
//
// With response_memory on, it keeps how its responses ended, by situation, and shifts K_i of
// antibodies it has not taken up yet by that evidence from earlier episodes (ResponseMemory,
// docs/immune_model.md section 11.6); off, or empty, nothing changes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "immune_core/immune_network.hpp"
#include "immune_core/parameters.hpp"
#include "immune_core/potential_field.hpp"
#include "immune_core/response_memory.hpp"
#include "immune_core/strategy.hpp"
#include "immune_core/zone_entries.hpp"

namespace immune_core {

struct ImmunePlusParams {
  ImmuneNetworkParams network;  ///< alpha, beta, K (static eq. 1 only)
  PotentialFieldParams field;
  double m_same_target = -1.0;  ///< m_ij towards a better placed peer on the same antigen
  double max_speed_mps = 0.5;
  double lookahead_s = 0.1;
  int peer_timeout_ticks = 25;
  /// Sheep this near each other (transitively) are one antigen. 0.2 cut a packed flock into
  /// many small groups whose rear members changed every second (MiroSot 6/50, 50 paired seeds:
  /// a median 54 % in at the limit at 0.2, 70 % at 0.3, 81 % at 0.4; docs/immune_model.md
  /// 11.10 and 11.12).
  double group_link_m = 0.4;
  int sheep_per_dog = 4;
  double switch_cost = 0.5;
  double scare_radius_m = 0.4;
  double stall_window_s = 4.0;
  double stall_progress_m = 0.03;
  /// stall_window_s counts only while the dog is this near its driven sheep (on its way there
  /// it has not failed yet); the sheep's flight range, 0.35 m, and a margin.
  double engage_radius_m = 0.4;
  /// A dog outside engage_radius_m that comes no nearer its driven sheep (by stall_progress_m)
  /// for this long has failed on its way there: the antigen is exhausted as after
  /// stall_window_s (0: off). Twice stall_window_s: a dog on its way round the zone may keep
  /// its distance for a few seconds (at 4 s, 3 of 96 near-wall gen 3/5 seeds were lost).
  double reach_window_s = 8.0;
  double exhaustion_s = 3.0;
  /// Dog and driven sheep both within standstill_m of where they stood standstill_s ago: the
  /// response failed (its antigen is exhausted as after stall_window_s without progress).
  double standstill_s = 1.5;
  double standstill_m = 0.02;
  double drive_gain_per_s = 5.0;     ///< F_at is scaled by this into a velocity
  double contact_rho_0_m = 0.1;      ///< cut-off of the own group's sheep's repulsion
  double wall_clearance_m = 0.065;   ///< the driving point stays this far inside the walls
  double aim_clearance_m = 0.08;     ///< a sheep's way into the zone passes penned ones this far
  double approach_radius_m = 0.35;   ///< radius of the way round a sheep (0: straight in)
  double approach_angle_rad = 1.3;   ///< within this of the driving point the dog comes in
  double approach_step_rad = 1.047;  ///< how far round the sheep the next waypoint lies
  double wall_escape_m = 0.04;       ///< nearer a wall than this the dog first gets off it
  double sheep_wall_slide_m = 0.1;   ///< the dog's model: nearer a wall a sheep slides along it
  /// A sheep at a wall beside the zone, where the zone's edge is nearer that wall than this, is
  /// first sent along the wall to where the gap is this wide (no dog fits between it and the
  /// wall to push it in where it stands); 0: never.
  double gap_open_m = 0.2;
  double pen_clearance_m = 0.15;  ///< a dog passing the zone keeps this far outside it (0: off)
  /// A dog whose straight way to a goal outside the zone crosses the zone and this margin round
  /// it goes round instead, wherever it starts, and its way round a sheep keeps out of it
  /// (pen_clearance_m covers only dogs and goals outside the wider pen; 0: off). A dog running
  /// through the zone to a sheep on its far edge scared the penned flock out, and the sheep it
  /// scared drew more dogs through (docs/immune_model.md 11.8).
  double pen_keep_out_m = 0.05;
  double pen_step_rad = 0.5;  ///< how far round the zone the next waypoint lies near it
  /// A dog going round an obstacle or failed robot keeps the side it took unless the other is
  /// shorter by more than this (the goal's angle off straight behind the disc; 0: each tick
  /// afresh, which flipped the side of a goal behind the disc, and the dog stood turning).
  double detour_hysteresis_rad = 0.6;
  /// A response that failed on a sheep at a wall (its antigen exhausted) is answered by a
  /// mutated antibody: the driving point turned round the sheep by 90, -90, then 180 degrees
  /// for each further failure, until the sheep comes nearer the zone (affinity maturation).
  bool mutate_failed_responses = true;
  bool wait_clear_of_pen = true;         ///< a waiting dog keeps out of penned sheep's range too
  ResponseMemoryParams response_memory;  ///< off by default: no memory base

  static ParameterBinder binder(ImmunePlusParams* p, const std::string& owner);
  /// Defaults overridden by `params`; throws ParameterError naming an unknown or bad key.
  static ImmunePlusParams from_parameters(const Parameters& params,
                                          const std::string& owner = "immune_plus");
};

/// One antigen: a group of sheep outside the zone.
struct SheepGroup {
  std::vector<std::size_t> members;  ///< indices into Observation::sheep
  std::uint32_t rear_id = 0;         ///< antibody id: the member furthest from the zone centre
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
};

/// Groups of the sheep outside the zone: single linkage at `link_m`, ordered by rear id.
std::vector<SheepGroup> group_sheep(const Observation& obs, double link_m);

/// The work space of group_sheep, kept from tick to tick so that grouping allocates nothing.
struct SheepGrouping {
  std::vector<std::size_t> outside, parent, group_of_root;
  std::vector<Eigen::Vector2d> position_m;           ///< of each outside sheep
  std::vector<std::pair<double, std::size_t>> by_x;  ///< (x, outside index), sorted
};

/// group_sheep into *groups, reusing its members' storage and *work.
void group_sheep(const Observation& obs, double link_m, SheepGrouping* work,
                 std::vector<SheepGroup>* groups);

class ImmunePlusDog : public DogStrategy {
 public:
  explicit ImmunePlusDog(const ImmunePlusParams& params = {});

  Decision decide(const Observation& observation, const std::vector<PeerSignal>& peers) override;
  void reset() override;
  std::string name() const override { return "immune_plus"; }
  const ImmunePlusParams& params() const { return params_; }
  /// The response memory when response_memory is on, else nullptr.
  MemoryBase* memory_base() override {
    return params_.response_memory.enabled ? &response_memory_ : nullptr;
  }
  ResponseMemory& response_memory() { return response_memory_; }

  /// Where the dog stands to drive the sheep at `sheep_m` towards its aim point in the zone.
  Eigen::Vector2d driving_point(const Observation& obs, const Eigen::Vector2d& sheep_m) const;
  /// Affinity of the antigen whose driven sheep is at `sheep_m` for a dog at X.
  double group_affinity(const Observation& obs, const Eigen::Vector2d& X,
                        const Eigen::Vector2d& sheep_m) const;

 private:
  struct Antibodies {
    std::vector<SheepGroup> groups;
    std::vector<std::int32_t> ids;
    std::vector<double> g, A;
    std::vector<int> coupled;      ///< better placed peers that chose the antigen
    std::vector<bool> exhausted;   ///< this dog's antibody to the antigen is dying off
    std::vector<double> memory_K;  ///< the response memory's shift of K_i (empty: none)
  };
  void collect_fresh_peers(const Observation& obs, const std::vector<PeerSignal>& peers);
  void affinities(const Observation& obs, Antibodies* ab) const;
  /// Eq. 2 with the better-placed-peer coupling, then eq. 1; fills ab->A and ab->coupled.
  void concentrations(const Observation& obs, Antibodies* ab) const;
  /// The response memory's shifts of K_i for the antigens not expressed last tick.
  void recall_responses(const Observation& obs, Antibodies* ab);
  /// Counts whether the memory's shifts changed this tick's choice `best`.
  void note_memory_decision(const Antibodies& ab, int best);
  /// track_progress with the response memory told of a new response and of its exhaustion.
  void track_remembered_progress(const Observation& obs, const SheepGroup& group,
                                 std::uint32_t target);
  /// The sheep this dog drives in `group`: the rear member of its lateral slice.
  std::uint32_t slice_target(const Observation& obs, const SheepGroup& group,
                             std::int32_t group_id) const;
  void track_progress(const Observation& obs, std::uint32_t target);
  Eigen::Vector2d aim_point(const Observation& obs, const Eigen::Vector2d& sheep_m) const;
  /// Where along the wall a sheep in a narrow gap beside the zone leaves it, if it is in one.
  std::optional<Eigen::Vector2d> gap_exit(const Observation& obs,
                                          const Eigen::Vector2d& sheep_m) const;
  const std::vector<Eigen::Vector2d>& penned_sheep(const Observation& obs) const;
  /// Where to head for `goal` behind the sheep at `sheep_m`: the goal itself when the dog is
  /// behind enough, else a point on the way round the sheep (the side chosen is kept).
  Eigen::Vector2d approach_waypoint(const Observation& obs, const Eigen::Vector2d& sheep_m,
                                    const Eigen::Vector2d& goal);
  /// `p` moved radially out of the zone and pen_keep_out_m round it while sheep are penned.
  Eigen::Vector2d out_of_pen(const Observation& obs, const Eigen::Vector2d& p) const;
  /// `goal`, or a tangent point round the pen when the straight way to it crosses the pen, or
  /// a point round the zone's keep-out circle when the way crosses that (pen_keep_out_m).
  Eigen::Vector2d pen_detour(const Observation& obs, const Eigen::Vector2d& goal);
  /// `goal`, or a tangent point round the nearest obstacle or failed robot whose clearance
  /// (wall_clearance_m) the straight way to it crosses.
  Eigen::Vector2d obstacle_detour(const Observation& obs, const Eigen::Vector2d& goal) const;
  /// The velocity `v` made drivable for the dog's square body within wall_escape_m of a wall.
  Eigen::Vector2d wall_guard(const Observation& obs, const Eigen::Vector2d& v) const;
  Eigen::Vector2d drive(const Observation& obs, const SheepGroup& group, std::uint32_t target);
  Eigen::Vector2d wait_clear(const Observation& obs) const;
  bool admits(const SheepGroup& group, int dogs) const;
  /// Whether a fresh peer sees the antigen `id` and chose none (it waits, maybe for this dog).
  bool peer_waiting(std::int32_t id) const;

  ImmunePlusParams params_;
  PotentialField field_;
  PotentialField contact_field_;  ///< field_ with rho_0 = contact_rho_0_m
  ImmuneNetwork network_;
  std::vector<const PeerSignal*> fresh_;
  /// Own affinities of the last tick, by antigen, in id order (a map's lookups were most of
  /// concentrations()).
  std::vector<std::pair<std::int32_t, double>> last_g_;
  std::uint32_t last_target_ = kNoSheep;
  std::uint32_t progress_target_ = kNoSheep;
  double progress_distance_m_ = 0.0;
  double progress_time_s_ = 0.0;
  double reach_best_m_ = 0.0;  ///< nearest the dog came to its sheep since reach_time_s_
  double reach_time_s_ = 0.0;
  double still_since_s_ = 0.0;  ///< since when dog and target stood where they are (standstill_m)
  Eigen::Vector2d still_dog_m_ = Eigen::Vector2d::Zero(), still_sheep_m_ = Eigen::Vector2d::Zero();
  std::map<std::uint32_t, double> exhausted_until_s_;
  std::map<std::uint32_t, int> failed_responses_;
  int approach_side_ = 0;  ///< +1 counter-clockwise, -1 clockwise round the sheep, 0 none yet
  /// The disc obstacle_detour went round last tick and on which side (+1 counter-clockwise).
  mutable Eigen::Vector2d detour_disc_m_ = Eigen::Vector2d::Constant(1e300);
  mutable int detour_side_ = 0;
  int pen_side_ = 0;  ///< the side pen_detour went round the zone last tick (0: straight)
  ResponseMemory response_memory_;
  // The penned sheep and the ways into the zone, for decide()'s observation while decide runs
  // (filled_for_) or for the one asked about. Mutable because they change no answer, only how
  // soon it is found.
  mutable ZoneEntries zone_entries_;
  // Scratch of decide(), kept so that a tick reuses their storage: the antibodies (groups and
  // their members among them) and group_sheep's work space.
  Antibodies ab_;
  mutable SheepGrouping grouping_;
  mutable const Observation* filled_for_ = nullptr;
};

}  // namespace immune_core
