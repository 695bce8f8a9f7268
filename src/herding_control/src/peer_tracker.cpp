#include "herding_control/peer_tracker.hpp"

#include <algorithm>
#include <iterator>

namespace herding_control {

bool PeerTracker::add(const immune_core::PeerSignal& signal, bool delivered) {
  if (signal.sender == self_id_) return false;
  auto [it, joined] = peers_.try_emplace(signal.sender);
  auto& history = it->second;
  // A tick older than the whole kept history means the peer already runs a restarted world:
  // its first signal of the new session can arrive before this dog has seen the new
  // WorldState. Forget the old session's later ticks rather than prune the new signal as too
  // old (measured against ode_world: the other dogs then waited out the peer timeout at tick 1
  // of the new session). A tick a little older is normal: one take() returns the (sender,
  // level) instances in instance order, not in the order they were written.
  if (!history.empty() && signal.tick + history_ticks_ < history.rbegin()->first.first) {
    history.erase(history.lower_bound(Key{signal.tick + 1, 0}), history.end());
  }
  const Key key{signal.tick, static_cast<std::uint8_t>(signal.level)};
  const auto same = history.find(key);
  if (same != history.end()) {
    same->second.signal = signal;
    same->second.delivered = delivered;
  } else if (!history.empty() && history.begin()->first.first + history_ticks_ <
                                     std::max(key.first, history.rbegin()->first.first)) {
    // The oldest entry, which the pruning below would drop, lends its node and its vectors'
    // capacity to the new one: a dog hears every peer every tick, and allocating each signal
    // anew was a tenth of a 10/100 episode's allocations.
    auto node = history.extract(history.begin());
    node.key() = key;
    node.mapped().signal = signal;
    node.mapped().delivered = delivered;
    history.insert(std::move(node));
  } else {
    history.emplace(key, Entry{signal, delivered});
  }
  // Bounded memory: keep the last history_ticks_ ticks of this peer.
  const std::uint64_t newest = history.rbegin()->first.first;
  while (!history.empty() && history.begin()->first.first + history_ticks_ < newest) {
    history.erase(history.begin());
  }
  return joined;
}

bool PeerTracker::remove(std::uint32_t sender) { return peers_.erase(sender) != 0; }

std::vector<std::uint32_t> PeerTracker::live_peers() const {
  std::vector<std::uint32_t> out;
  for (const auto& kv : peers_) out.push_back(kv.first);
  return out;
}

std::vector<std::uint32_t> PeerTracker::missing(std::uint64_t tick) const {
  std::vector<std::uint32_t> out;
  for (const auto& [sender, history] : peers_) {
    // A signal of a later tick counts too: the peer has moved past `tick`. In lockstep its
    // signals come in tick order on one reliable writer, so a later one means this one came
    // as well; in real time a peer that skipped `tick` (the world moved on before it answered)
    // never sends it, and waiting for it made the dogs skip every other tick in turn.
    if (history.lower_bound(Key{tick, 0}) == history.end()) out.push_back(sender);
  }
  return out;
}

std::vector<immune_core::PeerSignal> PeerTracker::signals_for(std::uint64_t tick) const {
  std::vector<immune_core::PeerSignal> out;
  signals_for(tick, &out);
  return out;
}

void PeerTracker::signals_for(std::uint64_t tick, std::vector<immune_core::PeerSignal>* out) const {
  // Copied into the elements already there, so their vectors' capacity is reused.
  std::size_t n = 0;
  for (const auto& [sender, history] : peers_) {
    // The peer's broadcast of its newest tick before `tick` that was delivered (every level of
    // that one tick, so allocation and motion signals of different ticks never mix).
    auto end = history.lower_bound(Key{tick, 0});
    std::uint64_t chosen = 0;
    bool found = false;
    for (auto it = std::make_reverse_iterator(end); it != history.rend(); ++it) {
      if (it->second.delivered) {
        chosen = it->first.first;
        found = true;
        break;
      }
    }
    if (!found) continue;
    for (auto it = history.lower_bound(Key{chosen, 0}); it != end && it->first.first == chosen;
         ++it) {
      if (!it->second.delivered) continue;
      if (n < out->size()) {
        (*out)[n] = it->second.signal;
      } else {
        out->push_back(it->second.signal);
      }
      ++n;
    }
  }
  out->resize(n);
}

std::string PeerTracker::heard_range(std::uint32_t sender) const {
  const auto it = peers_.find(sender);
  if (it == peers_.end() || it->second.empty()) return "none";
  return std::to_string(it->second.begin()->first.first) + "-" +
         std::to_string(it->second.rbegin()->first.first);
}

void PeerTracker::forget_after(std::uint64_t tick) {
  for (auto& [sender, history] : peers_) {
    // Asked every tick, and nearly always nothing is newer: the newest entry says so.
    if (history.empty() || history.rbegin()->first.first <= tick) continue;
    history.erase(history.lower_bound(Key{tick + 1, 0}), history.end());
  }
}

}  // namespace herding_control
