#include "immune_core/zone_entries.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <utility>

namespace immune_core {

const std::array<Eigen::Vector2d, kAimRing>& ring_directions() {
  static const std::array<Eigen::Vector2d, kAimRing> unit = [] {
    std::array<Eigen::Vector2d, kAimRing> u;
    for (int k = 0; k < kAimRing; ++k) {
      const double a = 2.0 * M_PI * k / kAimRing;
      u[k] = Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    return u;
  }();
  return unit;
}

double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = b - a;
  const double L2 = d.squaredNorm();
  const double t = L2 > 1e-12 ? std::clamp((p - a).dot(d) / L2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

namespace {
// Ways of sheep positions not asked for this many ticks are dropped (a moving sheep is a new
// position every tick).
constexpr std::uint64_t kForgetAfterTicks = 2;
// How often the forgotten ways are swept out: kept longer, a moving flock's ways outgrew the
// caches (hundreds of positions of about 1 kB per dog).
constexpr std::uint64_t kSweepTicks = 4;

std::size_t position_hash(std::uint64_t x, std::uint64_t y) {
  // splitmix64's finaliser over both coordinates: a cheap, well-spread hash for a mask.
  std::uint64_t h = x * 0x9E3779B97F4A7C15ull ^ (y + 0x632BE59BD9B4E019ull + (x << 6) + (x >> 2));
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  return static_cast<std::size_t>(h);
}
}  // namespace

void ZoneEntries::clear() {
  pool_.clear();
  spare_.clear();
  index_.clear();
  for (auto& s : stage_ways_) s = StageWays{};
}

void ZoneEntries::reindex(bool forget) {
  std::size_t capacity = 16;
  if (forget) {
    for (std::size_t i = 0; i < pool_.size(); ++i) {
      SheepWays& w = pool_[i];
      if (w.used && w.generation + kForgetAfterTicks < generation_) {
        w.used = false;
        spare_.push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  while (capacity < 2 * (remembered() + 1)) capacity *= 2;
  index_.assign(capacity, IndexEntry{});
  const std::size_t mask = capacity - 1;
  for (std::size_t i = 0; i < pool_.size(); ++i) {
    if (!pool_[i].used) continue;
    std::size_t h = position_hash(pool_[i].key.x, pool_[i].key.y) & mask;
    while (index_[h].slot != 0) h = (h + 1) & mask;
    index_[h] = {pool_[i].key, static_cast<std::uint32_t>(i + 1)};
  }
}

void ZoneEntries::observe(const Observation& obs) {
  ++generation_;
  const auto& zone = obs.arena.safety_zone;
  order_.clear();
  for (std::size_t i = 0; i < obs.sheep.size(); ++i) {
    const Eigen::Vector2d& p = obs.sheep[i].position_m;
    if (zone.contains(p.x(), p.y())) order_.push_back(static_cast<int>(i));
  }
  const auto by_x = [&](int a, int b) {
    const Eigen::Vector2d &p = obs.sheep[static_cast<std::size_t>(a)].position_m,
                          &q = obs.sheep[static_cast<std::size_t>(b)].position_m;
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  };
  std::sort(order_.begin(), order_.end(), by_x);
  penned_.clear();
  penned_index_.clear();
  for (int i : order_) {
    penned_.push_back(obs.sheep[static_cast<std::size_t>(i)].position_m);
    penned_index_.push_back(i);
  }
  const Eigen::Vector2d centre = centre_of(zone);
  if (centre != centre_m_ || zone.radius_m != radius_m_) {
    centre_m_ = centre;
    radius_m_ = zone.radius_m;
    const auto& unit = ring_directions();
    const double r = radius_m_;
    for (int k = 0; k < kAimRing; ++k) {
      entries_[k] = centre_m_ + 0.6 * r * unit[k];
      stages_[k] = centre_m_ + (r + 2.0 * clear_m_) * unit[k];
    }
    clear();
  }
  if (generation_ % kSweepTicks == 0 && remembered() > 0) reindex(true);
}

int ZoneEntries::blocker(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  // Only the penned sheep in the box round the way are measured: a point outside it by more
  // than clear_m (and a margin far above rounding) is further than that from every point of
  // the way, so the answer is the same.
  const double reach_m = clear_m_ + 1e-9;
  const double x_min = std::min(from.x(), to.x()) - reach_m;
  const double x_max = std::max(from.x(), to.x()) + reach_m;
  const double y_min = std::min(from.y(), to.y()) - reach_m;
  const double y_max = std::max(from.y(), to.y()) + reach_m;
  // And those nearer than clear_m to the way's line: the line is never further from a point
  // than the segment is.
  const Eigen::Vector2d along = to - from;
  const double line_reach = reach_m * along.norm();  // |cross| = distance to the line x length
  const auto first = std::lower_bound(penned_.begin(), penned_.end(), x_min,
                                      [](const Eigen::Vector2d& p, double x) { return p.x() < x; });
  for (auto q = first; q != penned_.end() && q->x() <= x_max; ++q) {
    if (q->y() < y_min || q->y() > y_max) continue;
    const Eigen::Vector2d rel = *q - from;
    if (std::abs(along.x() * rel.y() - along.y() * rel.x()) > line_reach) continue;
    if (segment_distance(from, to, *q) < clear_m_)
      return penned_index_[static_cast<std::size_t>(q - penned_.begin())];
  }
  return -1;
}

bool ZoneEntries::blocked(const Observation& obs, Witness* w, const Eigen::Vector2d& from,
                          const Eigen::Vector2d& to) const {
  if (w->index >= 0 && static_cast<std::size_t>(w->index) < obs.sheep.size()) {
    const Eigen::Vector2d& p = obs.sheep[static_cast<std::size_t>(w->index)].position_m;
    // The witness still stands where it blocked the way (so it is still penned: the zone is
    // the same, else everything was forgotten): the way is still blocked.
    if (p == w->position_m) return true;
    // It moved (penned sheep jostle every tick), but it is still penned and still nearer than
    // clear_m to the way: blocked all the same. Only whether a way is blocked is ever asked,
    // not by which sheep, so the answer is the one a fresh measurement gives.
    if (obs.arena.safety_zone.contains(p.x(), p.y()) && segment_distance(from, to, p) < clear_m_) {
      w->position_m = p;
      return true;
    }
  }
  w->index = blocker(from, to);
  if (w->index < 0) return false;
  w->position_m = obs.sheep[static_cast<std::size_t>(w->index)].position_m;
  return true;
}

bool ZoneEntries::entry_free_from_stage(const Observation& obs, int k) {
  StageWays& s = stage_ways_[static_cast<std::size_t>(k)];
  if (s.generation == generation_) return s.state == 1;
  s.generation = generation_;
  const Eigen::Vector2d& stage = stages_[static_cast<std::size_t>(k)];
  if (s.state == 1) {
    // The entry free last time, measured again; if it is blocked now every entry is.
    Witness w;
    if (!blocked(obs, &w, stage, entries_[static_cast<std::size_t>(s.free_entry)])) return true;
  }
  s.state = 2;
  for (int j = 0; j < kAimRing; ++j) {
    if (!blocked(obs, &s.blocked[static_cast<std::size_t>(j)], stage,
                 entries_[static_cast<std::size_t>(j)])) {
      s.state = 1;
      s.free_entry = j;
      return true;
    }
  }
  return false;
}

ZoneEntries::SheepWays& ZoneEntries::ways_of(const Eigen::Vector2d& sheep_m) {
  PositionKey key;
  const double x = sheep_m.x(), y = sheep_m.y();
  std::memcpy(&key.x, &x, sizeof x);
  std::memcpy(&key.y, &y, sizeof y);
  if (index_.size() < 2 * (remembered() + 1)) reindex(false);
  const std::size_t mask = index_.size() - 1;
  std::size_t h = position_hash(key.x, key.y) & mask;
  for (; index_[h].slot != 0; h = (h + 1) & mask) {
    if (index_[h].key == key) {
      SheepWays& w = pool_[index_[h].slot - 1];
      w.generation = generation_;
      return w;
    }
  }
  std::uint32_t slot;
  if (!spare_.empty()) {
    slot = spare_.back();
    spare_.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(pool_.size());
    pool_.emplace_back();
  }
  index_[h] = {key, slot + 1};
  SheepWays& w = pool_[slot];
  w.key = key;
  w.used = true;
  w.generation = generation_;
  w.ordered = false;
  for (Witness& b : w.blocked) b.index = -1;
  return w;
}

void ZoneEntries::order_ways(SheepWays* w, const Eigen::Vector2d& sheep_m) const {
  // Nearest first, ties in ring order, as a stable order of (distance, index).
  std::array<std::pair<double, int>, kAimRing> nearest, stages;
  for (int k = 0; k < kAimRing; ++k) {
    nearest[k] = {(entries_[k] - sheep_m).norm(), k};
    stages[k] = {(stages_[k] - sheep_m).norm(), k};
  }
  std::sort(nearest.begin(), nearest.end());
  std::sort(stages.begin(), stages.end());
  for (int n = 0; n < kAimRing; ++n) {
    w->nearest_entries[n] = static_cast<std::uint8_t>(nearest[n].second);
    w->nearest_stages[n] = static_cast<std::uint8_t>(stages[n].second);
    w->stage_too_near[n] = stages[n].first <= 0.5 * clear_m_;
    w->entry_skipped[n] = !(nearest[n].first < 1e300);  // a non-finite position has no way in
  }
  w->ordered = true;
}

Eigen::Vector2d ZoneEntries::aim_point(const Observation& obs, const Eigen::Vector2d& sheep_m) {
  SheepWays& w = ways_of(sheep_m);
  if (!blocked(obs, &w.blocked[0], sheep_m, centre_m_)) return centre_m_;
  if (!w.ordered) order_ways(&w, sheep_m);
  // The first entry, nearest first, with a free way; if the sheep is wedged among penned ones
  // (no entry free from where it is), the nearest staging point from which an entry is free:
  // the sheep goes round the penned ones first.
  for (int n = 0; n < kAimRing; ++n) {
    if (w.entry_skipped[n]) continue;
    const Eigen::Vector2d& entry = entries_[w.nearest_entries[n]];
    if (!blocked(obs, &w.blocked[static_cast<std::size_t>(n) + 1], sheep_m, entry)) return entry;
  }
  for (int n = 0; n < kAimRing; ++n) {
    if (w.stage_too_near[n]) continue;
    if (entry_free_from_stage(obs, w.nearest_stages[n])) return stages_[w.nearest_stages[n]];
  }
  return centre_m_;
}

}  // namespace immune_core
