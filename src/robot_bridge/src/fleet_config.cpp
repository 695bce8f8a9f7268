#include "robot_bridge/fleet_config.hpp"

#include <arpa/inet.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "robot_bridge/radio_link.hpp"

namespace robot_bridge {

const char* to_string(Transport transport) {
  return transport == Transport::kRos2 ? "ros2" : "udp";
}

const RobotConfig* FleetConfig::robot(std::uint32_t id) const {
  for (const auto& r : robots) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

bool FleetConfig::has_transport(Transport transport) const {
  return std::any_of(robots.begin(), robots.end(),
                     [&](const RobotConfig& r) { return r.transport == transport; });
}

namespace {

// Reads one YAML document, tracking the file name for messages.
class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const {
    std::ostringstream out;
    out << source_;
    const YAML::Mark mark = node.Mark();
    if (!node.IsNull() || mark.line >= 0) {
      if (mark.line >= 0) out << ':' << mark.line + 1 << ':' << mark.column + 1;
    }
    out << ": key '" << key << "': " << problem;
    throw FleetConfigError(out.str());
  }

  // Rejects keys of `map` not in `allowed` and non-map nodes.
  void expect_map(const YAML::Node& map, const std::string& key,
                  const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, key, "expected a mapping");
    for (const auto& kv : map) {
      const std::string name = kv.first.as<std::string>();
      if (!allowed.count(name)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, join(key, name), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    const std::string text = node.Scalar();
    double value = 0.0;
    try {
      size_t used = 0;
      value = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      fail(node, key, "expected a number, got '" + text + "'");
    }
    if (!std::isfinite(value)) fail(node, key, "expected a finite number, got '" + text + "'");
    return value;
  }

  // Optional number in [lo, hi] (open bound when strict_lo).
  void get(const YAML::Node& map, const std::string& parent, const char* name, double* out,
           double lo, double hi, bool strict_lo = false) const {
    const YAML::Node node = map[name];
    if (!node) return;
    const std::string key = join(parent, name);
    const double v = number(node, key);
    if ((strict_lo ? v <= lo : v < lo) || v > hi) {
      std::ostringstream range;
      range << "value " << v << " out of range " << (strict_lo ? "(" : "[") << lo << ", " << hi
            << "]";
      fail(node, key, range.str());
    }
    *out = v;
  }

  long long integer(const YAML::Node& node, const std::string& key, long long lo,
                    long long hi) const {
    const double v = number(node, key);
    if (std::floor(v) != v) fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
      fail(node, key,
           "value " + node.Scalar() + " out of range [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    }
    return static_cast<long long>(v);
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected true or false");
    const std::string t = node.Scalar();
    if (t == "true" || t == "True" || t == "yes") return true;
    if (t == "false" || t == "False" || t == "no") return false;
    fail(node, key, "expected true or false, got '" + t + "'");
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a string");
    return node.Scalar();
  }

  Endpoint endpoint(const YAML::Node& node, const std::string& key) const {
    const std::string text = string(node, key);
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) fail(node, key, "expected 'address:port', got '" + text + "'");
    Endpoint e;
    e.address = text.substr(0, colon);
    in_addr addr{};
    if (inet_pton(AF_INET, e.address.c_str(), &addr) != 1) {
      fail(node, key, "expected an IPv4 address, got '" + e.address + "'");
    }
    const std::string port = text.substr(colon + 1);
    char* end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 1 || p > 65535) {
      fail(node, key, "expected a port in [1, 65535], got '" + port + "'");
    }
    e.port = static_cast<std::uint16_t>(p);
    return e;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

bool is_loopback(const std::string& address) { return address.rfind("127.", 0) == 0; }

bool valid_ros_namespace(const std::string& ns) {
  // ROS 2 names: tokens of [A-Za-z0-9_] separated by '/', a token not starting with a digit,
  // no "__", no trailing or doubled '/'.
  if (ns.empty()) return true;
  std::string body = ns.front() == '/' ? ns.substr(1) : ns;
  if (body.empty() || body.back() == '/' || body.find("//") != std::string::npos) return false;
  if (body.find("__") != std::string::npos) return false;
  bool token_start = true;
  for (char c : body) {
    if (c == '/') {
      token_start = true;
      continue;
    }
    const bool alnum = std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    if (!alnum) return false;
    if (token_start && std::isdigit(static_cast<unsigned char>(c))) return false;
    token_start = false;
  }
  return true;
}

void parse_limits(const Parser& p, const YAML::Node& node, const std::string& key,
                  RobotLimits* limits) {
  const double big = 1e3;
  p.get(node, key, "max_linear_mps", &limits->max_linear_mps, 0.0, big, true);
  p.get(node, key, "max_angular_radps", &limits->max_angular_radps, 0.0, big, true);
  p.get(node, key, "max_linear_accel_mps2", &limits->max_linear_accel_mps2, 0.0, big, true);
  p.get(node, key, "max_angular_accel_radps2", &limits->max_angular_accel_radps2, 0.0, 1e4, true);
}

// arena.obstacles: [{x_m, y_m, radius_m, height_m (optional)}], as in ode_world's world file.
void parse_obstacles(const Parser& p, const YAML::Node& list, herding_geometry::ArenaConfig* a) {
  if (!list.IsSequence()) p.fail(list, "arena.obstacles", "expected a list");
  const double big = 1e4;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "arena.obstacles[" + std::to_string(i) + "]";
    const YAML::Node o = list[i];
    p.expect_map(o, key, {"x_m", "y_m", "radius_m", "height_m"});
    for (const char* k : {"x_m", "y_m", "radius_m"}) {
      if (!o[k]) p.fail(o, key + "." + k, "missing");
    }
    herding_geometry::Obstacle obstacle;
    p.get(o, key, "x_m", &obstacle.circle.x_m, -big, big);
    p.get(o, key, "y_m", &obstacle.circle.y_m, -big, big);
    p.get(o, key, "radius_m", &obstacle.circle.radius_m, 0.0, big, true);
    p.get(o, key, "height_m", &obstacle.height_m, 0.0, 10.0, true);
    a->obstacles.push_back(obstacle);
  }
}

}  // namespace

void validate(const FleetConfig& c, const std::string& where) {
  auto fail = [&](const std::string& what) { throw FleetConfigError(where + ": " + what); };
  if (c.robots.empty()) fail("key 'robots': at least one robot is required");
  if (c.arena.x_min_m >= c.arena.x_max_m) fail("key 'arena': x_min_m must be < x_max_m");
  if (c.arena.y_min_m >= c.arena.y_max_m) fail("key 'arena': y_min_m must be < y_max_m");
  try {
    const herding_geometry::Arena arena(c.arena);  // the checks ode_world applies to its arena
  } catch (const std::invalid_argument& e) {
    fail(std::string("key 'arena': ") + e.what());
  }
  const Geofence& g = c.safety.geofence;
  if (g.x_min_m >= g.x_max_m || g.y_min_m >= g.y_max_m) {
    fail("key 'safety.geofence': empty fence (min must be < max; margin too large?)");
  }
  if (c.safety.reject_factor < 1.0) fail("key 'safety.reject_factor': must be >= 1");
  if (c.has_transport(Transport::kUdp)) {
    if (!c.udp.allow_non_loopback &&
        (!is_loopback(c.udp.vision_bind.address) || !is_loopback(c.udp.radio_target.address))) {
      fail("key 'udp': non-loopback address needs 'udp.allow_non_loopback: true'");
    }
    if (c.udp.vision_bind.port == c.udp.radio_target.port &&
        c.udp.vision_bind.address == c.udp.radio_target.address) {
      fail("key 'udp': vision_bind and radio_target must differ");
    }
  }
  std::set<std::string> namespaces;
  for (const auto& r : c.robots) {
    if (r.transport == Transport::kRos2 && !namespaces.insert(r.ros_namespace).second) {
      fail("key 'robots': namespace '" + r.ros_namespace + "' used by two robots");
    }
  }
}

FleetConfig parse_fleet_config(const std::string& yaml_text, const std::string& source_name,
                               const std::string& base_dir) {
  const Parser p(source_name);
  YAML::Node loaded;
  try {
    loaded = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    std::ostringstream out;
    out << source_name << ':' << e.mark.line + 1 << ':' << e.mark.column + 1
        << ": YAML syntax error: " << e.msg;
    throw FleetConfigError(out.str());
  }
  // Const from here on: operator[] on a non-const node would insert what it looks up.
  const YAML::Node root = loaded;
  if (!root || root.IsNull()) throw FleetConfigError(source_name + ": empty fleet file");
  FleetConfig c;
  c.source = source_name;
  try {
    p.expect_map(root, "", {"bridge", "arena", "safety", "udp", "robots", "emulator"});

    if (const YAML::Node n = root["bridge"]) {
      p.expect_map(n, "bridge", {"rate_hz"});
      p.get(n, "bridge", "rate_hz", &c.bridge.rate_hz, 1.0, 1000.0);
    }
    if (const YAML::Node n = root["arena"]) {
      p.expect_map(n, "arena",
                   {"x_min_m", "x_max_m", "y_min_m", "y_max_m", "wall_thickness_m", "wall_height_m",
                    "corner_triangle_m", "safety_zone", "obstacles"});
      const double big = 1e4;
      p.get(n, "arena", "x_min_m", &c.arena.x_min_m, -big, big);
      p.get(n, "arena", "x_max_m", &c.arena.x_max_m, -big, big);
      p.get(n, "arena", "y_min_m", &c.arena.y_min_m, -big, big);
      p.get(n, "arena", "y_max_m", &c.arena.y_max_m, -big, big);
      p.get(n, "arena", "wall_thickness_m", &c.arena.wall_thickness_m, 0.0, 10.0, true);
      p.get(n, "arena", "wall_height_m", &c.arena.wall_height_m, 0.0, 10.0, true);
      p.get(n, "arena", "corner_triangle_m", &c.arena.corner_triangle_m, 0.0, 10.0);
      if (const YAML::Node obstacles = n["obstacles"]) parse_obstacles(p, obstacles, &c.arena);
      if (const YAML::Node z = n["safety_zone"]) {
        p.expect_map(z, "arena.safety_zone", {"x_m", "y_m", "radius_m"});
        p.get(z, "arena.safety_zone", "x_m", &c.arena.safety_zone.x_m, -big, big);
        p.get(z, "arena.safety_zone", "y_m", &c.arena.safety_zone.y_m, -big, big);
        p.get(z, "arena.safety_zone", "radius_m", &c.arena.safety_zone.radius_m, 0.0, big, true);
      }
    }

    if (const YAML::Node n = root["safety"]) {
      p.expect_map(
          n, "safety",
          {"command_timeout_s", "reject_factor", "stale_frames", "geofence", "geofence_margin_m"});
      p.get(n, "safety", "command_timeout_s", &c.safety.command_timeout_s, 0.0, 10.0, true);
      p.get(n, "safety", "reject_factor", &c.safety.reject_factor, 1.0, 100.0);
      if (const YAML::Node s = n["stale_frames"]) {
        c.safety.stale_frames = static_cast<int>(p.integer(s, "safety.stale_frames", 1, 10000));
      }
      p.get(n, "safety", "geofence_margin_m", &c.safety.geofence_margin_m, 0.0, 100.0);
    }
    // Geofence default: the arena minus the margin; explicit bounds override each side.
    const double margin = c.safety.geofence_margin_m;
    c.safety.geofence = {c.arena.x_min_m + margin, c.arena.x_max_m - margin,
                         c.arena.y_min_m + margin, c.arena.y_max_m - margin};
    const YAML::Node safety = root["safety"];
    if (const YAML::Node g = safety ? safety["geofence"] : safety) {
      p.expect_map(g, "safety.geofence", {"x_min_m", "x_max_m", "y_min_m", "y_max_m"});
      const double big = 1e4;
      p.get(g, "safety.geofence", "x_min_m", &c.safety.geofence.x_min_m, -big, big);
      p.get(g, "safety.geofence", "x_max_m", &c.safety.geofence.x_max_m, -big, big);
      p.get(g, "safety.geofence", "y_min_m", &c.safety.geofence.y_min_m, -big, big);
      p.get(g, "safety.geofence", "y_max_m", &c.safety.geofence.y_max_m, -big, big);
    }

    if (const YAML::Node n = root["udp"]) {
      p.expect_map(n, "udp",
                   {"vision_bind", "radio_target", "camera_rate_hz", "allow_non_loopback",
                    "radio_serial_device", "radio_serial_baud"});
      if (n["radio_serial_device"]) {
        c.udp.radio_serial_device = p.string(n["radio_serial_device"], "udp.radio_serial_device");
        if (c.udp.radio_serial_device.empty() || c.udp.radio_serial_device.front() != '/') {
          p.fail(n["radio_serial_device"], "udp.radio_serial_device",
                 "expected an absolute device path, e.g. /dev/ttyUSB0");
        }
      }
      if (const YAML::Node b = n["radio_serial_baud"]) {
        c.udp.radio_serial_baud =
            static_cast<int>(p.integer(b, "udp.radio_serial_baud", 1, 4000000));
        if (!valid_serial_baud(c.udp.radio_serial_baud)) {
          p.fail(b, "udp.radio_serial_baud",
                 "expected one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600");
        }
      }
      if (n["vision_bind"]) c.udp.vision_bind = p.endpoint(n["vision_bind"], "udp.vision_bind");
      if (n["radio_target"]) {
        c.udp.radio_target = p.endpoint(n["radio_target"], "udp.radio_target");
      }
      p.get(n, "udp", "camera_rate_hz", &c.udp.camera_rate_hz, 1.0, 1000.0);
      if (n["allow_non_loopback"]) {
        c.udp.allow_non_loopback = p.boolean(n["allow_non_loopback"], "udp.allow_non_loopback");
      }
    }

    const YAML::Node robots = root["robots"];
    if (!robots) p.fail(root, "robots", "missing (a list of robots is required)");
    if (!robots.IsSequence() || robots.size() == 0) {
      p.fail(robots, "robots", "expected a non-empty list of robots");
    }
    std::set<std::uint32_t> ids;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const YAML::Node r = robots[i];
      const std::string key = "robots[" + std::to_string(i) + "]";
      p.expect_map(
          r, key,
          {"id", "role", "transport", "namespace", "pose_source", "wheel_separation_m", "limits"});
      RobotConfig rc;
      if (!r["id"]) p.fail(r, key + ".id", "missing");
      rc.id = static_cast<std::uint32_t>(p.integer(r["id"], key + ".id", 0, 0xffffffffLL));
      if (!ids.insert(rc.id).second) {
        p.fail(r["id"], key + ".id", "duplicate robot id " + std::to_string(rc.id));
      }
      if (!r["role"]) p.fail(r, key + ".role", "missing (dog or sheep)");
      const std::string role = p.string(r["role"], key + ".role");
      if (role == "dog") {
        rc.role = Role::kDog;
      } else if (role == "sheep") {
        rc.role = Role::kSheep;
      } else {
        p.fail(r["role"], key + ".role", "expected dog or sheep, got '" + role + "'");
      }
      if (!r["transport"]) p.fail(r, key + ".transport", "missing (ros2 or udp)");
      const std::string transport = p.string(r["transport"], key + ".transport");
      if (transport == "ros2") {
        rc.transport = Transport::kRos2;
      } else if (transport == "udp") {
        rc.transport = Transport::kUdp;
      } else {
        p.fail(r["transport"], key + ".transport", "expected ros2 or udp, got '" + transport + "'");
      }
      if (rc.transport == Transport::kRos2) {
        if (!r["namespace"]) p.fail(r, key + ".namespace", "missing (required for ros2 robots)");
        rc.ros_namespace = p.string(r["namespace"], key + ".namespace");
        if (!valid_ros_namespace(rc.ros_namespace)) {
          p.fail(r["namespace"], key + ".namespace",
                 "not a valid ROS 2 namespace: '" + rc.ros_namespace + "'");
        }
        while (!rc.ros_namespace.empty() && rc.ros_namespace.front() == '/') {
          rc.ros_namespace.erase(0, 1);
        }
        if (const YAML::Node ps = r["pose_source"]) {
          const std::string s = p.string(ps, key + ".pose_source");
          if (s == "odom") {
            rc.pose_source = PoseSource::kOdometry;
          } else if (s == "pose") {
            rc.pose_source = PoseSource::kPoseStamped;
          } else {
            p.fail(ps, key + ".pose_source", "expected odom or pose, got '" + s + "'");
          }
        }
        if (r["wheel_separation_m"]) {
          p.fail(r["wheel_separation_m"], key + ".wheel_separation_m",
                 "only for udp robots (ros2 robots take a Twist)");
        }
      } else {
        if (r["namespace"]) p.fail(r["namespace"], key + ".namespace", "only for ros2 robots");
        if (r["pose_source"]) {
          p.fail(r["pose_source"], key + ".pose_source", "only for ros2 robots");
        }
        p.get(r, key, "wheel_separation_m", &rc.wheel_separation_m, 0.0, 10.0, true);
      }
      if (const YAML::Node l = r["limits"]) {
        p.expect_map(l, key + ".limits",
                     {"max_linear_mps", "max_angular_radps", "max_linear_accel_mps2",
                      "max_angular_accel_radps2"});
        parse_limits(p, l, key + ".limits", &rc.limits);
      }
      c.robots.push_back(rc);
    }
    std::sort(c.robots.begin(), c.robots.end(),
              [](const RobotConfig& a, const RobotConfig& b) { return a.id < b.id; });

    if (const YAML::Node n = root["emulator"]) {
      p.expect_map(n, "emulator",
                   {"world_config", "noise_xy_m", "noise_yaw_rad", "latency_s", "drop_probability",
                    "frame_drop_probability", "seed", "firmware_timeout_s", "start_poses"});
      EmulatorConfig& e = c.emulator;
      if (n["world_config"]) {
        e.world_config = p.string(n["world_config"], "emulator.world_config");
        if (!e.world_config.empty() && e.world_config.front() != '/') {
          e.world_config = base_dir + "/" + e.world_config;
        }
      }
      p.get(n, "emulator", "noise_xy_m", &e.noise_xy_m, 0.0, 1.0);
      p.get(n, "emulator", "noise_yaw_rad", &e.noise_yaw_rad, 0.0, 3.2);
      p.get(n, "emulator", "latency_s", &e.latency_s, 0.0, 5.0);
      p.get(n, "emulator", "drop_probability", &e.drop_probability, 0.0, 1.0);
      p.get(n, "emulator", "frame_drop_probability", &e.frame_drop_probability, 0.0, 1.0);
      p.get(n, "emulator", "firmware_timeout_s", &e.firmware_timeout_s, 0.0, 10.0, true);
      if (n["seed"]) {
        e.seed = static_cast<std::uint64_t>(p.integer(n["seed"], "emulator.seed", 0, (1LL << 53)));
      }
      if (const YAML::Node sp = n["start_poses"]) {
        if (!sp.IsMap()) p.fail(sp, "emulator.start_poses", "expected a mapping id: [x, y, yaw]");
        for (const auto& kv : sp) {
          const std::string k = "emulator.start_poses." + kv.first.Scalar();
          const auto id = static_cast<std::uint32_t>(p.integer(kv.first, k, 0, 0xffffffffLL));
          if (!ids.count(id)) p.fail(kv.first, k, "no robot with this id in 'robots'");
          if (!kv.second.IsSequence() || kv.second.size() != 3) {
            p.fail(kv.second, k, "expected [x_m, y_m, yaw_rad]");
          }
          e.start_poses[id] = {p.number(kv.second[0], k), p.number(kv.second[1], k),
                               p.number(kv.second[2], k)};
        }
      }
    }
  } catch (const YAML::Exception& e) {
    std::ostringstream out;
    out << source_name << ':' << e.mark.line + 1 << ':' << e.mark.column + 1 << ": " << e.msg;
    throw FleetConfigError(out.str());
  }
  validate(c, source_name);
  return c;
}

FleetConfig load_fleet_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FleetConfigError(path + ": cannot open fleet file");
  std::stringstream text;
  text << in.rdbuf();
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return parse_fleet_config(text.str(), path, dir);
}

}  // namespace robot_bridge
