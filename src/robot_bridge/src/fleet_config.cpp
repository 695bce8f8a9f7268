#include "robot_bridge/fleet_config.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

#include "herding_config/document.hpp"
#include "herding_config/map_schema.hpp"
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

std::uint32_t UdpLinkConfig::max_vision_jump() const {
  return static_cast<std::uint32_t>(std::ceil(2.0 * camera_rate_hz * resync_silence_s));
}

std::uint32_t FleetConfig::max_radio_jump() const {
  const double frames_per_s = bridge.rate_hz * (1.0 + static_cast<double>(robots.size()));
  return static_cast<std::uint32_t>(std::ceil(2.0 * frames_per_s * udp.resync_silence_s));
}

bool FleetConfig::has_transport(Transport transport) const {
  return std::any_of(robots.begin(), robots.end(),
                     [&](const RobotConfig& r) { return r.transport == transport; });
}

namespace {

using herding_config::MapSchema;
using herding_config::Node;
using herding_config::Range;
using herding_geometry::ArenaConfig;
using herding_geometry::Circle;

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

// "address:port" with an IPv4 address.
Endpoint read_endpoint(const Node& n) {
  const std::string text = n.text();
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) n.fail("expected 'address:port', got '" + text + "'");
  Endpoint e;
  e.address = text.substr(0, colon);
  in_addr addr{};
  if (inet_pton(AF_INET, e.address.c_str(), &addr) != 1) {
    n.fail("expected an IPv4 address, got '" + e.address + "'");
  }
  const std::string port = text.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 1 || p > 65535) {
    n.fail("expected a port in [1, 65535], got '" + port + "'");
  }
  e.port = static_cast<std::uint16_t>(p);
  return e;
}

constexpr double kBig = 1e4;

void read_arena(const Node& n, ArenaConfig* a) {
  MapSchema(n)
      .real("x_min_m", &a->bounds.x_min_m, Range::between(-kBig, kBig))
      .real("x_max_m", &a->bounds.x_max_m, Range::between(-kBig, kBig))
      .real("y_min_m", &a->bounds.y_min_m, Range::between(-kBig, kBig))
      .real("y_max_m", &a->bounds.y_max_m, Range::between(-kBig, kBig))
      .real("wall_thickness_m", &a->wall_thickness_m, Range::above_up_to(0, 10))
      .real("wall_height_m", &a->wall_height_m, Range::above_up_to(0, 10))
      .real("corner_triangle_m", &a->corner_triangle_m, Range::between(0, 10))
      .section("safety_zone",
               [&](const Node& z) {
                 Circle& c = a->safety_zone;
                 MapSchema(z)
                     .real("x_m", &c.x_m, Range::between(-kBig, kBig))
                     .real("y_m", &c.y_m, Range::between(-kBig, kBig))
                     .real("radius_m", &c.radius_m, Range::above_up_to(0, kBig))
                     .read();
               })
      // As in ode_world's world file: [{x_m, y_m, radius_m, height_m (optional)}].
      .section("obstacles",
               [&](const Node& list) {
                 a->obstacles.clear();
                 for (const Node& o : list.items()) {
                   herding_geometry::Obstacle obstacle;
                   MapSchema(o)
                       .real("x_m", &obstacle.circle.x_m, Range::between(-kBig, kBig))
                       .required()
                       .real("y_m", &obstacle.circle.y_m, Range::between(-kBig, kBig))
                       .required()
                       .real("radius_m", &obstacle.circle.radius_m, Range::above_up_to(0, kBig))
                       .required()
                       .real("height_m", &obstacle.height_m, Range::above_up_to(0, 10))
                       .read();
                   a->obstacles.push_back(obstacle);
                 }
               })
      .read();
}

void read_safety(const Node& n, SafetyConfig* s) {
  MapSchema(n)
      .real("command_timeout_s", &s->command_timeout_s, Range::above_up_to(0, 10))
      .real("reject_factor", &s->reject_factor, Range::between(1, 100))
      .whole("stale_frames", &s->stale_frames, 1, 10000)
      .real("geofence_margin_m", &s->geofence_margin_m, Range::between(0, 100))
      .section("geofence", [](const Node&) {})  // read_geofence, once the arena is known
      .read();
}

// Default: the arena minus the margin; explicit bounds override each side.
void read_geofence(const Node& n, const ArenaConfig& arena, SafetyConfig* s) {
  const double margin = s->geofence_margin_m;
  herding_geometry::Rect& g = s->geofence;
  const herding_geometry::Rect& b = arena.bounds;
  g = {b.x_min_m + margin, b.x_max_m - margin, b.y_min_m + margin, b.y_max_m - margin};
  MapSchema(n)
      .real("x_min_m", &g.x_min_m, Range::between(-kBig, kBig))
      .real("x_max_m", &g.x_max_m, Range::between(-kBig, kBig))
      .real("y_min_m", &g.y_min_m, Range::between(-kBig, kBig))
      .real("y_max_m", &g.y_max_m, Range::between(-kBig, kBig))
      .read();
}

