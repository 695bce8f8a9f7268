#include "herding_agents/sample_validator.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "herding_msgs/arena_info_reader.hpp"

namespace herding_agents {

namespace {
bool finite(double x) { return std::isfinite(x); }
constexpr std::uint32_t kMaxRobots = 100000;  // a larger sequence is malformed
constexpr std::uint32_t kMaxAntibodies = 4096;
}  // namespace

std::optional<WorldSnapshot> SampleValidator::world_state(
    const herding_msgs::WorldState& msg) const {
  const double time_s = herding_msgs::to_seconds(msg.stamp);
  if (!finite(time_s) || time_s < 0.0) {
    diag_->drop("world_state.bad_stamp", "tick " + std::to_string(msg.tick));
    return std::nullopt;
  }
  if (msg.robots._length > kMaxRobots ||
      (msg.robots._length > 0 && msg.robots._buffer == nullptr)) {
    diag_->drop("world_state.malformed",
                "robots sequence of length " + std::to_string(msg.robots._length));
    return std::nullopt;
  }
  if (!world_robots_.empty()) {
    // A state of more robots than the world has is none of its: refused before its robots
    // are read, so a flood of huge states costs no more than its count.
    if (msg.robots._length > world_robots_.size()) {
      diag_->drop("world_state.oversize",
                  "tick " + std::to_string(msg.tick) + ": " + std::to_string(msg.robots._length) +
                      " robots, the world has " + std::to_string(world_robots_.size()));
      return std::nullopt;
    }
    for (std::uint32_t i = 0; i < msg.robots._length; ++i) {
      if (world_robots_.count(msg.robots._buffer[i].robot_id) == 0) {
        diag_->drop("world_state.unknown_robot",
                    "tick " + std::to_string(msg.tick) + ": robot " +
                        std::to_string(msg.robots._buffer[i].robot_id) + " is not in the world");
        return std::nullopt;
      }
    }
  }
  WorldSnapshot w;
  w.tick = msg.tick;
  w.time_s = time_s;
  w.session_id = msg.session_id;
  w.robots.reserve(msg.robots._length);
  for (std::uint32_t i = 0; i < msg.robots._length; ++i) {
    const herding_msgs::RobotState& r = msg.robots._buffer[i];
    if (!finite(r.x) || !finite(r.y) || !finite(r.yaw) || !finite(r.linear_velocity) ||
        !finite(r.angular_velocity)) {
      diag_->drop("world_state.nan_pose",
                  "robot " + std::to_string(r.robot_id) + " at tick " + std::to_string(msg.tick));
      continue;
    }
    if (r.role != herding_msgs::kRoleDog && r.role != herding_msgs::kRoleSheep) {
      diag_->drop("world_state.unknown_role",
                  "robot " + std::to_string(r.robot_id) + " role " + std::to_string(int(r.role)));
      continue;
    }
    RobotSnapshot s;
    s.id = r.robot_id;
    s.role = r.role == herding_msgs::kRoleDog ? Role::kDog : Role::kSheep;
    s.position_m = Eigen::Vector2d(r.x, r.y);
    s.yaw_rad = r.yaw;
    s.linear_mps = r.linear_velocity;
    s.angular_radps = r.angular_velocity;
    s.alive = r.alive;
    w.robots.push_back(s);
  }
  std::stable_sort(w.robots.begin(), w.robots.end(),
                   [](const RobotSnapshot& a, const RobotSnapshot& b) { return a.id < b.id; });
  auto dup = std::adjacent_find(
      w.robots.begin(), w.robots.end(),
      [](const RobotSnapshot& a, const RobotSnapshot& b) { return a.id == b.id; });
  while (dup != w.robots.end()) {
    diag_->drop("world_state.duplicate_id", "robot " + std::to_string(dup->id));
    // Keep the first entry of that id, drop the repeats.
    auto last =
        std::find_if(dup, w.robots.end(), [&](const RobotSnapshot& r) { return r.id != dup->id; });
    w.robots.erase(dup + 1, last);
    dup = std::adjacent_find(
        w.robots.begin(), w.robots.end(),
        [](const RobotSnapshot& a, const RobotSnapshot& b) { return a.id == b.id; });
  }
  return w;
}

std::optional<herding_geometry::ArenaConfig> SampleValidator::arena_info(
    const herding_msgs::ArenaInfo& msg) const {
  herding_msgs::ArenaInfoReading reading = herding_msgs::read_arena_info(msg);
  for (const herding_msgs::ArenaInfoProblem& p : reading.problems) {
    diag_->drop("arena_info." + p.key, p.detail);
  }
  return std::move(reading.arena);
}

std::optional<immune_core::PeerSignal> SampleValidator::immune_signal(
    const herding_msgs::ImmuneSignal& msg) const {
  const std::string who =
      "sender " + std::to_string(msg.sender) + " tick " + std::to_string(msg.tick);
  if (msg.level != herding_msgs::kLevelAllocation && msg.level != herding_msgs::kLevelMotion) {
    diag_->drop("immune_signal.unknown_level", who + " level " + std::to_string(int(msg.level)));
    return std::nullopt;
  }
  const std::uint32_t n = msg.antibody_ids._length;
  if (n > kMaxAntibodies || msg.affinities._length != n || msg.concentrations._length != n ||
      (n > 0 &&
       (!msg.antibody_ids._buffer || !msg.affinities._buffer || !msg.concentrations._buffer))) {
    diag_->drop("immune_signal.malformed", who + ": sequence lengths differ");
    return std::nullopt;
  }
  immune_core::PeerSignal s;
  s.sender = msg.sender;
  s.tick = msg.tick;
  s.level = msg.level == herding_msgs::kLevelMotion ? immune_core::SignalLevel::kMotion
                                                    : immune_core::SignalLevel::kAllocation;
  s.target_sheep_id = msg.target_sheep_id;
  s.chosen_antibody = msg.chosen_antibody;
  s.antibody_ids.assign(msg.antibody_ids._buffer, msg.antibody_ids._buffer + n);
  s.affinities.assign(msg.affinities._buffer, msg.affinities._buffer + n);
  s.concentrations.assign(msg.concentrations._buffer, msg.concentrations._buffer + n);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!finite(s.affinities[i]) || !finite(s.concentrations[i])) {
      diag_->drop("immune_signal.nan", who);
      return std::nullopt;
    }
  }
  if (s.level == immune_core::SignalLevel::kMotion) {
    for (std::int32_t id : s.antibody_ids) {
      if (id < 0 || id >= immune_core::kMotionCount) {
        diag_->drop("immune_signal.bad_motion_id", who + " antibody " + std::to_string(id));
        return std::nullopt;
      }
    }
  }
  return s;
}

herding_msgs::ImmuneSignal to_message(immune_core::PeerSignal& s) {
  herding_msgs::ImmuneSignal m{};
  m.sender = s.sender;
  m.level = s.level == immune_core::SignalLevel::kMotion ? herding_msgs::kLevelMotion
                                                         : herding_msgs::kLevelAllocation;
  m.tick = s.tick;
  m.target_sheep_id = s.target_sheep_id;
  m.antibody_ids = herding_dds::borrow_sequence<herding_msgs::Int32Seq>(s.antibody_ids);
  m.affinities = herding_dds::borrow_sequence<herding_msgs::DoubleSeq>(s.affinities);
  m.concentrations = herding_dds::borrow_sequence<herding_msgs::DoubleSeq>(s.concentrations);
  m.chosen_antibody = s.chosen_antibody;
  return m;
}

}  // namespace herding_agents
