// Where the agents find strategy plugins besides --plugin and strategy.plugins: the
// HERDING_AGENTS_PLUGINS environment variable. Loading is immune_core::load_strategy_plugins
// (immune_core/plugin_loader.hpp), shared with experiment_runner. See docs/extending.md.
#pragma once

#include <string>
#include <vector>

namespace herding_agents {

// The libraries listed in HERDING_AGENTS_PLUGINS (colon separated), empty when unset.
std::vector<std::string> plugins_from_environment();

}  // namespace herding_agents
