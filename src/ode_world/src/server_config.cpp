#include "ode_world/server_config.hpp"

#include <set>

#include "yaml_reader.hpp"

namespace ode_world {
namespace {

class Parser : public YamlReader {
 public:
  using YamlReader::YamlReader;

  ServerConfig parse(const std::string& text) {
    const YAML::Node root = load(text);
    ServerConfig c;
    if (root.IsNull()) return c;
    map_keys(root, "", {"world", "clock", "max_ticks", "expected_controllers", "robots"});
    if (auto w = root["world"]) c.world = load_world_config(resolve(as<std::string>(w, "world", "a file path")));
    if (auto clock = root["clock"]) parse_clock(clock, &c);
    if (auto m = root["max_ticks"]) c.max_ticks = as<std::uint64_t>(m, "max_ticks", "a tick count >= 0");
    if (auto e = root["expected_controllers"]) {
      if (!e.IsSequence()) fail(e, "expected_controllers", "expected a list of robot ids");
      for (std::size_t i = 0; i < e.size(); ++i) {
        c.expected_controllers.push_back(
            as<std::uint32_t>(e[i], "expected_controllers[" + std::to_string(i) + "]", "a robot id"));
      }
    }
    if (auto robots = root["robots"]) parse_robots(robots, &c);
    return c;
  }

 private:
  void parse_clock(const YAML::Node& n, ServerConfig* c) const {
    map_keys(n, "clock", {"mode", "command_deadline_s", "startup_timeout_s", "republish_s", "realtime_factor"});
    if (auto m = n["mode"]) {
      const std::string mode = as<std::string>(m, "clock.mode", "lockstep or realtime");
      if (mode == "lockstep") c->clock = ClockMode::kLockstep;
      else if (mode == "realtime") c->clock = ClockMode::kRealtime;
      else fail(m, "clock.mode", "expected lockstep or realtime, got '" + mode + "'");
    }
    positive(n, "clock", "command_deadline_s", &c->command_deadline_s);
    positive(n, "clock", "startup_timeout_s", &c->startup_timeout_s);
    positive(n, "clock", "republish_s", &c->republish_s);
    positive(n, "clock", "realtime_factor", &c->realtime_factor);
  }

  void parse_robots(const YAML::Node& robots, ServerConfig* c) const {
    if (!robots.IsSequence()) fail(robots, "robots", "expected a list");
    const herding_geometry::Arena arena(c->world.arena);
    std::set<std::uint32_t> ids;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const std::string key = "robots[" + std::to_string(i) + "]";
      const YAML::Node r = robots[i];
      map_keys(r, key, {"id", "role", "x_m", "y_m", "yaw_rad", "model"});
      for (const char* k : {"id", "role", "x_m", "y_m"}) {
        if (!r[k]) fail(r, key + "." + k, "missing");
      }
      SpawnSpec s;
      s.id = as<std::uint32_t>(r["id"], key + ".id", "a robot id");
      if (!ids.insert(s.id).second) fail(r["id"], key + ".id", "duplicate robot id " + std::to_string(s.id));
      const std::string role = as<std::string>(r["role"], key + ".role", "dog or sheep");
      if (role == "dog") s.role = Role::kDog;
      else if (role == "sheep") s.role = Role::kSheep;
      else fail(r["role"], key + ".role", "expected dog or sheep, got '" + role + "'");
      s.x_m = finite(r["x_m"], key + ".x_m");
      s.y_m = finite(r["y_m"], key + ".y_m");
      if (r["yaw_rad"]) s.yaw_rad = finite(r["yaw_rad"], key + ".yaw_rad");
      if (r["model"]) s.model = as<std::string>(r["model"], key + ".model", "a model name");
      if (!arena.inside(s.x_m, s.y_m)) {
        fail(r, key, "start (" + std::to_string(s.x_m) + ", " + std::to_string(s.y_m) + ") is outside the arena");
      }
      c->robots.push_back(s);
    }
  }
};

}  // namespace

ServerConfig parse_server_config(const std::string& yaml_text, const std::string& source_name,
                                 const std::string& base_dir) {
  return Parser(source_name, base_dir).parse(yaml_text);
}

ServerConfig load_server_config(const std::string& path) {
  const TextFile file = read_text_file(path, "server configuration");
  return parse_server_config(file.text, path, file.dir);
}

}  // namespace ode_world
