// A strategy plugin for test_plugin_loader: registers "test-plugin-dog" when loaded.
#include "immune_core/registry.hpp"

namespace {
class TestPluginDog : public immune_core::DogStrategy {
 public:
  immune_core::Decision decide(const immune_core::Observation&,
                               const std::vector<immune_core::PeerSignal>&) override {
    return {};
  }
  std::string name() const override { return "test-plugin-dog"; }
};
const immune_core::DogStrategyRegistrar kRegistrar("test-plugin-dog",
                                                   [](const immune_core::Parameters&) {
                                                     return std::make_unique<TestPluginDog>();
                                                   });
}  // namespace
