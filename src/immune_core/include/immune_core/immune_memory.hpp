// The immunological memory base of Fig. 3: quantised antigen patterns with the antibody that
// worked for them. A hit is the secondary response: the antibody comes back at once and the
// network computation is skipped.
//
// Strength: a stored entry starts at initial_strength, gains reinforce_step (up to
// max_strength) when its antibody brought the target sheep nearer the zone, loses weaken_step
// when it did not, and is evicted at strength <= 0.
// Eviction when full: the entry with the lowest strength goes; among equals the least recently
// used (oldest last_used_tick); among those the smallest key (so it is deterministic).
// File format (text, one entry per line after the header line "immune_memory 1"):
//   level target antibody strength last_used_tick n p_1 ... p_n
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "immune_core/memory_base.hpp"

namespace immune_core {

struct MemoryKey {
  std::uint8_t level = 0;             ///< SignalLevel as a number
  std::uint32_t target = 0;           ///< target sheep for the motion level, 0 otherwise
  std::vector<std::int32_t> pattern;  ///< Antigen::quantise()
  bool operator==(const MemoryKey& o) const {
    return level == o.level && target == o.target && pattern == o.pattern;
  }
  bool operator<(const MemoryKey& o) const;
};

struct MemoryKeyHash {
  std::size_t operator()(const MemoryKey& k) const;
};

struct MemoryEntry {
  std::int32_t antibody = -1;
  double strength = 0.0;
  std::uint64_t last_used_tick = 0;
};

struct MemoryParams {
  int capacity = 256;
  double initial_strength = 1.0;
  double reinforce_step = 1.0;
  double weaken_step = 1.0;
  double max_strength = 5.0;
};

class ImmuneMemory : public MemoryBase {
 public:
  explicit ImmuneMemory(const MemoryParams& params = {});

  /// The antibody stored for `key`, marking it used at `tick`; nullopt on a miss.
  std::optional<std::int32_t> recall(const MemoryKey& key, std::uint64_t tick);
  /// Stores (or overwrites) `key` -> antibody at initial strength, evicting if full.
  void store(const MemoryKey& key, std::int32_t antibody, std::uint64_t tick);
  /// Reinforce / weaken the entry if it still holds `antibody`. Returns false if absent.
  bool reinforce(const MemoryKey& key, std::int32_t antibody);
  bool weaken(const MemoryKey& key, std::int32_t antibody);

  const MemoryEntry* find(const MemoryKey& key) const;
  std::size_t size() const override { return entries_.size(); }
  /// recall() calls and hits since construction or reset_counters() (the hit rate a
  /// researcher reads in summary.json); load() keeps them.
  std::uint64_t lookups() const override { return lookups_; }
  std::uint64_t hits() const override { return hits_; }
  void reset_counters() { lookups_ = hits_ = 0; }
  int capacity() const { return params_.capacity; }
  void clear() { entries_.clear(); }

  /// Throws std::runtime_error naming the file (and line, for load) on failure. load()
  /// replaces the content; entries beyond capacity are evicted by the policy above.
  void save(const std::string& path) const override;
  void load(const std::string& path) override;

 private:
  void evict_one();
  MemoryParams params_;
  std::unordered_map<MemoryKey, MemoryEntry, MemoryKeyHash> entries_;
  std::uint64_t lookups_ = 0, hits_ = 0;
};

}  // namespace immune_core
