#include "herding_scenario/scenario.hpp"

#include "herding_scenario/episode_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "herding_config/document.hpp"
#include "herding_config/map_schema.hpp"
#include "herding_config/utf8.hpp"
#include "immune_core/parameters.hpp"
#include "immune_core/plugin_loader.hpp"
#include "immune_core/registry.hpp"
#include "immune_core/strategy.hpp"
#include "ode_world/robot_model.hpp"

namespace herding_scenario {

const char* to_string(EventKind kind) {
  switch (kind) {
    case EventKind::kFail:
      return "fail";
    case EventKind::kRevive:
      return "revive";
    case EventKind::kSpawn:
      return "spawn";
    case EventKind::kDespawn:
      return "despawn";
    case EventKind::kCommLoss:
      return "comm_loss";
    case EventKind::kSensorNoise:
      return "sensor_noise";
    case EventKind::kKillAgent:
      return "kill_agent";
  }
  return "?";
}

BehaviourSpec TeamSpec::behaviour(const std::string& override_name) const {
  BehaviourSpec b;
  b.name = override_name.empty() ? strategy : override_name;
  const auto it = params.find(b.name);
  if (it != params.end()) b.params = it->second;
  return b;
}

std::string Scenario::base_dir() const {
  const std::filesystem::path dir = std::filesystem::path(source).parent_path();
  auto base =
      std::filesystem::absolute(dir.empty() ? std::filesystem::path(".") : dir).lexically_normal();
  if (base.filename().empty()) base = base.parent_path();  // "/a/b/" (from "/a/b/.") -> "/a/b"
  return base.string();
}

std::string Scenario::robot_urdf_path() const {
  if (robot_urdf.empty()) return "";
  const std::filesystem::path urdf(robot_urdf);
  return urdf.is_relative() ? (std::filesystem::path(base_dir()) / urdf).string() : robot_urdf;
}

std::vector<const RobotSpec*> Scenario::dogs_list() const {
  std::vector<const RobotSpec*> out;
  for (const auto& r : robots)
    if (r.role == Role::kDog) out.push_back(&r);
  return out;
}
std::vector<const RobotSpec*> Scenario::sheep_list() const {
  std::vector<const RobotSpec*> out;
  for (const auto& r : robots)
    if (r.role == Role::kSheep) out.push_back(&r);
  return out;
}
const RobotSpec* Scenario::find(std::uint32_t id) const {
  for (const auto& r : robots)
    if (r.id == id) return &r;
  return nullptr;
}

namespace {

using herding_config::MapSchema;
using herding_config::Node;
using herding_config::Range;

constexpr double kBig = 1e9;
constexpr std::uint64_t kMaxId = 4294967295u;
// What an episode can run (issue 28): physics steps per control tick (10 ms of physics at
// 1 MHz per tick of 100 Hz control), a day of simulated time, and 1e7 ticks (~2 GB of
// trajectory rows for two robots).
constexpr double kMaxPhysicsStepsPerTick = 10000;
constexpr double kMaxTimeLimitS = 86400;
constexpr double kMaxEpisodeTicks = 1e7;

// snprintf into a string, for messages with numbers.
template <typename... Args>
std::string format(const char* f, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), f, args...);
  return buf;
}
const std::vector<std::pair<std::string, Role>> kRoles = {{"dog", Role::kDog},
                                                          {"sheep", Role::kSheep}};

Pose read_pose(const Node& n) {
  Pose p;
  MapSchema(n)
      .real("x_m", &p.x_m)
      .required()
      .real("y_m", &p.y_m)
      .required()
      .real("yaw_rad", &p.yaw_rad, Range::between(-2 * M_PI, 2 * M_PI))
      .read();
  return p;
}

Region read_region(const Node& n) {
  Region g;
  MapSchema(n)
      .real("x_min_m", &g.x_min_m)
      .required()
      .real("x_max_m", &g.x_max_m)
      .required()
      .real("y_min_m", &g.y_min_m)
      .required()
      .real("y_max_m", &g.y_max_m)
      .required()
      .read();
  if (g.x_max_m <= g.x_min_m) n.fail_at("x_max_m", "must be > x_min_m");
  if (g.y_max_m <= g.y_min_m) n.fail_at("y_max_m", "must be > y_min_m");
  return g;
}

