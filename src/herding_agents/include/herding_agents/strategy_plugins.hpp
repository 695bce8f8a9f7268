// Loads shared libraries that register extra strategies or sheep models with immune_core's
// registry when loaded (a static DogStrategyRegistrar in the library). See docs/extending.md.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace herding_agents {

class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// dlopen()s each library (a path, or a file name found through LD_LIBRARY_PATH, which the
// colcon install's setup script extends). Throws PluginError naming the library.
void load_strategy_plugins(const std::vector<std::string>& libraries);
// The libraries listed in HERDING_AGENTS_PLUGINS (colon separated), empty when unset.
std::vector<std::string> plugins_from_environment();

}  // namespace herding_agents
