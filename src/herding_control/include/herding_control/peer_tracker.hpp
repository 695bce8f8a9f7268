// The dog's view of its peers: their recent ImmuneSignals by tick, who is live, and whether
// every live peer's signal of a tick has arrived (the lockstep wait).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "immune_core/types.hpp"

namespace herding_control {

class PeerTracker {
 public:
  // `history_ticks`: signals older than the newest tick minus this are forgotten.
  explicit PeerTracker(std::uint32_t self_id, std::uint64_t history_ticks = 32)
      : self_id_(self_id), history_ticks_(history_ticks) {}

  // Records a signal. `delivered` false: it arrived (counts for the wait) but communication
  // loss withholds it from the strategy. Own signals are ignored. Returns true when the sender
  // was not live before (a peer joined).
  bool add(const immune_core::PeerSignal& signal, bool delivered);
  // The sender's writer is gone (liveliness lost, disposed, deleted): forget it at once, so no
  // wait and no decision ever depends on it again. Returns true if it was live.
  bool remove(std::uint32_t sender);

  std::vector<std::uint32_t> live_peers() const;
  bool is_live(std::uint32_t sender) const { return peers_.count(sender) != 0; }
  // Live peers from which no signal of `tick` or of a later tick has arrived.
  std::vector<std::uint32_t> missing(std::uint64_t tick) const;
  bool has_all(std::uint64_t tick) const { return missing(tick).empty(); }
  // Live peers whose signal of `tick` (or of a later tick) has arrived.
  std::size_t count_at(std::uint64_t tick) const { return peers_.size() - missing(tick).size(); }
  // What the strategy gets when deciding `tick`: per live peer, every delivered signal of its
  // newest tick before `tick` (in lockstep, tick - 1), ordered by sender then level.
  std::vector<immune_core::PeerSignal> signals_for(std::uint64_t tick) const;
  // The same into *out, reusing its elements (out's earlier contents are replaced).
  void signals_for(std::uint64_t tick, std::vector<immune_core::PeerSignal>* out) const;
  // Forgets signals stamped after `tick` (a world restart; stale ticks of the old session).
  void forget_after(std::uint64_t tick);
  // The ticks kept from `sender`, "first-last", or "none" (for diagnostics).
  std::string heard_range(std::uint32_t sender) const;

 private:
  struct Entry {
    immune_core::PeerSignal signal;
    bool delivered = true;
  };
  using Key = std::pair<std::uint64_t, std::uint8_t>;  // (tick, level)
  std::uint32_t self_id_;
  std::uint64_t history_ticks_;
  std::map<std::uint32_t, std::map<Key, Entry>> peers_;
};

}  // namespace herding_control
