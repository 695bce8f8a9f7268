// The one error of every configuration file of the workspace (scenario, world, server, agent,
// fleet): callers catch this and nothing else for bad input.
#pragma once

#include <stdexcept>
#include <string>

namespace herding_config {

/// A bad configuration. what() reads "<file>:<line>:<column>: <key>: <message>", the key a
/// dotted path such as `dogs.perception.detection_range_m` or `robots[2].id`; the position is
/// left out when unknown (line 0, e.g. a file that cannot be opened) and the key when the
/// problem is the file as a whole (e.g. a YAML syntax error).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, int column, const std::string& key,
              const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      ///< 1-based, 0 when unknown
  int column() const { return column_; }  ///< 1-based, 0 when unknown
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
  std::string message_;
};

}  // namespace herding_config
