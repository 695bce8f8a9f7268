#include "experiment_runner/scenario.hpp"

#include "immune_core/parameters.hpp"
#include "immune_core/plugin_loader.hpp"
#include "immune_core/registry.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>

namespace experiment_runner {

ScenarioError::ScenarioError(const std::string& file, int line, int column, const std::string& key,
                             const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         (key.empty() ? "" : key + ": ") + message),
      file_(file),
      line_(line),
      key_(key) {}

const char* to_string(Role role) { return role == Role::kDog ? "dog" : "sheep"; }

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

// A YAML map read strictly: each key is consumed once by a typed getter; finish() rejects the
// keys nobody asked for.
class MapReader {
 public:
  MapReader(const std::string& file, const YAML::Node& node, std::string path)
      : file_(file), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) fail(node, path_, "expected a map");
    // yaml-cpp keeps both entries of a repeated key and lookups see the first: reject it.
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) fail(kv.first, key(k), "key given twice in this map");
    }
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& message) const {
    const auto m = n.Mark();
    throw ScenarioError(file_, m.line + 1, m.column + 1, key, message);
  }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  bool has(const std::string& k) const { return static_cast<bool>(node_[k]); }
  YAML::Node get(const std::string& k, bool required) {
    used_.insert(k);
    YAML::Node n = node_[k];
    if (!n && required) fail(node_, key(k), "missing (required)");
    return n;
  }
  double real(const std::string& k, bool required, double fallback, double lo, double hi) {
    const YAML::Node n = get(k, required);
    if (!n) return fallback;
    return as_real(n, key(k), lo, hi);
  }
  double as_real(const YAML::Node& n, const std::string& k, double lo, double hi) const {
    if (!n.IsScalar()) fail(n, k, "expected a number");
    double v = 0.0;
    try {
      std::size_t pos = 0;
      v = std::stod(n.Scalar(), &pos);
      if (pos != n.Scalar().size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      fail(n, k, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(n, k, "expected a finite number");
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "value " << v << " outside [" << lo << ", " << hi << "]";
      fail(n, k, os.str());
    }
    return v;
  }
  std::uint64_t whole(const std::string& k, bool required, std::uint64_t fallback, double lo,
                      double hi) {
    const YAML::Node n = get(k, required);
    if (!n) return fallback;
    const double v = as_real(n, key(k), lo, hi);
    if (std::floor(v) != v) fail(n, key(k), "expected a whole number");
    return static_cast<std::uint64_t>(v);
  }
  std::string text(const std::string& k, bool required, const std::string& fallback) {
    const YAML::Node n = get(k, required);
    if (!n) return fallback;
    if (!n.IsScalar()) fail(n, key(k), "expected a string");
    return n.Scalar();
  }
  bool boolean(const std::string& k, bool fallback) {
    const YAML::Node n = get(k, false);
    if (!n) return fallback;
    if (!n.IsScalar() || (n.Scalar() != "true" && n.Scalar() != "false")) {
      fail(n, key(k), "expected true or false");
    }
    return n.Scalar() == "true";
  }
  void finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (!used_.count(k)) {
        std::string known;
        for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
        fail(kv.first, key(k), "unknown key (known here: " + known + ")");
      }
    }
  }
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

constexpr double kBig = 1e9;

Pose read_pose(MapReader& parent, const std::string& k, const YAML::Node& n) {
  MapReader r(parent.file(), n, parent.key(k));
  Pose p;
  p.x_m = r.real("x_m", true, 0, -kBig, kBig);
  p.y_m = r.real("y_m", true, 0, -kBig, kBig);
  p.yaw_rad = r.real("yaw_rad", false, 0, -2 * M_PI, 2 * M_PI);
  r.finish();
  return p;
}

Region read_region(MapReader& parent, const std::string& k, const YAML::Node& n) {
  MapReader r(parent.file(), n, parent.key(k));
  Region g;
  g.x_min_m = r.real("x_min_m", true, 0, -kBig, kBig);
  g.x_max_m = r.real("x_max_m", true, 0, -kBig, kBig);
  g.y_min_m = r.real("y_min_m", true, 0, -kBig, kBig);
  g.y_max_m = r.real("y_max_m", true, 0, -kBig, kBig);
  if (g.x_max_m <= g.x_min_m) r.fail(n, parent.key(k) + ".x_max_m", "must be > x_min_m");
  if (g.y_max_m <= g.y_min_m) r.fail(n, parent.key(k) + ".y_max_m", "must be > y_min_m");
  r.finish();
  return g;
}

