// The paper's sheep (Section 4.1): flee directly away from the nearest dog within the flee radius,
// otherwise stand, or graze (a slow random step with a given probability per second).
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "immune_core/parameters.hpp"
#include "immune_core/strategy.hpp"

namespace immune_core {

struct PaperSheepParams {
  /// A dog nearer than this is fled from (0.35 m). Only dogs the sheep perceives count:
  /// sheep.perception.detection_range_m (the agent's sensor range) must be at least this.
  double flee_radius_m = 0.35;
  double max_speed_mps = 0.35;  ///< flight speed (dogs: 0.5)
  /// Within this of a wall the part of the flight into the wall is dropped (the sheep slides
  /// along it), and a sheep with nowhere left to go (a corner) bolts along the nearer wall,
  /// away from the dog; a robot pressed into a corner would otherwise be stuck for good.
  /// 0 = the paper's straight flight.
  double wall_avoidance_m = 0.1;
  double bolt_duration_s = 0.6;  ///< a cornered sheep keeps bolting this long
  double graze_probability_per_s = 0.0;
  double graze_speed_mps = 0.05;
  double graze_duration_s = 0.5;
  int seed = 1;
  static PaperSheepParams from_parameters(const Parameters& params,
                                          const std::string& owner = "paper");
};

class PaperSheep : public SheepModel {
 public:
  explicit PaperSheep(const PaperSheepParams& params = {});
  Eigen::Vector2d desired_velocity(const SheepObservation& observation) override;
  void reset() override;
  std::string name() const override { return "paper"; }
  /// It flees a dog within flee_radius_m, which it must perceive.
  SensingNeed sensing_need() const override { return {params_.flee_radius_m, "flee_radius_m"}; }
  /// It reacts to dogs alone (Section 4.1).
  bool perceives_sheep() const override { return false; }

 private:
  PaperSheepParams params_;
  std::mt19937 rng_;
  Eigen::Vector2d graze_velocity_ = Eigen::Vector2d::Zero();
  double graze_until_s_ = -1.0;
  Eigen::Vector2d bolt_direction_ = Eigen::Vector2d::Zero();
  double bolt_until_s_ = -1.0;
};

/// The wall rule of PaperSheep for a unit flight vector f of a sheep at X fleeing a dog:
/// drops the part of f into a wall nearer than wall_m. Returns false when that leaves less
/// than 0.3 of f (cornered); then *bolt is the free direction along a wall most away from the
/// dog.
bool slide_along_walls(const Eigen::Vector2d& f, const Eigen::Vector2d& X,
                       const Eigen::Vector2d& dog, const herding_geometry::Rect& arena,
                       double wall_m, Eigen::Vector2d* slid, Eigen::Vector2d* bolt);

}  // namespace immune_core
