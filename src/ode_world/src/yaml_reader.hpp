// Strict YAML reading shared by ode_world's configuration files: every error names the file,
// line, column and key ("file:line:column: key 'a.b': problem"), and unknown keys are errors.
// Private to ode_world (not installed).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "ode_world/world_config.hpp"

namespace ode_world {

struct TextFile {
  std::string text;
  std::string dir;  // directory of the file, for resolving relative paths
};

// Reads a whole file; `what` names it in the error ("cannot open world configuration").
inline TextFile read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what);
  std::ostringstream text;
  text << in.rdbuf();
  const auto slash = path.find_last_of('/');
  return {text.str(), slash == std::string::npos ? "." : path.substr(0, slash)};
}

class YamlReader {
 public:
  YamlReader(std::string source, std::string base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

 protected:
  YAML::Node load(const std::string& text) const {
    try {
      return YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ConfigError(where(e.mark) + e.msg);
    }
  }

  std::string where(const YAML::Mark& m) const {
    if (m.is_null()) return source_ + ": ";
    return source_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& what) const {
    throw ConfigError(where(n.Mark()) + "key '" + key + "': " + what);
  }

  template <typename T>
  T as(const YAML::Node& n, const std::string& key, const std::string& expected) const {
    if (!n.IsScalar()) fail(n, key, "expected " + expected);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected " + expected + ", got '" + n.Scalar() + "'");
    }
  }

  void map_keys(const YAML::Node& n, const std::string& key,
                const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, key.empty() ? "<root>" : key, "expected a map");
    for (const auto& kv : n) {
      const std::string k = as<std::string>(kv.first, key, "key");
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, key.empty() ? k : key + "." + k,
             "unknown key (expected one of: " + list + ")");
      }
    }
  }

  void number(const YAML::Node& parent, const std::string& section, const char* name,
              double* out) const {
    if (auto n = parent[name]) {
      const std::string key = section + "." + name;
      const double v = as<double>(n, key, "number");
      if (!std::isfinite(v)) fail(n, key, "must be finite");
      *out = v;
    }
  }
  void positive(const YAML::Node& parent, const std::string& section, const char* name,
                double* out) const {
    number(parent, section, name, out);
    if (!(*out > 0.0)) fail(parent[name], section + "." + name, "must be > 0");
  }
  void non_negative(const YAML::Node& parent, const std::string& section, const char* name,
                    double* out) const {
    number(parent, section, name, out);
    if (!(*out >= 0.0)) fail(parent[name], section + "." + name, "must be >= 0");
  }
  void integer(const YAML::Node& parent, const std::string& section, const char* name, int lo,
               int hi, int* out) const {
    if (auto n = parent[name]) {
      const std::string key = section + "." + name;
      const int v = as<int>(n, key, "integer");
      if (v < lo || v > hi)
        fail(n, key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      *out = v;
    }
  }

  // A finite number at `n` (not looked up by name).
  double finite(const YAML::Node& n, const std::string& key) const {
    const double v = as<double>(n, key, "number");
    if (!std::isfinite(v)) fail(n, key, "must be finite");
    return v;
  }

  std::string resolve(const std::string& path) const {
    if (path.empty() || path[0] == '/' || base_dir_.empty()) return path;
    return base_dir_ + "/" + path;
  }

  std::string source_;
  std::string base_dir_;
};

}  // namespace ode_world