CircleSpec read_circle(const std::string& file, const YAML::Node& n, const std::string& path) {
  MapReader r(file, n, path);
  CircleSpec c;
  c.x_m = r.real("x_m", true, 0, -kBig, kBig);
  c.y_m = r.real("y_m", true, 0, -kBig, kBig);
  c.radius_m = r.real("radius_m", true, 0, 1e-6, kBig);
  r.finish();
  return c;
}

Role read_role(MapReader& r, const std::string& k) {
  const YAML::Node n = r.get(k, true);
  if (!n.IsScalar() || (n.Scalar() != "dog" && n.Scalar() != "sheep")) {
    r.fail(n, r.key(k), "expected 'dog' or 'sheep'");
  }
  return n.Scalar() == "dog" ? Role::kDog : Role::kSheep;
}

PerceptionSpec read_perception(MapReader& parent, const YAML::Node& n, const std::string& k) {
  MapReader r(parent.file(), n, parent.key(k));
  PerceptionSpec p;
  p.detection_range_m = r.real("detection_range_m", false, p.detection_range_m, 0.0, kBig);
  p.bearing_noise_std_rad = r.real("bearing_noise_std_rad", false, 0.0, 0.0, M_PI);
  p.distance_noise_std_m = r.real("distance_noise_std_m", false, 0.0, 0.0, kBig);
  p.dropout_probability = r.real("dropout_probability", false, 0.0, 0.0, 1.0);
  r.finish();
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

TeamSpec read_team(MapReader& root, const std::string& k, const std::string& name_key,
                   const std::string& fallback) {
  const BehaviourChecker check(k == "dogs");
  TeamSpec t;
  t.strategy = fallback;
  const YAML::Node n = root.get(k, false);
  if (!n) return t;
  MapReader r(root.file(), n, k);
  t.strategy = r.text(name_key, false, fallback);
  if (!check.known(t.strategy))
    r.fail(r.node()[name_key], r.key(name_key), check.unknown(t.strategy));
  if (const YAML::Node p = r.get("params", false)) {
    if (!p.IsMap()) r.fail(p, r.key("params"), "expected a map of name -> {param: value}");
    std::set<std::string> seen;
    for (const auto& kv : p) {
      const std::string sname = kv.first.Scalar();
      const std::string sk = r.key("params." + sname);
      if (!seen.insert(sname).second) r.fail(kv.first, sk, "key given twice in this map");
      if (!check.known(sname)) r.fail(kv.first, sk, check.unknown(sname));
      if (!kv.second.IsMap() && !kv.second.IsNull()) {
        r.fail(kv.second, sk, "expected a map of parameter -> number");
      }
      auto& dst = t.params[sname];
      if (kv.second.IsNull()) continue;
      for (const auto& pv : kv.second) {
        const std::string pk = sk + "." + pv.first.Scalar();
        if (dst.count(pv.first.Scalar())) r.fail(pv.first, pk, "key given twice in this map");
        if (pv.second.IsScalar() &&
            (pv.second.Scalar() == "true" || pv.second.Scalar() == "false")) {
          dst[pv.first.Scalar()] = pv.second.Scalar() == "true" ? 1.0 : 0.0;
        } else {
          dst[pv.first.Scalar()] = r.as_real(pv.second, pk, -kBig, kBig);
        }
      }
      if (const auto bad = check.parameters(sname, dst)) {
        // Point at the parameter's own line when the error names one of them.
        YAML::Node at = kv.second;
        for (const auto& pv : kv.second) {
          if (pv.first.Scalar() == bad->key()) at = pv.first;
        }
        r.fail(at, bad->key().empty() ? sk : sk + "." + bad->key(), bad->what());
      }
    }
  }
  if (const YAML::Node p = r.get("perception", false))
    t.perception = read_perception(r, p, "perception");
  if (const YAML::Node c = r.get("control", false)) {
    MapReader cr(root.file(), c, r.key("control"));
    t.control.max_linear_mps =
        cr.real("max_linear_mps", false, t.control.max_linear_mps, 1e-6, 100);
    t.control.max_angular_radps =
        cr.real("max_angular_radps", false, t.control.max_angular_radps, 1e-6, 1000);
    cr.finish();
  }
  r.finish();
  return t;
}

bool inside_arena(const Scenario& s, double x, double y, double margin) {
  return x - margin >= s.x_min_m && x + margin <= s.x_max_m && y - margin >= s.y_min_m &&
         y + margin <= s.y_max_m;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source_name, e.mark.line + 1, e.mark.column + 1, "",
                        "not valid YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw ScenarioError(source_name, 1, 1, "", "empty scenario file");
  Scenario s;
  s.source = source_name;
  MapReader r(source_name, root, "");
  const auto version = r.whole("format_version", true, 1, 1, 1);
  (void)version;
  s.name = r.text("name", true, "");
  s.description = r.text("description", false, "");
  s.seed = r.whole("seed", false, 1, 0, 4294967295.0);

  if (const YAML::Node a = r.get("arena", false)) {
    MapReader ar(source_name, a, "arena");
    s.x_min_m = ar.real("x_min_m", false, s.x_min_m, -kBig, kBig);
    s.x_max_m = ar.real("x_max_m", false, s.x_max_m, -kBig, kBig);
    s.y_min_m = ar.real("y_min_m", false, s.y_min_m, -kBig, kBig);
    s.y_max_m = ar.real("y_max_m", false, s.y_max_m, -kBig, kBig);
    if (s.x_max_m <= s.x_min_m) ar.fail(a, "arena.x_max_m", "must be > x_min_m");
    if (s.y_max_m <= s.y_min_m) ar.fail(a, "arena.y_max_m", "must be > y_min_m");
    s.wall_height_m = ar.real("wall_height_m", false, s.wall_height_m, 0.001, 10);
    s.wall_thickness_m = ar.real("wall_thickness_m", false, s.wall_thickness_m, 0.001, 10);
    s.corner_triangle_m = ar.real("corner_triangle_m", false, s.corner_triangle_m, 0.0, 1.0);
    if (const YAML::Node o = ar.get("obstacles", false)) {
      if (!o.IsSequence()) ar.fail(o, "arena.obstacles", "expected a list");
      for (std::size_t i = 0; i < o.size(); ++i) {
        const std::string k = "arena.obstacles[" + std::to_string(i) + "]";
        const auto c = read_circle(source_name, o[i], k);
        if (!inside_arena(s, c.x_m, c.y_m, 0.0)) ar.fail(o[i], k, "centre outside the arena");
        s.obstacles.push_back(c);
      }
    }
    ar.finish();
  }
  {
    const YAML::Node z = r.get("safety_zone", true);
    s.zone = read_circle(source_name, z, "safety_zone");
    if (!inside_arena(s, s.zone.x_m, s.zone.y_m, s.zone.radius_m)) {
      r.fail(z, "safety_zone",
             "the zone reaches outside the arena (it must be a circle inside it)");
    }
  }
  if (const YAML::Node m = r.get("robot_model", false)) {
    MapReader mr(source_name, m, "robot_model");
    s.robot_urdf = mr.text("urdf", false, "");
    s.robot_radius_m = mr.real("radius_m", false, s.robot_radius_m, 0.001, 1.0);
    if (!s.robot_urdf.empty()) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(s.robot_urdf_path(), ec)) {
        mr.fail(m["urdf"], "robot_model.urdf", "no such file: " + s.robot_urdf_path());
      }
    }
    mr.finish();
  }
  // Before the teams: their strategy names may come from these libraries.
  if (const YAML::Node pl = r.get("plugins", false)) {
    if (!pl.IsSequence()) r.fail(pl, "plugins", "expected a list of shared libraries");
    for (std::size_t i = 0; i < pl.size(); ++i) {
      const std::string k = "plugins[" + std::to_string(i) + "]";
      if (!pl[i].IsScalar() || pl[i].Scalar().empty()) {
        r.fail(pl[i], k, "expected a library path or file name");
      }
      std::string lib = pl[i].Scalar();
      if (lib.find('/') != std::string::npos && std::filesystem::path(lib).is_relative()) {
        lib = (std::filesystem::path(s.base_dir()) / lib).lexically_normal().string();
      }
      try {
        immune_core::load_strategy_plugins({lib});
      } catch (const immune_core::PluginError& e) {
        r.fail(pl[i], k, e.what());
      }
      s.plugins.push_back(lib);
    }
  }

  // Robots: a list of single robots and/or groups.
  std::set<std::uint32_t> ids;
  auto add_robot = [&](RobotSpec rs, const YAML::Node& n, const std::string& k) {
    if (rs.id == 0) r.fail(n, k + ".id", "robot id 0 is reserved (means 'none' on the bus)");
    if (!ids.insert(rs.id).second)
      r.fail(n, k + ".id", "duplicate robot id " + std::to_string(rs.id));
    if (rs.pose && !inside_arena(s, rs.pose->x_m, rs.pose->y_m, s.robot_radius_m)) {
      r.fail(n, k + ".pose", "robot " + std::to_string(rs.id) + " outside the arena");
    }
    if (rs.region && (!inside_arena(s, rs.region->x_min_m, rs.region->y_min_m, 0.0) ||
                      !inside_arena(s, rs.region->x_max_m, rs.region->y_max_m, 0.0))) {
      r.fail(n, k + ".region", "region reaches outside the arena");
    }
    if (rs.pose) {
      const double x = rs.pose->x_m, y = rs.pose->y_m;
      // A sheep that starts penned makes the episode say nothing about herding.
      if (rs.role == Role::kSheep && rs.present_at_start &&
          std::hypot(x - s.zone.x_m, y - s.zone.y_m) <= s.zone.radius_m) {
        r.fail(n, k + ".pose", "sheep " + std::to_string(rs.id) + " starts inside the safety zone");
      }
      // The same clearance place_robots keeps; the world refuses overlapping spawns.
      const double min_sep = 2.0 * s.robot_radius_m;
      for (const auto& other : s.robots) {
        if (other.pose && other.present_at_start && rs.present_at_start &&
            std::hypot(other.pose->x_m - x, other.pose->y_m - y) < min_sep) {
          r.fail(n, k + ".pose",
                 "robot " + std::to_string(rs.id) + " overlaps robot " + std::to_string(other.id) +
                     " (centres closer than two robot radii)");
        }
      }
      for (const auto& o : s.obstacles) {
        if (std::hypot(o.x_m - x, o.y_m - y) < o.radius_m + s.robot_radius_m) {
          r.fail(n, k + ".pose", "robot " + std::to_string(rs.id) + " overlaps an obstacle");
        }
      }
    }
    s.robots.push_back(std::move(rs));
  };
  {
    const YAML::Node list = r.get("robots", true);
    if (!list.IsSequence() || list.size() == 0) r.fail(list, "robots", "expected a non-empty list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string k = "robots[" + std::to_string(i) + "]";
      MapReader rr(source_name, list[i], k);
      if (rr.has("count")) {
        const auto count = rr.whole("count", true, 0, 1, 10000);
        const auto first =  // count <= 10000, exact in a double
            rr.whole("first_id", true, 0, 1, 4294967295.0 - static_cast<double>(count));
        const Role role = read_role(rr, "role");
        const std::string prefix = rr.text("name_prefix", false, role == Role::kDog ? "D" : "S");
        const Region region = read_region(rr, "region", rr.get("region", true));
        rr.finish();
        for (std::uint64_t c = 0; c < count; ++c) {
          RobotSpec rs;
          rs.id = static_cast<std::uint32_t>(first + c);
          rs.role = role;
          rs.name = prefix + std::to_string(c + 1);
          rs.region = region;
          rs.line = list[i].Mark().line + 1;
          add_robot(rs, list[i], k);
        }
        continue;
      }
      RobotSpec rs;
      rs.line = list[i].Mark().line + 1;
      rs.id = static_cast<std::uint32_t>(rr.whole("id", true, 0, 0, 4294967295.0));
      rs.role = read_role(rr, "role");
      rs.name = rr.text("name", false, "");
      if (const YAML::Node p = rr.get("pose", false)) rs.pose = read_pose(rr, "pose", p);
      if (const YAML::Node g = rr.get("region", false)) rs.region = read_region(rr, "region", g);
      rs.present_at_start = !rr.boolean("joins_later", false);
      if (rs.pose && rs.region) rr.fail(list[i], k, "give either pose or region, not both");
      if (!rs.pose && !rs.region) rr.fail(list[i], k, "missing pose or region");
      rr.finish();
      add_robot(rs, list[i], k);
    }
    std::sort(s.robots.begin(), s.robots.end(),
              [](const RobotSpec& a, const RobotSpec& b) { return a.id < b.id; });
    int dn = 0, sn = 0;
    for (auto& rs : s.robots) {
      const int n = rs.role == Role::kDog ? ++dn : ++sn;
      if (rs.name.empty()) rs.name = (rs.role == Role::kDog ? "D" : "S") + std::to_string(n);
    }
    // Results are keyed by name (summary.json's dogs and sheep): two alike would merge.
    std::map<std::string, const RobotSpec*> names;
    for (const auto& rs : s.robots) {
      const auto [it, fresh] = names.emplace(rs.name, &rs);
      if (!fresh) {
        throw ScenarioError(source_name, std::max(rs.line, it->second->line), 1, "robots",
                            "robots " + std::to_string(it->second->id) + " and " +
                                std::to_string(rs.id) + " are both named '" + rs.name + "'");
      }
    }
    if (dn == 0) r.fail(list, "robots", "no dog");
    if (sn == 0) r.fail(list, "robots", "no sheep");
  }
  s.dogs = read_team(r, "dogs", "strategy", "immune");
  s.sheep = read_team(r, "sheep", "model", "paper");

  if (const YAML::Node c = r.get("clock", false)) {
    MapReader cr(source_name, c, "clock");
    s.physics_rate_hz = cr.real("physics_rate_hz", false, s.physics_rate_hz, 1.0, 1e6);
    s.control_rate_hz = cr.real("control_rate_hz", false, s.control_rate_hz, 0.1, 1e4);
    const double ratio = s.physics_rate_hz / s.control_rate_hz;
    if (std::fabs(ratio - std::round(ratio)) > 1e-9 || ratio < 1) {
      cr.fail(c, "clock.physics_rate_hz", "must be a whole multiple of control_rate_hz");
    }
    cr.finish();
  }
  {
    const YAML::Node e = r.get("episode", true);
    MapReader er(source_name, e, "episode");
    s.time_limit_s = er.real("time_limit_s", true, 0, 0.01, 1e6);
    s.hold_time_s = er.real("hold_time_s", false, s.hold_time_s, 0.0, 1e6);
    s.border_margin_m = er.real("border_margin_m", false, s.border_margin_m, 0.0, 1.0);
    s.engine = er.text("engine", false, s.engine);
    if (s.engine != "ode" && s.engine != "point") {
      er.fail(er.get("engine", false), "episode.engine", "expected 'ode' or 'point'");
    }
    s.pen_sheep = er.boolean("pen_sheep", false);
    s.start_jitter_m = er.real("start_jitter_m", false, 0.0, 0.0, 1.0);
    er.finish();
  }
  if (const YAML::Node ev = r.get("events", false)) {
    if (!ev.IsSequence()) r.fail(ev, "events", "expected a list");
    for (std::size_t i = 0; i < ev.size(); ++i) {
      const std::string k = "events[" + std::to_string(i) + "]";
      MapReader er(source_name, ev[i], k);
      EventSpec e;
      e.line = ev[i].Mark().line + 1;
      e.at_s = er.real("at_s", true, 0, 0.0, s.time_limit_s);
      const YAML::Node a = er.get("action", true);
      const std::string action = a.IsScalar() ? a.Scalar() : "";
      static const std::map<std::string, EventKind> kKinds = {
          {"fail", EventKind::kFail},          {"revive", EventKind::kRevive},
          {"spawn", EventKind::kSpawn},        {"despawn", EventKind::kDespawn},
          {"comm_loss", EventKind::kCommLoss}, {"sensor_noise", EventKind::kSensorNoise}};
      const auto it = kKinds.find(action);
      if (it == kKinds.end()) {
        er.fail(a, k + ".action",
                "expected one of fail, revive, spawn, despawn, comm_loss, sensor_noise");
      }
      e.kind = it->second;
      if (e.kind == EventKind::kCommLoss || e.kind == EventKind::kSensorNoise) {
        e.duration_s = er.real("duration_s", true, 0, 1e-6, 1e6);
        if (e.kind == EventKind::kCommLoss) {
          e.drop_rate = er.real("drop_rate", true, 0, 0.0, 1.0);
        } else {
          if (er.has("detection_range_m"))
            e.detection_range_m = er.real("detection_range_m", true, 0, 0, kBig);
          if (er.has("bearing_noise_std_rad"))
            e.bearing_noise_std_rad = er.real("bearing_noise_std_rad", true, 0, 0, M_PI);
          if (er.has("distance_noise_std_m"))
            e.distance_noise_std_m = er.real("distance_noise_std_m", true, 0, 0, kBig);
          if (er.has("dropout_probability"))
            e.dropout_probability = er.real("dropout_probability", true, 0, 0, 1);
          if (!e.detection_range_m && !e.bearing_noise_std_rad && !e.distance_noise_std_m &&
              !e.dropout_probability) {
            er.fail(ev[i], k, "sensor_noise changes nothing (give a perception value)");
          }
        }
      } else {
        const YAML::Node rn = er.get("robot", true);
        e.robot_id = static_cast<std::uint32_t>(er.whole("robot", true, 0, 1, 4294967295.0));
        const RobotSpec* target = s.find(e.robot_id);
        if (!target) er.fail(rn, k + ".robot", "no robot with id " + std::to_string(e.robot_id));
        if (e.kind == EventKind::kSpawn && target->present_at_start) {
          er.fail(rn, k + ".robot",
                  "robot " + std::to_string(e.robot_id) +
                      " is present at start (mark it joins_later: true)");
        }
      }
      er.finish();
      s.events.push_back(e);
    }
    std::stable_sort(s.events.begin(), s.events.end(),
                     [](const EventSpec& a, const EventSpec& b) { return a.at_s < b.at_s; });
  }
  for (const auto& rs : s.robots) {
    if (rs.present_at_start) continue;
    const bool spawned = std::any_of(s.events.begin(), s.events.end(), [&](const EventSpec& e) {
      return e.kind == EventKind::kSpawn && e.robot_id == rs.id;
    });
    if (!spawned) {
      throw ScenarioError(source_name, rs.line, 1, "robots",
                          "robot " + std::to_string(rs.id) + " joins_later but no spawn event");
    }
  }
  r.finish();
  return s;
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
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, 0, 0, "", "cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path);
}

