#include "ode_world/world_config.hpp"

#include <yaml-cpp/yaml.h>

#include "yaml_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#ifndef ODE_WORLD_INSTALL_SHARE_DIR
#error "ODE_WORLD_INSTALL_SHARE_DIR must be defined by the build"
#endif

namespace ode_world {

std::string default_robot_urdf_path() {
  const char* env = std::getenv("ODE_WORLD_SHARE_DIR");
  const std::string share = (env && *env) ? env : ODE_WORLD_INSTALL_SHARE_DIR;
  return share + "/urdf/mirosot_robot.urdf";
}

namespace {

class Parser : public YamlReader {
 public:
  using YamlReader::YamlReader;

  WorldConfig parse(const std::string& text) {
    const YAML::Node root = load(text);
    WorldConfig c;
    if (root.IsNull()) return c;  // an empty file means all defaults
    map_keys(root, "", {"physics", "contact", "drive", "arena", "robots"});
    if (auto n = root["physics"]) {
      map_keys(n, "physics",
               {"rate_hz", "control_rate_hz", "solver", "solver_iterations", "gravity_mps2", "seed",
                "auto_disable", "auto_disable_time_s", "exact_island_max_robots"});
      integer(n, "physics", "exact_island_max_robots", 1, 1000000,
              &c.physics.exact_island_max_robots);
      if (auto ad = n["auto_disable"]) {
        c.physics.auto_disable = as<bool>(ad, "physics.auto_disable", "true or false");
      }
      positive(n, "physics", "auto_disable_time_s", &c.physics.auto_disable_time_s);
      if (auto sv = n["solver"]) {
        const std::string v = as<std::string>(sv, "physics.solver", "string");
        if (v == "exact") {
          c.physics.solver = Solver::kExact;
        } else if (v == "quick") {
          c.physics.solver = Solver::kQuick;
        } else {
          fail(sv, "physics.solver", "expected 'exact' or 'quick', got '" + v + "'");
        }
      }
      positive(n, "physics", "rate_hz", &c.physics.rate_hz);
      positive(n, "physics", "control_rate_hz", &c.physics.control_rate_hz);
      integer(n, "physics", "solver_iterations", 1, 1000, &c.physics.solver_iterations);
      number(n, "physics", "gravity_mps2", &c.physics.gravity_mps2);
      if (auto s = n["seed"]) c.physics.seed = as<std::uint64_t>(s, "physics.seed", "integer >= 0");
      const double ratio = c.physics.rate_hz / c.physics.control_rate_hz;
      if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0) {
        fail(n, "physics.rate_hz", "must be an integer multiple of physics.control_rate_hz");
      }
    }
    if (auto n = root["contact"]) {
      map_keys(n, "contact",
               {"wheel_mu", "caster_mu", "body_mu", "floor_mu", "wall_mu", "stiffness_npm",
                "damping_nspm", "max_contacts"});
      auto& k = c.contact;
      non_negative(n, "contact", "wheel_mu", &k.wheel_mu);
      non_negative(n, "contact", "caster_mu", &k.caster_mu);
      non_negative(n, "contact", "body_mu", &k.body_mu);
      non_negative(n, "contact", "floor_mu", &k.floor_mu);
      non_negative(n, "contact", "wall_mu", &k.wall_mu);
      positive(n, "contact", "stiffness_npm", &k.stiffness_npm);
      non_negative(n, "contact", "damping_nspm", &k.damping_nspm);
      integer(n, "contact", "max_contacts", 1, 64, &k.max_contacts);
    }
    if (auto n = root["drive"]) {
      map_keys(n, "drive", {"command_timeout_s", "reject_factor"});
      positive(n, "drive", "command_timeout_s", &c.drive.command_timeout_s);
      positive(n, "drive", "reject_factor", &c.drive.reject_factor);
      if (c.drive.reject_factor < 1.0)
        fail(n["reject_factor"], "drive.reject_factor", "must be >= 1");
    }
    if (auto n = root["arena"]) parse_arena(n, &c.arena);
    if (auto n = root["robots"]) {
      map_keys(n, "robots", {"default_model", "models"});
      if (auto d = n["default_model"])
        c.default_model = as<std::string>(d, "robots.default_model", "string");
      if (auto m = n["models"]) {
        if (!m.IsMap()) fail(m, "robots.models", "expected a map of model name to model");
        for (const auto& kv : m) {
          const std::string name = as<std::string>(kv.first, "robots.models", "model name");
          const std::string key = "robots.models." + name;
          const YAML::Node& v = kv.second;
          map_keys(v, key, {"urdf", "left_wheel_joint", "right_wheel_joint"});
          ModelConfig mc;
          if (!v["urdf"]) fail(v, key + ".urdf", "missing (path of the URDF file)");
          mc.urdf_path = resolve(as<std::string>(v["urdf"], key + ".urdf", "path"));
          if (auto l = v["left_wheel_joint"])
            mc.wheels.left = as<std::string>(l, key + ".left_wheel_joint", "string");
          if (auto r = v["right_wheel_joint"])
            mc.wheels.right = as<std::string>(r, key + ".right_wheel_joint", "string");
          if (mc.wheels.left.empty() != mc.wheels.right.empty()) {
            fail(v, key, "give both left_wheel_joint and right_wheel_joint or neither");
          }
          c.models[name] = mc;
        }
      }
      if (!c.models.empty() && !c.models.count(c.default_model)) {
        fail(n, "robots.default_model", "'" + c.default_model + "' is not one of robots.models");
      }
    }
    return c;
  }