void read_udp(const Node& n, UdpLinkConfig* u) {
  MapSchema(n)
      .section("vision_bind", [&](const Node& v) { u->vision_bind = read_endpoint(v); })
      .section("radio_target", [&](const Node& v) { u->radio_target = read_endpoint(v); })
      .real("camera_rate_hz", &u->camera_rate_hz, Range::between(1, 1000))
      .boolean("allow_non_loopback", &u->allow_non_loopback)
      .real("resync_silence_s", &u->resync_silence_s, Range::between(0.05, 60))
      .path("auth_key_file", &u->auth_key_file)
      .section("radio_serial_device",
               [&](const Node& v) {
                 u->radio_serial_device = v.text();
                 if (u->radio_serial_device.empty() || u->radio_serial_device.front() != '/') {
                   v.fail("expected an absolute device path, e.g. /dev/ttyUSB0");
                 }
               })
      .section("radio_serial_baud",
               [&](const Node& v) {
                 u->radio_serial_baud = v.whole<int>(1, 4000000);
                 if (!valid_serial_baud(u->radio_serial_baud)) {
                   v.fail(
                       "expected one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, "
                       "921600");
                 }
               })
      .read();
  if (!u->auth_key_file.empty()) {
    try {
      u->auth_key = FrameKey::load(u->auth_key_file);
    } catch (const std::runtime_error& e) {
      n.fail_at("auth_key_file", e.what());
    }
  }
}

// Keys of one transport only are refused on robots of the other.
RobotConfig read_robot(const Node& n) {
  RobotConfig rc;
  const double big = 1e3;
  RobotLimits& l = rc.limits;
  MapSchema(n)
      .whole("id", &rc.id)
      .required()
      .choice("role", &rc.role, {{"dog", Role::kDog}, {"sheep", Role::kSheep}})
      .required()
      .choice("transport", &rc.transport, {{"ros2", Transport::kRos2}, {"udp", Transport::kUdp}})
      .required()
      .text("namespace", &rc.ros_namespace)
      .choice("pose_source", &rc.pose_source,
              {{"odom", PoseSource::kOdometry}, {"pose", PoseSource::kPoseStamped}})
      .real("wheel_separation_m", &rc.wheel_separation_m, Range::above_up_to(0, 10))
      .section("odom_frame",
               [&](const Node& v) {
                 MapSchema(v)
                     .real("x_m", &rc.odom_frame.x_m)
                     .required()
                     .real("y_m", &rc.odom_frame.y_m)
                     .required()
                     .real("yaw_rad", &rc.odom_frame.yaw_rad, Range::between(-10, 10))
                     .read();
               })
      .section("limits",
               [&](const Node& v) {
                 MapSchema(v)
                     .real("max_linear_mps", &l.max_linear_mps, Range::above_up_to(0, big))
                     .real("max_angular_radps", &l.max_angular_radps, Range::above_up_to(0, big))
                     .real("max_linear_accel_mps2", &l.max_linear_accel_mps2,
                           Range::above_up_to(0, big))
                     .real("max_angular_accel_radps2", &l.max_angular_accel_radps2,
                           Range::above_up_to(0, 1e4))
                     .read();
               })
      .read();
  if (rc.transport == Transport::kUdp) {
    if (n.has("namespace")) n.fail_at("namespace", "only for ros2 robots");
    if (n.has("pose_source")) n.fail_at("pose_source", "only for ros2 robots");
    if (n.has("odom_frame")) n.fail_at("odom_frame", "only for ros2 robots");
    return rc;
  }
  if (!n.has("namespace")) n.fail_at("namespace", "missing (required for ros2 robots)");
  if (!valid_ros_namespace(rc.ros_namespace)) {
    n.fail_at("namespace", "not a valid ROS 2 namespace: '" + rc.ros_namespace + "'");
  }
  while (!rc.ros_namespace.empty() && rc.ros_namespace.front() == '/') {
    rc.ros_namespace.erase(0, 1);
  }
  if (n.has("wheel_separation_m")) {
    n.fail_at("wheel_separation_m", "only for udp robots (ros2 robots take a Twist)");
  }
  return rc;
}

void read_robots(const Node& list, std::vector<RobotConfig>* robots) {
  std::set<std::uint32_t> ids;
  for (const Node& n : list.items(true)) {
    robots->push_back(read_robot(n));
    const std::uint32_t id = robots->back().id;
    if (!ids.insert(id).second) n.fail_at("id", "duplicate robot id " + std::to_string(id));
  }
  std::sort(robots->begin(), robots->end(),
            [](const RobotConfig& a, const RobotConfig& b) { return a.id < b.id; });
}

