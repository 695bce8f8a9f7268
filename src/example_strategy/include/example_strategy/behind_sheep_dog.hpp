// Example strategy "example-behind": chase the nearest sheep outside the safety zone by driving
// to a point `offset_m` behind it on the line from the zone through the sheep, so the sheep
// flees towards the zone. No communication (the runtime sends a heartbeat for it).
#pragma once

#include <string>
#include <vector>

#include "immune_core/registry.hpp"

namespace example_strategy {

class BehindSheepDog : public immune_core::DogStrategy {
 public:
  // Parameter: offset_m (0-10 m, default 0.12). Unknown or out-of-range ones throw
  // ParameterError: dog_agent exits 2 naming strategy.params.<key>.
  explicit BehindSheepDog(const immune_core::Parameters& p);
  immune_core::Decision decide(const immune_core::Observation& o,
                               const std::vector<immune_core::PeerSignal>& peers) override;
  std::string name() const override { return "example-behind"; }

 private:
  double offset_m_ = 0.12;
};

}  // namespace example_strategy