 private:
  herding_geometry::Circle circle(const YAML::Node& n, const std::string& key,
                                  const std::set<std::string>& extra) const {
    std::set<std::string> allowed{"x_m", "y_m", "radius_m"};
    allowed.insert(extra.begin(), extra.end());
    map_keys(n, key, allowed);
    herding_geometry::Circle c;
    for (const char* k : {"x_m", "y_m", "radius_m"}) {
      if (!n[k]) fail(n, key + "." + k, "missing");
    }
    number(n, key, "x_m", &c.x_m);
    number(n, key, "y_m", &c.y_m);
    positive(n, key, "radius_m", &c.radius_m);
    return c;
  }

  void parse_arena(const YAML::Node& n, herding_geometry::ArenaConfig* a) const {
    map_keys(n, "arena",
             {"x_min_m", "x_max_m", "y_min_m", "y_max_m", "wall_height_m", "wall_thickness_m",
              "corner_triangle_m", "safety_zone", "obstacles"});
    number(n, "arena", "x_min_m", &a->x_min_m);
    number(n, "arena", "x_max_m", &a->x_max_m);
    number(n, "arena", "y_min_m", &a->y_min_m);
    number(n, "arena", "y_max_m", &a->y_max_m);
    if (!(a->x_min_m < a->x_max_m)) fail(n, "arena.x_max_m", "must be > arena.x_min_m");
    if (!(a->y_min_m < a->y_max_m)) fail(n, "arena.y_max_m", "must be > arena.y_min_m");
    positive(n, "arena", "wall_height_m", &a->wall_height_m);
    positive(n, "arena", "wall_thickness_m", &a->wall_thickness_m);
    non_negative(n, "arena", "corner_triangle_m", &a->corner_triangle_m);
    if (auto z = n["safety_zone"]) a->safety_zone = circle(z, "arena.safety_zone", {});
    if (auto obs = n["obstacles"]) {
      if (!obs.IsSequence()) fail(obs, "arena.obstacles", "expected a list");
      a->obstacles.clear();
      for (std::size_t i = 0; i < obs.size(); ++i) {
        const std::string key = "arena.obstacles[" + std::to_string(i) + "]";
        herding_geometry::Obstacle o;
        o.circle = circle(obs[i], key, {"height_m"});
        positive(obs[i], key, "height_m", &o.height_m);
        a->obstacles.push_back(o);
      }
    }
    try {
      herding_geometry::Arena check(*a);
    } catch (const std::invalid_argument& e) {
      fail(n, "arena", e.what());
    }
  }
};

}  // namespace

WorldConfig parse_world_config(const std::string& yaml_text, const std::string& source_name,
                               const std::string& base_dir) {
  return Parser(source_name, base_dir).parse(yaml_text);
}

WorldConfig load_world_config(const std::string& path) {
  const TextFile file = read_text_file(path, "world configuration");
  return parse_world_config(file.text, path, file.dir);
}

}  // namespace ode_world
