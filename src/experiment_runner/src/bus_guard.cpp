#include "bus_guard.hpp"

#include <cmath>
#include <random>
#include <utility>

namespace experiment_runner {

BusGuard::BusGuard(std::uint32_t session_id, std::set<std::uint32_t> dogs,
                   std::set<std::uint32_t> robots, ParticipantOf participant_of,
                   SpeaksForDog speaks_for_dog)
    : session_id_(session_id),
      dogs_(std::move(dogs)),
      robots_(std::move(robots)),
      participant_of_(std::move(participant_of)),
      speaks_for_dog_(std::move(speaks_for_dog)) {}

std::uint32_t BusGuard::new_session_id() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = rd();
  return id;
}

bool BusGuard::reject(const std::string& kind) {
  ++rejected_[kind];
  return false;
}

bool BusGuard::accept_world_state(const herding_msgs::WorldState& w, dds_instance_handle_t writer) {
  if (w.session_id != session_id_) return reject("world_state.foreign_session");
  // The session id is new each episode: nobody could send it before the world's first state
  // carried it, so the first writer of it is the world.
  if (!world_writer_) world_writer_ = writer;
  if (writer != *world_writer_) return reject("world_state.foreign_writer");
  if (!std::isfinite(herding_msgs::to_seconds(w.stamp))) return reject("world_state.non_finite");
  if (w.robots._length > 0 && w.robots._buffer == nullptr) return reject("world_state.malformed");
  // Before looking at any robot: a state of more robots than the scenario has is none of its.
  if (w.robots._length > robots_.size()) return reject("world_state.oversize");
  for (std::uint32_t i = 0; i < w.robots._length; ++i) {
    const herding_msgs::RobotState& r = w.robots._buffer[i];
    if (robots_.count(r.robot_id) == 0) return reject("world_state.unknown_robot");
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.yaw) ||
        !std::isfinite(r.linear_velocity) || !std::isfinite(r.angular_velocity)) {
      // A world that computes NaN is broken: judged on no part of such a state.
      return reject("world_state.non_finite");
    }
  }
  return true;
}

bool BusGuard::accept_signal(const herding_msgs::ImmuneSignal& s, dds_instance_handle_t writer) {
  if (!dogs_.count(s.sender)) return reject("immune_signal.unknown_sender");
  if (speaks_for_dog_ && !speaks_for_dog_(writer, s.sender)) {
    return reject("immune_signal.wrong_identity");
  }
  auto [it, first] = signal_writers_.emplace(s.sender, writer);
  if (!first && it->second != writer) return reject("immune_signal.foreign_writer");
  return true;
}

bool BusGuard::accept_event(const herding_msgs::EpisodeEvent& e, dds_instance_handle_t writer) {
  (void)e;
  if (!world_participant_ && world_writer_) {
    world_participant_ = participant_of_(herding_msgs::topics::kWorldState, *world_writer_);
  }
  const auto from = participant_of_(herding_msgs::topics::kEpisodeEvent, writer);
  if (!world_participant_ || !from || *from != *world_participant_) {
    return reject("episode_event.foreign_writer");
  }
  return true;
}

}  // namespace experiment_runner