herding_geometry::Circle read_circle(const Node& n) {
  herding_geometry::Circle c;
  MapSchema(n)
      .real("x_m", &c.x_m)
      .required()
      .real("y_m", &c.y_m)
      .required()
      .real("radius_m", &c.radius_m, Range::between(1e-6, kBig))
      .required()
      .read();
  return c;
}

// The agents' perception keys and ranges (herding_control): what the scenario accepts, the
// agent file it becomes accepts too.
herding_control::PerceptionConfig read_perception(const Node& n) {
  herding_control::PerceptionConfig p;
  MapSchema schema(n);
  herding_control::perception_keys(schema, &p).read();
  return p;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A team's strategy (dogs) or model (sheep) names and parameters, checked against immune_core's
// registry (built-ins and loaded plugins) by building each one: what the agents would do at
// start-up, done here so the error names the line and nothing starts.
class BehaviourChecker {
 public:
  explicit BehaviourChecker(bool dogs) : dogs_(dogs) {
    const auto& reg = immune_core::StrategyRegistry::instance();
    names_ = dogs ? reg.dog_strategy_names() : reg.sheep_model_names();
  }
  bool known(const std::string& name) const {
    return std::find(names_.begin(), names_.end(), name) != names_.end();
  }
  std::string unknown(const std::string& name) const {
    return std::string("no ") + (dogs_ ? "dog strategy" : "sheep model") + " named '" + name +
           "' (known: " + joined(names_) + "; a plugin's needs its library under plugins:)";
  }
  // Empty when fine, else the parameter at fault and why.
  std::optional<immune_core::ParameterError> parameters(
      const std::string& name, const std::map<std::string, double>& params) const {
    const immune_core::Parameters p(params.begin(), params.end());
    try {
      if (dogs_) {
        immune_core::make_dog_strategy(name, p);
      } else {
        immune_core::make_sheep_model(name, p);
      }
    } catch (const immune_core::ParameterError& e) {
      return e;
    }
    return std::nullopt;
  }

 private:
  bool dogs_;
  std::vector<std::string> names_;
};

// params: {strategy name: {parameter: value}}, each set checked by building the strategy.
void read_team_params(const Node& n, const BehaviourChecker& check, TeamSpec* t) {
  if (!n.is_map()) n.fail("expected a map of name -> {param: value}, got " + n.describe());
  for (const auto& [name, values] : n.entries()) {
    if (!check.known(name.scalar())) name.fail(check.unknown(name.scalar()));
    if (!values.is_map() && !values.is_null()) {
      values.fail("expected a map of parameter -> number, got " + values.describe());
    }
    auto& params = t->params[name.scalar()];
    params = values.parameters();
    if (const auto bad = check.parameters(name.scalar(), params)) {
      // At the parameter's own line when the error names one of them.
      if (bad->key().empty()) values.fail(bad->what());
      values.fail_at(bad->key(), bad->what());
    }
  }
}

void read_team(const Node& n, bool dogs, TeamSpec* t) {
  const BehaviourChecker check(dogs);
  MapSchema(n)
      .section(dogs ? "strategy" : "model",
               [&](const Node& v) {
                 t->strategy = v.text();
                 if (!check.known(t->strategy)) v.fail(check.unknown(t->strategy));
               })
      .section("params", [&](const Node& v) { read_team_params(v, check, t); })
      .section("perception", [&](const Node& v) { t->perception = read_perception(v); })
      .section("memory",
               [&](const Node& v) {
                 if (!dogs) v.fail("sheep keep no memory base (dogs.memory)");
               })
      .section("control",
               [&](const Node& v) {
                 MapSchema schema(v);
                 herding_control::speed_limit_keys(schema, &t->control).read();
               })
      .read();
}

// dogs: the team, and memory: {load: DIR, save: DIR} (relative to the scenario's folder).
void read_dogs(const Node& n, Scenario* s) {
  if (n.is_map() && n.has("memory")) {
    const Node& m = n.get("memory");
    auto dir = [&](const Node& v) {
      const std::filesystem::path p(v.nonempty_text());
      return (p.is_relative() ? std::filesystem::path(s->base_dir()) / p : p)
          .lexically_normal()
          .string();
    };
    MapSchema(m)
        .section("load",
                 [&](const Node& v) {
                   s->memory_load_dir = dir(v);
                   std::error_code ec;
                   if (!std::filesystem::is_directory(s->memory_load_dir, ec)) {
                     v.fail("no such folder: " + s->memory_load_dir);
                   }
                 })
        .section("save", [&](const Node& v) { s->memory_save_dir = dir(v); })
        .read();
  }
  read_team(n, true, &s->dogs);
}

// The arena's walls, as immune_core and the world check them (corner triangles aside).
bool inside_arena(const Scenario& s, double x, double y, double margin) {
  return s.arena.bounds.contains(x, y, margin);
}

void read_arena(const Node& n, Scenario* s) {
  MapSchema(n)
      .real("x_min_m", &s->arena.bounds.x_min_m)
      .real("x_max_m", &s->arena.bounds.x_max_m)
      .real("y_min_m", &s->arena.bounds.y_min_m)
      .real("y_max_m", &s->arena.bounds.y_max_m)
      .real("wall_height_m", &s->arena.wall_height_m, Range::between(0.001, 10))
      .real("wall_thickness_m", &s->arena.wall_thickness_m, Range::between(0.001, 10))
      .real("corner_triangle_m", &s->arena.corner_triangle_m, Range::between(0, 1))
      .section("obstacles", [](const Node&) {})  // below, once the bounds are known good
      .read();
  const Region& b = s->arena.bounds;
  if (b.x_max_m <= b.x_min_m) n.fail_at("x_max_m", "must be > x_min_m");
  if (b.y_max_m <= b.y_min_m) n.fail_at("y_max_m", "must be > y_min_m");
  if (!n.has("obstacles")) return;
  for (const Node& o : n.get("obstacles").items()) {
    herding_geometry::Obstacle obstacle;
    obstacle.circle = read_circle(o);
    s->arena.obstacles.push_back(obstacle);
    if (!inside_arena(*s, obstacle.circle.x_m, obstacle.circle.y_m, 0.0)) {
      o.fail("centre outside the arena");
    }
  }
}

// {x_m, y_m, radius_m}, or {region, radius_m}: a centre drawn per seed (scenario_for_seed).
void read_safety_zone(const Node& n, Scenario* s) {
  if (!n.has("region")) {
    s->arena.safety_zone = read_circle(n);
    const herding_geometry::Circle& zone = s->arena.safety_zone;
    if (!inside_arena(*s, zone.x_m, zone.y_m, zone.radius_m)) {
      n.fail("the zone reaches outside the arena (it must be a circle inside it)");
    }
    return;
  }
  Region g;
  MapSchema(n)
      .section("region", [&](const Node& v) { g = read_region(v); })
      .real("radius_m", &s->arena.safety_zone.radius_m, Range::between(1e-6, kBig))
      .required()
      .read();
  const double r = s->arena.safety_zone.radius_m;
  // Every centre the region allows must leave the whole circle inside the arena.
  if (!inside_arena(*s, g.x_min_m, g.y_min_m, r) || !inside_arena(*s, g.x_max_m, g.y_max_m, r)) {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "a zone of radius %g m centred in this region reaches outside the arena (keep "
                  "the region within x %g..%g m, y %g..%g m)",
                  r, s->arena.bounds.x_min_m + r, s->arena.bounds.x_max_m - r,
                  s->arena.bounds.y_min_m + r, s->arena.bounds.y_max_m - r);
    n.fail_at("region", buf);
  }
  s->placement.zone_region = g;
  s->arena.safety_zone.x_m = 0.5 * (g.x_min_m + g.x_max_m);  // until a seed draws it
  s->arena.safety_zone.y_m = 0.5 * (g.y_min_m + g.y_max_m);
}

