// Checks every sample the bus delivers before anything uses it: NaN poses, duplicate or
// unknown ids, malformed sequences, bad enums. Bad parts are dropped and counted, never trusted.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include "herding_agents/bus_diagnostics.hpp"
#include "herding_control/world_snapshot.hpp"
#include "herding_geometry/arena.hpp"
#include "herding_msgs/msgs.hpp"
#include "immune_core/types.hpp"

namespace herding_agents {

using herding_control::RobotSnapshot;
using herding_control::Role;
using herding_control::WorldSnapshot;

class SampleValidator {
 public:
  // `world_robots`: every robot id the world may have (comm.world_robots); empty: any.
  explicit SampleValidator(BusDiagnostics* diagnostics,
                           const std::vector<std::uint32_t>& world_robots = {})
      : diag_(diagnostics), world_robots_(world_robots.begin(), world_robots.end()) {}

  // A WorldState as a snapshot: robots with a non-finite pose or velocity, an unknown role or
  // a repeated id are dropped (counted); a non-finite stamp drops the whole sample, and so do
  // more robots than world_robots has ("world_state.oversize", before any robot is read) or
  // one it does not have ("world_state.unknown_robot").
  std::optional<WorldSnapshot> world_state(const herding_msgs::WorldState& msg) const;
  // The arena an ArenaInfo describes (herding_msgs::read_arena_info): none without finite,
  // ordered bounds and a positive zone radius; bad obstacles dropped. Each problem is counted
  // as "arena_info.<key>".
  std::optional<herding_geometry::ArenaConfig> arena_info(const herding_msgs::ArenaInfo& msg) const;
  // An ImmuneSignal whose level is known, whose three sequences have one length and whose
  // numbers are finite.
  std::optional<immune_core::PeerSignal> immune_signal(const herding_msgs::ImmuneSignal& msg) const;

 private:
  BusDiagnostics* diag_;
  std::set<std::uint32_t> world_robots_;
};

// The DDS sample of a signal to publish; the sequences borrow `signal`'s vectors.
herding_msgs::ImmuneSignal to_message(immune_core::PeerSignal& signal);

}  // namespace herding_agents
