#include "herding_agents/strategy_plugins.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <sstream>

namespace herding_agents {

void load_strategy_plugins(const std::vector<std::string>& libraries) {
  for (const std::string& lib : libraries) {
    // Kept loaded for the life of the process: the registry holds its factories.
    if (dlopen(lib.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
      const char* why = dlerror();
      throw PluginError("cannot load strategy plugin '" + lib + "': " + (why ? why : "unknown"));
    }
  }
}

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