// placement: the clearances random placement keeps (docs/scenarios.md).
void read_placement(const Node& n, Scenario* s) {
  PlacementSpec& p = s->placement;
  p.line = n.line();
  MapSchema(n)
      .real("min_separation_m", &p.min_separation_m, Range::between(0, 10))
      .real("dog_sheep_separation_m", &p.dog_sheep_separation_m, Range::between(0, 10))
      .real("sheep_zone_clearance_m", &p.sheep_zone_clearance_m, Range::between(0, 10))
      .real("wall_clearance_m", &p.wall_clearance_m, Range::between(0, 10))
      .read();
  if (p.min_separation_m > 0 && p.min_separation_m < 2 * s->robot_radius_m) {
    n.fail_at("min_separation_m", "must be at least two robot radii (" +
                                      std::to_string(2 * s->robot_radius_m) +
                                      " m): robots would overlap");
  }
}

void read_robot_model(const Node& n, Scenario* s) {
  MapSchema(n)
      .text("urdf", &s->robot_urdf)
      .text("left_wheel_joint", &s->left_wheel_joint)
      .text("right_wheel_joint", &s->right_wheel_joint)
      .real("radius_m", &s->robot_radius_m, Range::between(0.001, 1))
      .choice<std::string>("dynamics", &s->robot_dynamics,
                           {{"wheeled", "wheeled"}, {"planar", "planar"}})
      .choice<std::string>("solver", &s->physics_solver, {{"exact", "exact"}, {"quick", "quick"}})
      .whole("solver_iterations", &s->solver_iterations, 1, 1000)
      .read();
  if (s->left_wheel_joint.empty() != s->right_wheel_joint.empty()) {
    n.fail_at(s->left_wheel_joint.empty() ? "right_wheel_joint" : "left_wheel_joint",
              "give both left_wheel_joint and right_wheel_joint or neither");
  }
  if (s->robot_urdf.empty()) {
    if (!s->left_wheel_joint.empty()) {
      n.fail_at("left_wheel_joint",
                "wheel joints name joints of robot_model.urdf, which is absent");
    }
    return;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s->robot_urdf_path(), ec)) {
    n.fail_at("urdf", "no such file: " + s->robot_urdf_path());
  }
  // The cap of every configuration file (herding_config::Document), before reading any of it:
  // a 62.9 MB URDF was read whole by each process before it failed (issue 28).
  const auto bytes = std::filesystem::file_size(s->robot_urdf_path(), ec);
  if (!ec && static_cast<long long>(bytes) > herding_config::Document::kMaxFileBytes) {
    n.fail_at("urdf", format("%s is %.1f MiB; a robot model may have at most %lld MiB",
                             s->robot_urdf_path().c_str(), static_cast<double>(bytes) / (1 << 20),
                             herding_config::Document::kMaxFileBytes >> 20));
  }
  // Every requirement the world has of the model, checked now: it failed only once the world
  // loaded it, after start-up (and over DDS after four processes had started).
  double footprint_m = 0.0;
  try {
    footprint_m = ode_world::RobotModel::load_file(s->robot_urdf_path(),
                                                   {s->left_wheel_joint, s->right_wheel_joint})
                      .footprint_radius_m();
  } catch (const ode_world::ModelError& e) {
    n.fail_at("urdf", e.what());
  }
  // A robot wider than the arena cannot be placed anywhere in it (a 1e6 m collision box
  // started every process before it failed).
  const herding_geometry::Rect& b = s->arena.bounds;
  const double room_m = std::min(b.x_max_m - b.x_min_m, b.y_max_m - b.y_min_m);
  if (2.0 * footprint_m > room_m) {
    n.fail_at("urdf", format("%s: the collision geometry spans %g m across (footprint radius "
                             "%g m), more than the arena's %g m",
                             s->robot_urdf_path().c_str(), 2.0 * footprint_m, footprint_m, room_m));
  }
}

