// Baseline "strombom": the collect/drive shepherd of Stroembom et al. 2014 (J. R. Soc.
// Interface 11:20140719), driving towards the safety zone, extended to several dogs.
//
// Single dog: with N sheep outside the zone and their centre G, if every sheep is within
// f(N) = r_a N^(2/3) of G the dog drives from r_a sqrt(N) behind G (away from the zone);
// otherwise it collects the sheep furthest from G from r_a behind it (away from G). It stops
// while any sheep is within stop_factor r_a (the original: 3 r_a; default here: r_a, see
// below). Several dogs, without communication: the dogs seen plus this one are ranked by id; when
// driving, rank r takes a lateral offset (r - (n-1)/2) * lateral_spacing_m on the driving line;
// when collecting, rank r takes the r-th furthest sheep outside f(N) (cycling when there are more
// dogs than such sheep).
#pragma once

#include <string>
#include <vector>

#include "immune_core/parameters.hpp"
#include "immune_core/strategy.hpp"

namespace immune_core {

struct StrombomDogParams {
  double r_a_m = 0.1;  ///< sheep-sheep interaction distance (2 m of 150 m, scaled)
  /// Stop while a sheep is within stop_factor * r_a. The original's 3 r_a (6 m) is 1/11 of
  /// its sheep's 65 m dog range; here sheep feel a dog at 0.35-0.4 m, so 3 r_a = 0.3 m froze
  /// the dog as soon as a sheep felt it (two sheep: 0 % success). 1/11 of 0.35 m would be
  /// inside the robots' 7.5 cm contact distance; r_a (0.1 m) is the nearest sensible value.
  double stop_factor = 1.0;
  double max_speed_mps = 0.5;
  double lateral_spacing_m = 0.15;  ///< spacing between driving dogs
  double lookahead_s = 0.1;
  static StrombomDogParams from_parameters(const Parameters& params,
                                           const std::string& owner = "strombom");
};

class StrombomDog : public DogStrategy {
 public:
  explicit StrombomDog(const StrombomDogParams& params = {}) : params_(params) {}
  Decision decide(const Observation& observation, const std::vector<PeerSignal>& peers) override;
  std::string name() const override { return "strombom"; }

  enum class Mode { kIdle, kCollect, kDrive };
  /// Mode and point chosen at the last decide (for tests).
  Mode last_mode() const { return last_mode_; }
  const Eigen::Vector2d& last_goal_m() const { return last_goal_m_; }

 private:
  StrombomDogParams params_;
  Mode last_mode_ = Mode::kIdle;
  Eigen::Vector2d last_goal_m_ = Eigen::Vector2d::Zero();
};

}  // namespace immune_core