// Robots must be read first: start poses name them.
void read_emulator(const Node& n, const FleetConfig& fleet, EmulatorConfig* e) {
  MapSchema(n)
      .path("world_config", &e->world_config)
      .real("noise_xy_m", &e->noise_xy_m, Range::between(0, 1))
      .real("noise_yaw_rad", &e->noise_yaw_rad, Range::between(0, 3.2))
      .real("latency_s", &e->latency_s, Range::between(0, 5))
      .real("drop_probability", &e->drop_probability, Range::between(0, 1))
      .real("frame_drop_probability", &e->frame_drop_probability, Range::between(0, 1))
      .whole("seed", &e->seed, std::uint64_t{0}, std::uint64_t{1} << 53)
      .real("firmware_timeout_s", &e->firmware_timeout_s, Range::above_up_to(0, 10))
      .section("start_poses",
               [&](const Node& poses) {
                 for (const auto& [key, value] : poses.entries()) {
                   const auto id = key.whole<std::uint32_t>();
                   if (!fleet.robot(id)) key.fail("no robot with this id in 'robots'");
                   const auto xyz = value.is_list() ? value.items() : std::vector<Node>{};
                   if (xyz.size() != 3) value.fail("expected [x_m, y_m, yaw_rad]");
                   e->start_poses[id] = {xyz[0].real(), xyz[1].real(), xyz[2].real()};
                 }
               })
      .read();
}
}  // namespace

void validate(const FleetConfig& c, const std::string& where) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw FleetConfigError(where, 0, 0, key, what);
  };
  if (c.robots.empty()) fail("robots", "at least one robot is required");
  if (c.arena.bounds.x_min_m >= c.arena.bounds.x_max_m) fail("arena", "x_min_m must be < x_max_m");
  if (c.arena.bounds.y_min_m >= c.arena.bounds.y_max_m) fail("arena", "y_min_m must be < y_max_m");
  try {
    const herding_geometry::Arena arena(c.arena);  // the checks ode_world applies to its arena
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();  // herding_geometry names the section itself
    if (what.rfind("arena: ", 0) == 0) what.erase(0, 7);
    fail("arena", what);
  }
  const herding_geometry::Rect& g = c.safety.geofence;
  if (g.x_min_m >= g.x_max_m || g.y_min_m >= g.y_max_m) {
    fail("safety.geofence", "empty fence (min must be < max; margin too large?)");
  }
  if (c.safety.reject_factor < 1.0) fail("safety.reject_factor", "must be >= 1");
  if (c.has_transport(Transport::kUdp)) {
    if (!c.udp.allow_non_loopback &&
        (!is_loopback(c.udp.vision_bind.address) || !is_loopback(c.udp.radio_target.address))) {
      fail("udp", "non-loopback address needs 'udp.allow_non_loopback: true'");
    }
    // Off loopback anyone on that network could send camera frames (move the robots in the
    // bridge's world) and radio frames (drive them): the link must be authenticated.
    if ((!is_loopback(c.udp.vision_bind.address) || !is_loopback(c.udp.radio_target.address)) &&
        !c.udp.auth_key) {
      fail("udp.auth_key_file",
           "required on a non-loopback link (vision_bind " + c.udp.vision_bind.address +
               ", radio_target " + c.udp.radio_target.address +
               "): without a key anyone on that network can forge camera frames and drive "
               "the robots");
    }
    if (c.bridge.world_state_max_rate_hz < c.udp.camera_rate_hz) {
      fail("bridge.world_state_max_rate_hz",
           "below udp.camera_rate_hz: camera frames would be dropped from WorldState");
    }
    if (c.udp.vision_bind.port == c.udp.radio_target.port &&
        c.udp.vision_bind.address == c.udp.radio_target.address) {
      fail("udp", "vision_bind and radio_target must differ");
    }
  }
  std::set<std::string> namespaces;
  for (const auto& r : c.robots) {
    if (r.transport == Transport::kRos2 && !namespaces.insert(r.ros_namespace).second) {
      fail("robots", "namespace '" + r.ros_namespace + "' used by two robots");
    }
  }
}

namespace {

// The fleet file's schema: one reader per section.
FleetConfig read_fleet(const herding_config::Document& doc) {
  const Node& root = doc.root();
  if (root.is_null()) throw herding_config::ConfigError(doc.file(), 0, 0, "", "empty fleet file");
  FleetConfig c;
  c.source = doc.file();
  MapSchema(root)
      .section("bridge",
               [&](const Node& n) {
                 MapSchema(n)
                     .real("rate_hz", &c.bridge.rate_hz, Range::between(1, 1000))
                     .real("world_state_max_rate_hz", &c.bridge.world_state_max_rate_hz,
                           Range::between(1, 10000))
                     .read();
               })
      .section("arena", [&](const Node& n) { read_arena(n, &c.arena); })
      .section("safety", [&](const Node& n) { read_safety(n, &c.safety); })
      .section("udp", [&](const Node& n) { read_udp(n, &c.udp); })
      .section("robots", [&](const Node& n) { read_robots(n, &c.robots); })
      .required()
      .section("emulator", [&](const Node& n) { read_emulator(n, c, &c.emulator); })
      .read();
  read_geofence(root.get("safety").get("geofence"), c.arena, &c.safety);
  validate(c, doc.file());
  return c;
}

}  // namespace

FleetConfig parse_fleet_config(const std::string& yaml_text, const std::string& source_name,
                               const std::string& base_dir) {
  return read_fleet(herding_config::Document::parse(yaml_text, source_name, base_dir));
}
FleetConfig load_fleet_config(const std::string& path) {
  return read_fleet(herding_config::Document::load(path, "fleet file"));
}

}  // namespace robot_bridge
