// A strategy plugin for the fault tests (issue 28): a dog strategy and a sheep model that
// throw once the episode reaches throw_at_s, as a newcomer's buggy plugin would. Both engines
// must then end the episode the same way: `error`, exit 4, the same reason.
#include <memory>
#include <stdexcept>
#include <string>

#include "immune_core/registry.hpp"
#include "immune_core/strategy.hpp"

namespace {

class ThrowingDog : public immune_core::DogStrategy {
 public:
  explicit ThrowingDog(const immune_core::Parameters& p) {
    immune_core::ParameterBinder("test-throws").bind("throw_at_s", &throw_at_s_, 0.0).apply(p);
  }
  immune_core::Decision decide(const immune_core::Observation& o,
                               const std::vector<immune_core::PeerSignal>&) override {
    if (o.time_s >= throw_at_s_ - 1e-9) throw std::runtime_error("decide() failed on purpose");
    return {};
  }
  std::string name() const override { return "test-throws"; }

 private:
  double throw_at_s_ = 0.2;
};

class ThrowingSheep : public immune_core::SheepModel {
 public:
  explicit ThrowingSheep(const immune_core::Parameters& p) {
    immune_core::ParameterBinder("test-throws-sheep")
        .bind("throw_at_s", &throw_at_s_, 0.0)
        .apply(p);
  }
  Eigen::Vector2d desired_velocity(const immune_core::SheepObservation& o) override {
    if (o.time_s >= throw_at_s_ - 1e-9) throw std::runtime_error("sheep model failed on purpose");
    return Eigen::Vector2d::Zero();
  }
  std::string name() const override { return "test-throws-sheep"; }

 private:
  double throw_at_s_ = 0.2;
};

const immune_core::DogStrategyRegistrar kDog("test-throws", [](const immune_core::Parameters& p) {
  return std::make_unique<ThrowingDog>(p);
});
const immune_core::SheepModelRegistrar kSheep("test-throws-sheep",
                                              [](const immune_core::Parameters& p) {
                                                return std::make_unique<ThrowingSheep>(p);
                                              });

}  // namespace
