#include "herding_agents/strategy_plugins.hpp"

#include <cstdlib>
#include <sstream>

namespace herding_agents {

std::vector<std::string> plugins_from_environment() {
  std::vector<std::string> out;
  const char* value = std::getenv("HERDING_AGENTS_PLUGINS");
  if (value == nullptr) return out;
  std::stringstream s(value);
  std::string item;
  while (std::getline(s, item, ':')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace herding_agents
