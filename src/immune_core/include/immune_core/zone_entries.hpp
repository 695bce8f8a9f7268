// Where in the zone immune_plus sends a sheep (docs/immune_model.md section 11.2): the centre,
// unless penned sheep stand on the way; then the nearest point of a ring inside the zone with
// a free way; if none, the nearest staging point just outside the zone from which an entry is
// free.
//
// Asked for every antigen of every tick, that was up to 25 ways measured against every penned
// sheep per antigen: at 10 dogs / 100 sheep about 9,000 ways a tick and a quarter of an
// episode's CPU, nearly all of them blocked. A blocked way stays blocked while the sheep that
// blocked it stands where it stood, so each way remembers its blocker (a witness) and only ways
// whose witness moved off the way or out of the zone, and the free way found last, are
// measured again. The answers are those of measuring every way afresh, bit for bit: a witness
// is re-read from the observation itself.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "immune_core/types.hpp"

namespace immune_core {

/// Points of the aim ring, counter-clockwise from +x.
constexpr int kAimRing = 24;

/// Unit vectors of the aim ring, counter-clockwise from +x.
const std::array<Eigen::Vector2d, kAimRing>& ring_directions();

/// Distance from p to the segment a-b (m).
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& p);

class ZoneEntries {
 public:
  /// clear_m: a sheep's way into the zone passes penned ones at least this far (aim_clearance_m).
  explicit ZoneEntries(double clear_m) : clear_m_(clear_m) {}

  /// Starts a tick: the sheep of obs inside its zone become the penned ones.
  void observe(const Observation& obs);

  /// The penned sheep of the last observe(), sorted by x (then y).
  const std::vector<Eigen::Vector2d>& penned() const { return penned_; }

  /// Where to send a sheep at sheep_m; obs is the one last given to observe().
  Eigen::Vector2d aim_point(const Observation& obs, const Eigen::Vector2d& sheep_m);

  /// Forgets every remembered way (the answers do not change, only how soon they are found).
  void clear();

  /// Sheep positions whose ways are remembered: those asked for in the last few ticks only.
  std::size_t remembered() const { return pool_.size() - spare_.size(); }

 private:
  /// A penned sheep that blocked a way: its index in obs.sheep and where it stood.
  struct Witness {
    int index = -1;
    Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  };
  struct PositionKey {
    std::uint64_t x = 0, y = 0;  ///< the bits of the position's doubles
    bool operator==(const PositionKey& o) const { return x == o.x && y == o.y; }
  };
  /// Per sheep position: the order of its entries and stages (filled when first needed: a
  /// sheep with a free way to the centre never needs them), and the blockers of its ways
  /// (0: to the centre; 1 + n: to its n-th nearest entry).
  struct SheepWays {
    PositionKey key;
    bool used = false;  ///< false: a spare slot
    std::uint64_t generation = 0;
    bool ordered = false;
    std::array<std::uint8_t, kAimRing> nearest_entries{}, nearest_stages{};
    std::array<bool, kAimRing> stage_too_near{}, entry_skipped{};
    std::array<Witness, kAimRing + 1> blocked;
  };
  /// Per staging point: whether an entry is free from it (state 1, free_entry) or none is
  /// (state 2, the blocker of each), or not known (0).
  struct StageWays {
    std::uint64_t generation = 0;
    int state = 0;
    int free_entry = -1;
    std::array<Witness, kAimRing> blocked;
  };

  /// Index into obs.sheep of a penned sheep nearer than clear_m to the way from-to, or -1.
  int blocker(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  /// Whether a way is still blocked by its witness, else measured again (its witness updated).
  bool blocked(const Observation& obs, Witness* w, const Eigen::Vector2d& from,
               const Eigen::Vector2d& to) const;
  bool entry_free_from_stage(const Observation& obs, int k);
  SheepWays& ways_of(const Eigen::Vector2d& sheep_m);
  void order_ways(SheepWays* w, const Eigen::Vector2d& sheep_m) const;
  /// Rebuilds index_ (capacity a power of two, at least twice the ways kept) from pool_,
  /// dropping the ways not asked for in kForgetAfterTicks ticks when `forget`.
  void reindex(bool forget);

  double clear_m_;
  std::vector<Eigen::Vector2d> penned_;
  std::vector<int> penned_index_;  ///< obs.sheep index of each of penned_
  std::vector<int> order_;
  Eigen::Vector2d centre_m_ = Eigen::Vector2d::Zero();
  double radius_m_ = -1.0;
  std::array<Eigen::Vector2d, kAimRing> entries_, stages_;
  std::array<StageWays, kAimRing> stage_ways_;
  // The ways of each sheep position asked for lately, in a pool whose slots are reused (a
  // moving sheep is a new position every tick), found through an open-addressed index of
  // position and pool slot + 1 (0: empty), probed without touching the pool. A node-based
  // hash map spent most of this on its division and on cache misses into its large nodes.
  struct IndexEntry {
    PositionKey key;
    std::uint32_t slot = 0;
  };
  std::vector<SheepWays> pool_;
  std::vector<std::uint32_t> spare_;  ///< pool slots free for reuse
  std::vector<IndexEntry> index_;
  std::uint64_t generation_ = 0;
};

}  // namespace immune_core