// Loaded at once: the teams' strategy names may come from these libraries.
void read_plugins(const Node& n, Scenario* s) {
  for (const Node& item : n.items()) {
    std::string lib = item.nonempty_text();
    if (lib.find('/') != std::string::npos && std::filesystem::path(lib).is_relative()) {
      lib = (std::filesystem::path(s->base_dir()) / lib).lexically_normal().string();
    }
    try {
      immune_core::load_strategy_plugins({lib});
    } catch (const immune_core::PluginError& e) {
      item.fail(e.what());
    }
    s->plugins.push_back(lib);
  }
}

// A fixed start pose must be free: inside the arena, off the other robots and obstacles, and
// for a sheep outside the zone (a sheep that starts penned says nothing about herding).
void check_start_pose(const Node& n, const RobotSpec& rs, const Scenario& s) {
  const herding_geometry::Circle& zone = s.arena.safety_zone;
  const double x = rs.pose->x_m, y = rs.pose->y_m;
  const std::string robot = "robot " + std::to_string(rs.id);
  if (!inside_arena(s, x, y, s.robot_radius_m)) n.fail_at("pose", robot + " outside the arena");
  // A drawn zone keeps clear of fixed sheep itself (scenario_for_seed).
  if (rs.role == Role::kSheep && rs.present_at_start && !s.placement.zone_region &&
      std::hypot(x - zone.x_m, y - zone.y_m) <= zone.radius_m) {
    n.fail_at("pose", "sheep " + std::to_string(rs.id) + " starts inside the safety zone");
  }
  // The same clearance place_robots keeps; the world refuses overlapping spawns.
  const double min_sep = 2.0 * s.robot_radius_m;
  for (const auto& other : s.robots) {
    if (other.pose && other.present_at_start && rs.present_at_start &&
        std::hypot(other.pose->x_m - x, other.pose->y_m - y) < min_sep) {
      n.fail_at("pose", robot + " overlaps robot " + std::to_string(other.id) +
                            " (centres closer than two robot radii)");
    }
  }
  for (const auto& obstacle : s.arena.obstacles) {
    const herding_geometry::Circle& o = obstacle.circle;
    if (std::hypot(o.x_m - x, o.y_m - y) < o.radius_m + s.robot_radius_m) {
      n.fail_at("pose", robot + " overlaps an obstacle");
    }
  }
}

