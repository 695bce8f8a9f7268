#include "ode_world/server_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace ode_world {
namespace {

class Parser {
 public:
  Parser(std::string source, std::string base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  ServerConfig parse(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ConfigError(source_ + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
    ServerConfig c;
    if (root.IsNull()) return c;
    keys(root, "", {"world", "clock", "max_ticks", "expected_controllers", "robots"});
    if (auto w = root["world"]) {
      const std::string path = scalar<std::string>(w, "world", "a file path");
      c.world = load_world_config(path.empty() || path[0] == '/' ? path : base_dir_ + "/" + path);
    }
    if (auto clock = root["clock"]) parse_clock(clock, &c);
    if (auto m = root["max_ticks"]) c.max_ticks = scalar<std::uint64_t>(m, "max_ticks", "a tick count >= 0");
    if (auto e = root["expected_controllers"]) {
      if (!e.IsSequence()) fail(e, "expected_controllers", "expected a list of robot ids");
      for (std::size_t i = 0; i < e.size(); ++i) {
        c.expected_controllers.push_back(
            scalar<std::uint32_t>(e[i], "expected_controllers[" + std::to_string(i) + "]", "a robot id"));
      }
    }
    if (auto robots = root["robots"]) {
      if (!robots.IsSequence()) fail(robots, "robots", "expected a list");
      std::set<std::uint32_t> ids;
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const std::string key = "robots[" + std::to_string(i) + "]";
        const YAML::Node r = robots[i];
        keys(r, key, {"id", "role", "x_m", "y_m", "yaw_rad", "model"});
        for (const char* k : {"id", "role", "x_m", "y_m"}) {
          if (!r[k]) fail(r, key + "." + k, "missing");
        }
        SpawnSpec s;
        s.id = scalar<std::uint32_t>(r["id"], key + ".id", "a robot id");
        if (!ids.insert(s.id).second) fail(r["id"], key + ".id", "duplicate robot id " + std::to_string(s.id));
        const std::string role = scalar<std::string>(r["role"], key + ".role", "dog or sheep");
        if (role == "dog") s.role = Role::kDog;
        else if (role == "sheep") s.role = Role::kSheep;
        else fail(r["role"], key + ".role", "expected dog or sheep, got '" + role + "'");
        s.x_m = finite(r["x_m"], key + ".x_m");
        s.y_m = finite(r["y_m"], key + ".y_m");
        if (r["yaw_rad"]) s.yaw_rad = finite(r["yaw_rad"], key + ".yaw_rad");
        if (r["model"]) s.model = scalar<std::string>(r["model"], key + ".model", "a model name");
        const Arena arena(c.world.arena);
        if (!arena.inside(s.x_m, s.y_m)) {
          fail(r, key, "start (" + std::to_string(s.x_m) + ", " + std::to_string(s.y_m) +
                           ") is outside the arena");
        }
        c.robots.push_back(s);
      }
    }
    return c;
  }

 private:
  void parse_clock(const YAML::Node& n, ServerConfig* c) const {
    keys(n, "clock", {"mode", "command_deadline_s", "startup_timeout_s", "republish_s", "realtime_factor"});
    if (auto m = n["mode"]) {
      const std::string mode = scalar<std::string>(m, "clock.mode", "lockstep or realtime");
      if (mode == "lockstep") c->clock = ClockMode::kLockstep;
      else if (mode == "realtime") c->clock = ClockMode::kRealtime;
      else fail(m, "clock.mode", "expected lockstep or realtime, got '" + mode + "'");
    }
    positive(n, "clock.command_deadline_s", "command_deadline_s", &c->command_deadline_s);
    positive(n, "clock.startup_timeout_s", "startup_timeout_s", &c->startup_timeout_s);
    positive(n, "clock.republish_s", "republish_s", &c->republish_s);
    positive(n, "clock.realtime_factor", "realtime_factor", &c->realtime_factor);
  }

  std::string where(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return source_ + ": ";
    return source_ + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    throw ConfigError(where(n) + "key '" + key + "': " + what);
  }
  template <typename T>
  T scalar(const YAML::Node& n, const std::string& key, const std::string& expected) const {
    if (!n.IsScalar()) fail(n, key, "expected " + expected);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected " + expected + ", got '" + n.Scalar() + "'");
    }
  }
  double finite(const YAML::Node& n, const std::string& key) const {
    const double v = scalar<double>(n, key, "a number");
    if (!std::isfinite(v)) fail(n, key, "must be finite");
    return v;
  }
  void positive(const YAML::Node& parent, const std::string& key, const char* name, double* out) const {
    if (auto n = parent[name]) {
      *out = finite(n, key);
      if (!(*out > 0)) fail(n, key, "must be > 0");
    }
  }
  void keys(const YAML::Node& n, const std::string& key, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, key.empty() ? "<root>" : key, "expected a map");
    for (const auto& kv : n) {
      const std::string k = scalar<std::string>(kv.first, key, "a key");
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  std::string source_;
  std::string base_dir_;
};

}  // namespace

ServerConfig parse_server_config(const std::string& yaml_text, const std::string& source_name,
                                 const std::string& base_dir) {
  return Parser(source_name, base_dir).parse(yaml_text);
}

ServerConfig load_server_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open server configuration");
  std::ostringstream text;
  text << in.rdbuf();
  const auto slash = path.find_last_of('/');
  return parse_server_config(text.str(), path, slash == std::string::npos ? "." : path.substr(0, slash));
}

}  // namespace ode_world
