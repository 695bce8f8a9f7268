// Baseline "greedy": each dog chases its nearest sheep outside the zone alone, with the same
// potential-field driving as the immune dog, and never communicates.
#pragma once

#include <string>
#include <vector>

#include "immune_core/parameters.hpp"
#include "immune_core/potential_field.hpp"
#include "immune_core/strategy.hpp"

namespace immune_core {

struct GreedyDogParams {
  PotentialFieldParams field;
  double max_speed_mps = 0.5;
  double lookahead_s = 0.1;
  static GreedyDogParams from_parameters(const Parameters& params,
                                         const std::string& owner = "greedy");
};

class GreedyDog : public DogStrategy {
 public:
  explicit GreedyDog(const GreedyDogParams& params = {}) : params_(params), field_(params.field) {}
  Decision decide(const Observation& observation, const std::vector<PeerSignal>& peers) override;
  std::string name() const override { return "greedy"; }

 private:
  GreedyDogParams params_;
  PotentialField field_;
};

/// Shared by the field-following strategies: velocity = F_new at the dog's position for
/// driving `sheep` (saturated at max_speed_mps). Other robots and walls repel.
Eigen::Vector2d drive_velocity(const PotentialField& field, const Observation& obs,
                               const Eigen::Vector2d& sheep_m, double max_speed_mps);

}  // namespace immune_core