std::vector<Placement> place_robots(const Scenario& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 12345);
  std::vector<Placement> out;
  const double min_sep = 2.0 * s.robot_radius_m + 0.02;
  auto free_at = [&](double x, double y) {
    for (const auto& p : out) {
      if (std::hypot(p.pose.x_m - x, p.pose.y_m - y) < min_sep) return false;
    }
    for (const auto& o : s.obstacles) {
      if (std::hypot(o.x_m - x, o.y_m - y) < o.radius_m + s.robot_radius_m + 0.01) return false;
    }
    return true;
  };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& r : s.robots) {
    if (!r.pose) continue;
    Pose p = *r.pose;
    if (s.start_jitter_m > 0) {
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const double rad = s.start_jitter_m * std::sqrt(unit(rng));
        const double ang = 2 * M_PI * unit(rng);
        const double x = r.pose->x_m + rad * std::cos(ang), y = r.pose->y_m + rad * std::sin(ang);
        const bool in_zone =
            std::hypot(x - s.zone.x_m, y - s.zone.y_m) <= s.zone.radius_m + s.robot_radius_m;
        if (!inside_arena(s, x, y, s.robot_radius_m) || (r.role == Role::kSheep && in_zone) ||
            !free_at(x, y)) {
          continue;
        }
        p = {x, y, -M_PI + 2 * M_PI * unit(rng)};
        break;
      }
    }
    out.push_back({r.id, r.role, p});
  }
  for (const auto& r : s.robots) {
    if (r.pose) continue;
    const Region& g = *r.region;
    const double m = s.robot_radius_m;
    std::uniform_real_distribution<double> ux(g.x_min_m + m, g.x_max_m - m);
    std::uniform_real_distribution<double> uy(g.y_min_m + m, g.y_max_m - m);
    std::uniform_real_distribution<double> uyaw(-M_PI, M_PI);
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      const double x = ux(rng), y = uy(rng);
      const bool in_zone = std::hypot(x - s.zone.x_m, y - s.zone.y_m) <= s.zone.radius_m + m;
      if (r.role == Role::kSheep && in_zone) continue;
      if (!free_at(x, y)) continue;
      out.push_back({r.id, r.role, {x, y, uyaw(rng)}});
      placed = true;
    }
    if (!placed) {
      throw ScenarioError(
          s.source, r.line, 1, "robots",
          "cannot place robot " + std::to_string(r.id) + " in its region without overlap");
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Placement& a, const Placement& b) { return a.id < b.id; });
  return out;
}

}  // namespace experiment_runner