void add_robot(const Node& n, RobotSpec rs, Scenario* s) {
  if (rs.id == 0) n.fail_at("id", "robot id 0 is reserved (means 'none' on the bus)");
  if (s->find(rs.id)) n.fail_at("id", "duplicate robot id " + std::to_string(rs.id));
  if (rs.region && (!inside_arena(*s, rs.region->x_min_m, rs.region->y_min_m, 0.0) ||
                    !inside_arena(*s, rs.region->x_max_m, rs.region->y_max_m, 0.0))) {
    n.fail_at("region", "region reaches outside the arena");
  }
  if (rs.pose) check_start_pose(n, rs, *s);
  s->robots.push_back(std::move(rs));
}

// A name that reaches summary.json, file names and, for the scenario, the default output
// folder results/<name>: valid UTF-8 without control characters (JSON and CSV would carry
// them broken), and for a folder name no '/', "." or ".." (it must stay inside results/).
std::optional<std::string> bad_name(const std::string& name, bool folder) {
  for (std::size_t i = 0; i < name.size();) {
    const herding_config::Utf8Char ch = herding_config::utf8_char_at(name, i);
    if (!ch.valid) return "not valid UTF-8 (byte " + std::to_string(ch.bad_byte) + ")";
    if (ch.code_point < 0x20 || ch.code_point == 0x7F)
      return "a control character (byte " + std::to_string(i) + ")";
    i += ch.length;
  }
  if (folder && name.empty())
    return std::string("empty: the name is the output folder results/<name>");
  if (folder && (name == "." || name == ".." || name.find('/') != std::string::npos)) {
    return "'/', \".\" or \"..\": the name is the output folder results/<name>";
  }
  return std::nullopt;
}

// {count, first_id, role, name_prefix, region}: count robots placed at random in the region.
void read_robot_group(const Node& n, Scenario* s) {
  std::uint64_t count = 0, first = 0;
  RobotSpec rs;
  std::string prefix;
  MapSchema(n)
      .whole("count", &count, std::uint64_t{1}, std::uint64_t{10000})
      .required()
      .section("first_id",
               [&](const Node& v) { first = v.whole(std::uint64_t{1}, kMaxId - count); })
      .required()
      .section("role",
               [&](const Node& v) {
                 rs.role = v.choice(kRoles);
                 prefix = rs.role == Role::kDog ? "D" : "S";
               })
      .required()
      .text("name_prefix", &prefix)
      .section("region", [&](const Node& v) { rs.region = read_region(v); })
      .required()
      .read();
  if (const auto bad = bad_name(prefix, false)) n.fail_at("name_prefix", *bad);
  rs.line = n.line();
  for (std::uint64_t c = 0; c < count; ++c) {
    rs.id = static_cast<std::uint32_t>(first + c);
    rs.name = prefix + std::to_string(c + 1);
    add_robot(n, rs, s);
  }
}

