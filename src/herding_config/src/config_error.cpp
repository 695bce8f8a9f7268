#include "herding_config/config_error.hpp"

namespace herding_config {
namespace {

std::string format(const std::string& file, int line, int column, const std::string& key,
                   const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!key.empty()) out += key + ": ";
  return out + message;
}

}  // namespace

ConfigError::ConfigError(const std::string& file, int line, int column, const std::string& key,
                         const std::string& message)
    : std::runtime_error(format(file, line, column, key, message)),
      file_(file),
      line_(line),
      column_(column),
      key_(key),
      message_(message) {}

}  // namespace herding_config
