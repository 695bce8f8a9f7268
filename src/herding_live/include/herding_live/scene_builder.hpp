// The live view's scene: the bus's herding messages drawn as a foxglove.SceneUpdate (JSON
// encoding), and a small status message with the numbers a plot wants (sheep in the zone,
// each dog's allocation). It reads messages only - the arena from ArenaInfo, robots from
// WorldState, each dog's choice from its ImmuneSignals - and knows nothing of how a dog
// decides: a real fleet's bus draws the same way as a simulated one's.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "herding_msgs/msgs.hpp"

namespace herding_live {

// What one dog last said at one level (ImmuneSignal).
struct DogSignal {
  std::uint64_t tick = 0;
  std::uint32_t target_sheep_id = 0;
  std::int32_t chosen_antibody = -1;
  std::vector<std::pair<std::int32_t, double>> concentrations;  // (antibody id, concentration)
};

class SceneBuilder {
 public:
  // The arena (walls, safety zone, obstacles) drawn from now on.
  void set_arena(const herding_msgs::ArenaInfo& arena);
  bool has_arena() const { return arena_.has_value(); }
  // The latest signal of its sender at its level is kept for the dog's label and target.
  void note_signal(const herding_msgs::ImmuneSignal& signal);

  // Everything at the state's tick, stamped with its sim time: every entity of the previous
  // update deleted, then the arena, one entity per robot ("robot/<id>": body, heading arrow,
  // and for a dog its motion arrow, target line and label), metadata robot_id, role, tick.
  nlohmann::json scene(const herding_msgs::WorldState& state) const;
  // {"timestamp", "tick", "sheep_in_zone", "sheep_total", "dogs": [{"id", "alive",
  // "target_sheep_id", "chosen_motion"}]}: in the zone is the runner's rule (centre within
  // the zone's radius); -1 where a dog has said nothing yet.
  nlohmann::json status(const herding_msgs::WorldState& state) const;

  // The JSON Schemas of the two messages (what the channels advertise).
  static std::string scene_schema();
  static std::string status_schema();
  static constexpr const char* kSceneSchemaName = "foxglove.SceneUpdate";
  static constexpr const char* kStatusSchemaName = "herding.LiveStatus";

 private:
  std::optional<nlohmann::json> arena_;  // the arena's entity, without its timestamp
  std::optional<herding_msgs::Circle> zone_;
  std::map<std::uint32_t, DogSignal> allocation_, motion_;  // by dog id
};

}  // namespace herding_live