RobotSpec read_robot(const Node& n) {
  RobotSpec rs;
  rs.line = n.line();
  bool joins_later = false;
  MapSchema(n)
      .whole("id", &rs.id)
      .required()
      .choice("role", &rs.role, kRoles)
      .required()
      .text("name", &rs.name)
      .section("pose", [&](const Node& v) { rs.pose = read_pose(v); })
      .section("region", [&](const Node& v) { rs.region = read_region(v); })
      .boolean("joins_later", &joins_later)
      .read();
  rs.present_at_start = !joins_later;
  if (const auto bad = bad_name(rs.name, false)) n.fail_at("name", *bad);
  if (rs.pose && rs.region) n.fail("give either pose or region, not both");
  if (!rs.pose && !rs.region) n.fail("missing pose or region");
  return rs;
}

// Default names are the role's letter and the robot's rank by id; results are keyed by name
// (summary.json's dogs and sheep), so two alike would merge.
void name_robots(const Node& list, Scenario* s) {
  std::sort(s->robots.begin(), s->robots.end(),
            [](const RobotSpec& a, const RobotSpec& b) { return a.id < b.id; });
  int dogs = 0, sheep = 0;
  for (auto& rs : s->robots) {
    const int n = rs.role == Role::kDog ? ++dogs : ++sheep;
    if (rs.name.empty()) rs.name = (rs.role == Role::kDog ? "D" : "S") + std::to_string(n);
  }
  std::map<std::string, const RobotSpec*> names;
  for (const auto& rs : s->robots) {
    const auto [it, fresh] = names.emplace(rs.name, &rs);
    if (!fresh) {
      throw ScenarioError(list.file(), std::max(rs.line, it->second->line), 1, "robots",
                          "robots " + std::to_string(it->second->id) + " and " +
                              std::to_string(rs.id) + " are both named '" + rs.name + "'");
    }
  }
  if (dogs == 0) list.fail("no dog");
  if (sheep == 0) list.fail("no sheep");
}

// Robots: a list of single robots and/or groups.
void read_robots(const Node& list, Scenario* s) {
  for (const Node& item : list.items(true)) {
    if (item.has("count")) {
      read_robot_group(item, s);
    } else {
      add_robot(item, read_robot(item), s);
    }
  }
  name_robots(list, s);
}

void read_clock(const Node& n, Scenario* s) {
  MapSchema(n)
      .real("physics_rate_hz", &s->physics_rate_hz, Range::between(1, 1e6))
      .real("control_rate_hz", &s->control_rate_hz, Range::between(0.1, 1e4))
      .read();
  const double ratio = s->physics_rate_hz / s->control_rate_hz;
  if (std::fabs(ratio - std::round(ratio)) > 1e-9 || ratio < 1) {
    n.fail_at("physics_rate_hz", "must be a whole multiple of control_rate_hz");
  }
  // What the world can run: 1e6 Hz physics with 0.1 Hz control passed and ended "world
  // stalled" (1e7 physics steps per tick; issue 28).
  if (ratio > kMaxPhysicsStepsPerTick) {
    n.fail_at("physics_rate_hz",
              format("%g Hz with control_rate_hz %g Hz is %g physics steps per control tick; the "
                     "world runs at most %g (a tick would outlast the stall timeout)",
                     s->physics_rate_hz, s->control_rate_hz, ratio, kMaxPhysicsStepsPerTick));
  }
}

