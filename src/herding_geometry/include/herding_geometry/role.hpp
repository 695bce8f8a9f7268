// What a robot is in the herding game. The world, the bridge, the scenarios and the agents
// all use this one type; the DDS messages carry it as RobotState.role (ROLE_DOG, ROLE_SHEEP).
#pragma once

#include <cstdint>

namespace herding_geometry {

enum class Role : std::uint8_t { kDog = 0, kSheep = 1 };

// "dog" or "sheep": the spelling of every configuration file and result.
inline const char* to_string(Role role) { return role == Role::kDog ? "dog" : "sheep"; }

}  // namespace herding_geometry
