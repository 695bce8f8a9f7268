// What experiment_runner accepts from the bus on an unsecured domain, where any participant
// may write any topic: WorldState only of the episode's session (a random id the runner hands
// the world) and only from its first writer, with finite numbers; ImmuneSignals only from a
// dog of the scenario, only from a writer of that dog's identity (dog_<id>, on a secured bus)
// and, per dog, only from the first writer heard sending it; the world's
// EpisodeEvents only from the world's participant; no state of more robots than the scenario
// has, or of a robot it does not have (issue 28: a flood of 3000-robot states). Everything refused
// is counted by kind (summary.json "faults", docs/reliability.md). With DDS Security, access
// control refuses those writers before any sample arrives; the guard stays as the second line.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "herding_msgs/msgs.hpp"

namespace experiment_runner {

class BusGuard {
 public:
  // `dogs`: the scenario's dog ids; `robots`: all its robot ids (those joining later too).
  // `participant_of(topic, writer)`: the participant GUID of a writer of a topic
  // (BusRecorder::writer_participant).
  using ParticipantOf =
      std::function<std::optional<std::string>(const std::string&, dds_instance_handle_t)>;
  // `speaks_for_dog(writer, dog)`: whether a signal writer presents dog's identity
  // (herding_dds::WriterIdentities); empty: not checked.
  using SpeaksForDog = std::function<bool(dds_instance_handle_t, std::uint32_t)>;
  BusGuard(std::uint32_t session_id, std::set<std::uint32_t> dogs, std::set<std::uint32_t> robots,
           ParticipantOf participant_of, SpeaksForDog speaks_for_dog = {});

  // A random non-zero session id (one per episode).
  static std::uint32_t new_session_id();

  bool accept_world_state(const herding_msgs::WorldState& w, dds_instance_handle_t writer);
  bool accept_signal(const herding_msgs::ImmuneSignal& s, dds_instance_handle_t writer);
  bool accept_event(const herding_msgs::EpisodeEvent& e, dds_instance_handle_t writer);

  std::uint32_t session_id() const { return session_id_; }
  // kind -> samples refused, e.g. "world_state.foreign_session".
  const std::map<std::string, std::uint64_t>& rejected() const { return rejected_; }

 private:
  bool reject(const std::string& kind);

  std::uint32_t session_id_;
  std::set<std::uint32_t> dogs_, robots_;
  ParticipantOf participant_of_;
  SpeaksForDog speaks_for_dog_;
  std::optional<dds_instance_handle_t> world_writer_;
  std::optional<std::string> world_participant_;
  std::map<std::uint32_t, dds_instance_handle_t> signal_writers_;
  std::map<std::string, std::uint64_t> rejected_;
};

}  // namespace experiment_runner