// Durations against each other and against what the clock can run, once both sections are
// read: an episode whose success needs more than its time, or that would take days.
void check_durations(const Node& root, const Scenario& s) {
  const Node episode = root.get("episode");
  if (s.hold_time_s > s.time_limit_s) {
    episode.fail_at("hold_time_s", format("%g s is longer than time_limit_s %g s: no episode could "
                                          "succeed",
                                          s.hold_time_s, s.time_limit_s));
  }
  const double ticks = s.time_limit_s * s.control_rate_hz;
  if (ticks > kMaxEpisodeTicks) {
    episode.fail_at("time_limit_s",
                    format("%g s at control_rate_hz %g Hz is %g ticks; an episode has at most %g",
                           s.time_limit_s, s.control_rate_hz, ticks, kMaxEpisodeTicks));
  }
}

void read_episode(const Node& n, Scenario* s) {
  MapSchema(n)
      .real("time_limit_s", &s->time_limit_s, Range::between(0.01, kMaxTimeLimitS))
      .required()
      .real("hold_time_s", &s->hold_time_s, Range::between(0, kMaxTimeLimitS))
      .real("border_margin_m", &s->border_margin_m, Range::between(0, 1))
      .choice<std::string>("engine", &s->engine, {{"ode", "ode"}, {"point", "point"}})
      .boolean("pen_sheep", &s->pen_sheep)
      .real("start_jitter_m", &s->start_jitter_m, Range::between(0, 1))
      .read();
}

// An event's keys depend on its action: a robot for fail/revive/spawn/despawn, a window for
// comm_loss and sensor_noise.
EventSpec read_event(const Node& n, const Scenario& s) {
  static const std::vector<std::pair<std::string, EventKind>> kKinds = {
      {"fail", EventKind::kFail},           {"revive", EventKind::kRevive},
      {"spawn", EventKind::kSpawn},         {"despawn", EventKind::kDespawn},
      {"comm_loss", EventKind::kCommLoss},  {"sensor_noise", EventKind::kSensorNoise},
      {"kill_agent", EventKind::kKillAgent}};
  EventSpec e;
  e.line = n.line();
  MapSchema schema(n);
  schema.real("at_s", &e.at_s, Range::between(0, s.time_limit_s))
      .required()
      .choice("action", &e.kind, kKinds)
      .required();
  // The action decides which other keys are known: read it first.
  if (!n.has("action")) n.fail_at("action", "missing (required)");
  e.kind = n.get("action").choice(kKinds);
  herding_control::FaultWindow window;  // sensor_noise: the agents' perception keys
  switch (e.kind) {
    case EventKind::kCommLoss:
      schema.real("duration_s", &e.duration_s, Range::between(1e-6, kMaxTimeLimitS)).required();
      schema.real("drop_rate", &e.drop_rate, Range::between(0, 1)).required();
      break;
    case EventKind::kSensorNoise:
      schema.real("duration_s", &e.duration_s, Range::between(1e-6, kMaxTimeLimitS)).required();
      herding_control::perception_keys(schema, &window.perception);
      break;
    default:
      schema.whole("robot", &e.robot_id, std::uint32_t{1}).required();
  }
  schema.read();
  herding_control::mark_perception_overrides(n, &window);
  const auto& p = window.perception;
  if (window.has_detection_range) e.detection_range_m = p.detection_range_m;
  if (window.has_bearing_noise) e.bearing_noise_std_rad = p.bearing_noise_std_rad;
  if (window.has_distance_noise) e.distance_noise_std_m = p.distance_noise_std_m;
  if (window.has_dropout) e.dropout_probability = p.dropout_probability;
  if (e.kind == EventKind::kSensorNoise && !e.detection_range_m && !e.bearing_noise_std_rad &&
      !e.distance_noise_std_m && !e.dropout_probability) {
    n.fail("sensor_noise changes nothing (give a perception value)");
  }
  if (e.robot_id != 0) {
    const RobotSpec* target = s.find(e.robot_id);
    if (!target) n.fail_at("robot", "no robot with id " + std::to_string(e.robot_id));
    if (e.kind == EventKind::kSpawn && target->present_at_start) {
      n.fail_at("robot", "robot " + std::to_string(e.robot_id) +
                             " is present at start (mark it joins_later: true)");
    }
  }
  return e;
}

void read_events(const Node& list, Scenario* s) {
  for (const Node& item : list.items()) s->events.push_back(read_event(item, *s));
  std::stable_sort(s->events.begin(), s->events.end(),
                   [](const EventSpec& a, const EventSpec& b) { return a.at_s < b.at_s; });
}

