#include "herding_control/world_snapshot.hpp"

#include <algorithm>

namespace herding_control {

const RobotSnapshot* WorldSnapshot::find(std::uint32_t id) const {
  auto it = std::lower_bound(robots.begin(), robots.end(), id,
                             [](const RobotSnapshot& r, std::uint32_t v) { return r.id < v; });
  return it != robots.end() && it->id == id ? &*it : nullptr;
}

}  // namespace herding_control
