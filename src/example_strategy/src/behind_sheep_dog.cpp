// Example strategy "example-behind": chase the nearest sheep outside the safety zone by driving
// to a point `offset_m` behind it on the line from the zone through the sheep, so the sheep
// flees towards the zone. No communication (the runtime sends a heartbeat for it).
#include <limits>
#include <memory>

#include "immune_core/registry.hpp"

namespace {

class BehindSheepDog : public immune_core::DogStrategy {
 public:
  explicit BehindSheepDog(const immune_core::Parameters& p) {
    immune_core::ParameterBinder("example-behind").bind("offset_m", &offset_m_, 0.0, 10.0).apply(p);
  }
  immune_core::Decision decide(const immune_core::Observation& o,
                               const std::vector<immune_core::PeerSignal>&) override {
    immune_core::Decision d;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : o.sheep) {
      const double dist = (s.position_m - o.position_m).norm();
      if (o.zone.contains(s.position_m) || dist >= best) continue;
      best = dist;
      const Eigen::Vector2d away = (s.position_m - o.zone.centre_m).normalized();
      d.target_m = s.position_m + offset_m_ * away;
      d.has_target = true;
      d.target_sheep_id = s.id;
    }
    return d;  // no sheep left to chase: no target, the robot stops
  }
  std::string name() const override { return "example-behind"; }

 private:
  double offset_m_ = 0.12;
};

const immune_core::DogStrategyRegistrar kRegistrar(
    "example-behind",
    [](const immune_core::Parameters& p) { return std::make_unique<BehindSheepDog>(p); });

}  // namespace
