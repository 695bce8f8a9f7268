#include "immune_core/plugin_loader.hpp"

#include <dlfcn.h>

namespace immune_core {

void load_strategy_plugins(const std::vector<std::string>& libraries) {
  for (const std::string& lib : libraries) {
    // Never dlclose()d: the registry holds factories whose code lives in the library.
    if (dlopen(lib.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
      const char* why = dlerror();
      throw PluginError("cannot load strategy plugin '" + lib + "': " + (why ? why : "unknown"));
    }
  }
}

}  // namespace immune_core