void check_spawns(const Scenario& s) {
  for (const auto& rs : s.robots) {
    if (rs.present_at_start) continue;
    const bool spawned = std::any_of(s.events.begin(), s.events.end(), [&](const EventSpec& e) {
      return e.kind == EventKind::kSpawn && e.robot_id == rs.id;
    });
    if (!spawned) {
      throw ScenarioError(s.source, rs.line, 1, "robots",
                          "robot " + std::to_string(rs.id) + " joins_later but no spawn event");
    }
  }
}

// A sheep model reacts to dogs within some distance it must perceive (the paper sheep's
// flee_radius_m, Stroembom's r_s_m): a sensor range below it would silently shrink it. The
// model says what it needs (SheepModel::sensing_need), built through the registry with the
// scenario's parameters.
void check_sheep_sensing(const Node& root, const Scenario& s) {
  if (!root.has("sheep")) return;
  const Node& sheep = root.get("sheep");
  if (!sheep.has("perception") || !sheep.get("perception").has("detection_range_m")) return;
  const auto b = s.sheep.behaviour();
  const auto need =
      immune_core::make_sheep_model(b.name, {b.params.begin(), b.params.end()})->sensing_need();
  if (s.sheep.perception.detection_range_m < need.range_m) {
    sheep.get("perception")
        .fail_at("detection_range_m",
                 "the sheep's sensor range (" +
                     std::to_string(s.sheep.perception.detection_range_m) +
                     " m) is below the distance its model reacts to dogs at (sheep.params." +
                     b.name + "." + need.parameter + " = " + std::to_string(need.range_m) +
                     " m, its flee radius): it could not see every dog it should flee");
  }
}

// The scenario file's schema; sections are read in this order, each from what came before.
Scenario read_scenario(const herding_config::Document& doc) {
  const Node& root = doc.root();
  if (root.is_null()) throw ScenarioError(doc.file(), 1, 1, "", "empty scenario file");
  Scenario s;
  s.source = doc.file();
  s.dogs.strategy = "immune";
  s.sheep.strategy = "paper";
  int version = 1;
  MapSchema(root)
      .whole("format_version", &version, 1, 1)
      .required()
      .text("name", &s.name)
      .required()
      .text("description", &s.description)
      .whole("seed", &s.seed, std::uint64_t{0}, kMaxId)
      .section("arena", [&](const Node& n) { read_arena(n, &s); })
      .section("safety_zone", [&](const Node& n) { read_safety_zone(n, &s); })
      .required()
      .section("robot_model", [&](const Node& n) { read_robot_model(n, &s); })
      .section("placement", [&](const Node& n) { read_placement(n, &s); })
      .section("plugins", [&](const Node& n) { read_plugins(n, &s); })
      .section("robots", [&](const Node& n) { read_robots(n, &s); })
      .required()
      .section("dogs", [&](const Node& n) { read_dogs(n, &s); })
      .section("sheep", [&](const Node& n) { read_team(n, false, &s.sheep); })
      .section("clock", [&](const Node& n) { read_clock(n, &s); })
      .section("episode", [&](const Node& n) { read_episode(n, &s); })
      .required()
      .section("events", [&](const Node& n) { read_events(n, &s); })
      .read();
  if (const auto bad = bad_name(s.name, true)) root.fail_at("name", *bad);
  check_durations(root, s);
  check_spawns(s);
  check_sheep_sensing(root, s);
  return s;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  return read_scenario(herding_config::Document::parse(yaml_text, source_name));
}

void check_dog_strategy(const Scenario& s, const std::string& name, const std::string& option) {
  const BehaviourChecker check(true);
  if (!check.known(name)) throw StrategyChoiceError(option + ": " + check.unknown(name));
  const BehaviourSpec b = s.dogs.behaviour(name);
  if (const auto bad = check.parameters(name, b.params)) {
    throw StrategyChoiceError(option + " " + name + ": " + s.source + ": dogs.params." + name +
                              ": " + bad->what());
  }
}

Scenario load_scenario(const std::string& path) {
  return read_scenario(herding_config::Document::load(path, "scenario file"));
}

}  // namespace herding_scenario
