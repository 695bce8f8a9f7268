#include "ode_world/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "herding_config/utf8.hpp"

namespace ode_world {

namespace {

// urdfdom reports why a parse failed only through console_bridge; capture it for the error.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  // urdfdom logs an error and carries on for some bad elements (a collision that fails to
  // parse is dropped, a bad mass becomes 0): any error fails the load.
  std::string messages;
};

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

bool finite(double v) { return std::isfinite(v); }
bool finite(const urdf::Vector3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }
bool finite(const urdf::Pose& p) {
  return finite(p.position) && finite(p.rotation.x) && finite(p.rotation.y) &&
         finite(p.rotation.z) && finite(p.rotation.w);
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  // urdfdom stores x, y, z, w; Eigen's constructor takes w, x, y, z.
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

Pose3 to_pose(const Eigen::Isometry3d& t) {
  Pose3 p;
  p.position_m = {t.translation().x(), t.translation().y(), t.translation().z()};
  Eigen::Quaterniond q(t.rotation());
  q.normalize();
  p.orientation = {q.w(), q.x(), q.y(), q.z()};
  return p;
}

Vec3 to_vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::string joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

// TinyXML parses nested elements by recursion: 100k nested tags overflowed the stack (rc 139).
// A URDF nests four deep (robot, link, visual, geometry, box); this bounds it before any
// parser sees the text. Returns the line of the first element past kMaxXmlDepth, or 0.
constexpr int kMaxXmlDepth = 64;
int line_past_max_depth(const std::string& xml) {
  int depth = 0, line = 1;
  std::size_t i = 0;
  auto skip_past = [&](const char* end) {
    const std::size_t at = xml.find(end, i);
    const std::size_t stop = at == std::string::npos ? xml.size() : at + std::strlen(end);
    line += static_cast<int>(std::count(xml.begin() + static_cast<long>(i),
                                        xml.begin() + static_cast<long>(stop), '\n'));
    i = stop;
  };
  while (i < xml.size()) {
    if (xml[i] == '\n') ++line;
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      skip_past(">");
    } else {
      // An opening tag: to its '>' outside quoted attribute values; "/>" closes it at once.
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < xml.size() && (quote || xml[j] != '>'); ++j) {
        if (xml[j] == '\n') ++line;
        if (quote && xml[j] == quote) {
          quote = 0;
        } else if (!quote && (xml[j] == '"' || xml[j] == '\'')) {
          quote = xml[j];
        }
      }
      const bool empty = j < xml.size() && xml[j - 1] == '/';
      if (!empty && ++depth > kMaxXmlDepth) return line;
      i = j + 1;
    }
  }
  return 0;
}

// The line of the first byte that does not belong to a well-formed UTF-8 sequence, 0 if
// none. TinyXML copies a name's multi-byte character by its lead byte's length without
// looking for the end of the text: a lead byte last read past it (fuzz_urdf, ASan:
// corpus/urdf/crash-utf8-lead-byte-at-end).
int line_of_bad_utf8(const std::string& xml) {
  int line = 1;
  for (std::size_t i = 0; i < xml.size();) {
    const herding_config::Utf8Char ch = herding_config::utf8_char_at(xml, i);
    if (!ch.valid) return line;
    if (ch.code_point == '\n') ++line;
    i += ch.length;
  }
  return 0;
}

// urdfdom reports a joint loop as "no root link"; walk the joints ourselves to name it.
std::string diagnose_tree(const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return "";
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> parent, joint
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const TiXmlElement* p = j->FirstChildElement("parent");
    const TiXmlElement* c = j->FirstChildElement("child");
    if (!name || !p || !c || !p->Attribute("link") || !c->Attribute("link")) continue;
    const std::string child = c->Attribute("link");
    auto [it, fresh] = parent_of.emplace(child, std::make_pair(p->Attribute("link"), name));
    if (!fresh) {
      return "<joint name=\"" + std::string(name) + "\">: link '" + child +
             "' is already the child of joint '" + it->second.second + "' (a link has one parent)";
    }
  }
  for (const auto& start : parent_of) {
    std::vector<std::string> path{start.first};
    std::set<std::string> seen{start.first};
    std::string link = start.first;
    for (auto it = parent_of.find(link); it != parent_of.end(); it = parent_of.find(link)) {
      link = it->second.first;
      path.push_back(it->second.second);
      if (!seen.insert(link).second) {
        std::string text = "joint loop (each link followed by its parent joint and link): ";
        for (std::size_t i = 0; i + 1 < path.size(); i += 2) {
          text += "link '" + path[i] + "' <- joint '" + path[i + 1] + "' <- ";
        }
        return text + "link '" + link + "'";
      }
      path.push_back(link);
    }
  }
  return "";
}

}  // namespace

class RobotModelBuilder {
 public:
  RobotModelBuilder(const urdf::ModelInterface& urdf, std::string source,
                    const WheelJointNames& wheels)
      : urdf_(urdf), source_(std::move(source)), wheel_names_(wheels) {}

  RobotModel build() {
    model_.source_ = source_;
    model_.name_ = urdf_.getName();
    const urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) fail("<robot>", "no root link");
    validate_numbers();
    std::set<std::string> visited;
    collect(root, Eigen::Isometry3d::Identity(), "", visited);
    if (visited.size() != urdf_.links_.size()) {
      for (const auto& [name, link] : urdf_.links_) {
        if (!visited.count(name)) {
          fail("<link name=\"" + name + "\">",
               "not connected to the root link '" + root->name + "' (joint loop or second root)");
        }
      }
    }
    build_bodies();
    build_joints();
    find_wheels();
    compute_rest_height();
    return std::move(model_);
  }

 private:
  struct LinkInfo {
    urdf::LinkConstSharedPtr link;
    Eigen::Isometry3d in_root;
    std::string head;  // link heading the body this link is merged into
  };

  [[noreturn]] void fail(const std::string& element, const std::string& what) const {
    throw ModelError(source_ + ": " + element + ": " + what);
  }

  static std::string link_el(const std::string& name) { return "<link name=\"" + name + "\">"; }
  static std::string joint_el(const std::string& name) { return "<joint name=\"" + name + "\">"; }

  // urdfdom accepts "nan" and "inf" as numbers; ODE would silently produce NaN states.
  void validate_numbers() const {
    for (const auto& [name, link] : urdf_.links_) {
      if (link->inertial) {
        const urdf::Inertial& in = *link->inertial;
        if (!finite(in.origin)) fail(link_el(name) + " <inertial><origin>", "value is not finite");
        if (!finite(in.mass)) fail(link_el(name) + " <inertial><mass>", "value is not finite");
        for (double v : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz}) {
          if (!finite(v)) fail(link_el(name) + " <inertial><inertia>", "value is not finite");
        }
      }
      for (const auto& c : link->collision_array) {
        if (!finite(c->origin)) fail(link_el(name) + " <collision><origin>", "value is not finite");
      }
    }
    for (const auto& [name, joint] : urdf_.joints_) {
      if (!finite(joint->parent_to_joint_origin_transform)) {
        fail(joint_el(name) + " <origin>", "value is not finite");
      }
      if (!finite(joint->axis)) fail(joint_el(name) + " <axis>", "value is not finite");
      if (joint->limits) {
        const auto& l = *joint->limits;
        for (double v : {l.lower, l.upper, l.effort, l.velocity}) {
          if (!finite(v)) fail(joint_el(name) + " <limit>", "value is not finite");
        }
        if (l.effort < 0 || l.velocity < 0) {
          fail(joint_el(name) + " <limit>", "effort and velocity must not be negative");
        }
      }
      if (joint->dynamics) {
        const auto& d = *joint->dynamics;
        if (!finite(d.damping) || !finite(d.friction) || d.damping < 0 || d.friction < 0) {
          fail(joint_el(name) + " <dynamics>", "damping and friction must be finite and >= 0");
        }
      }
    }
  }

  void collect(const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& in_root,
               const std::string& head, std::set<std::string>& visited) {
    if (!visited.insert(link->name).second) {
      fail(link_el(link->name), "reached twice from the root (joint loop)");
    }
    const std::string my_head = head.empty() ? link->name : head;
    links_.push_back({link, in_root, my_head});
    if (my_head == link->name) heads_.push_back(link->name);
    for (const auto& joint : link->child_joints) {
      const auto child = urdf_.getLink(joint->child_link_name);
      if (!child)
        fail(joint_el(joint->name), "child link '" + joint->child_link_name + "' missing");
      const Eigen::Isometry3d child_in_root =
          in_root * to_eigen(joint->parent_to_joint_origin_transform);
      const bool merged = joint->type == urdf::Joint::FIXED;
      if (!merged) movable_joints_.push_back(joint);
      collect(child, child_in_root, merged ? my_head : "", visited);
    }
  }

  const LinkInfo& info(const std::string& link) const {
    for (const auto& l : links_) {
      if (l.link->name == link) return l;
    }
    fail(link_el(link), "missing");
  }

  std::size_t body_index(const std::string& link) const {
    const std::string& head = info(link).head;
    return static_cast<std::size_t>(std::find(heads_.begin(), heads_.end(), head) - heads_.begin());
  }

  void check_inertia(const std::string& name, const urdf::Inertial& in) const {
    const std::string el = link_el(name) + " <inertial>";
    if (!(in.mass > 0.0)) fail(el + "<mass>", "mass must be > 0");
    Eigen::Matrix3d i;
    i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(i);
    const Eigen::Vector3d e = es.eigenvalues();  // ascending
    if (!(e(0) > 0.0)) fail(el + "<inertia>", "tensor is not positive definite");
    if (e(0) + e(1) < e(2) * (1.0 - 1e-6)) {
      fail(el + "<inertia>", "principal moments violate the triangle inequality I1 + I2 >= I3");
    }
  }

  void build_bodies() {
    for (const std::string& head : heads_) {
      BodySpec body;
      body.name = head;
      const Eigen::Isometry3d head_in_root = info(head).in_root;
      double mass = 0.0;
      Eigen::Vector3d com = Eigen::Vector3d::Zero();
      for (const auto& l : links_) {
        if (l.head != head) continue;
        body.links.push_back(l.link->name);
        if (!l.link->inertial) continue;
        check_inertia(l.link->name, *l.link->inertial);
        const Eigen::Isometry3d t = l.in_root * to_eigen(l.link->inertial->origin);
        mass += l.link->inertial->mass;
        com += l.link->inertial->mass * t.translation();
      }
      if (!(mass > 0.0)) {
        fail(link_el(head), "no <inertial> on this link or on links fixed to it (ODE needs mass)");
      }
      com /= mass;
      Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, root axes
      for (const auto& l : links_) {
        if (l.head != head || !l.link->inertial) continue;
        const urdf::Inertial& in = *l.link->inertial;
        const Eigen::Isometry3d t = l.in_root * to_eigen(in.origin);
        Eigen::Matrix3d i;
        i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        const Eigen::Vector3d d = t.translation() - com;
        inertia += t.linear() * i * t.linear().transpose() +
                   in.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
      const Eigen::Matrix3d r = head_in_root.linear();
      const Eigen::Matrix3d ib = r.transpose() * inertia * r;
      body.mass_kg = mass;
      body.inertia_kgm2 = {ib(0, 0), ib(1, 1), ib(2, 2), ib(0, 1), ib(0, 2), ib(1, 2)};
      Eigen::Isometry3d body_in_root = Eigen::Isometry3d::Identity();
      body_in_root.linear() = r;
      body_in_root.translation() = com;
      body.pose_in_root = to_pose(body_in_root);
      body_in_root_.push_back(body_in_root);
      model_.bodies_.push_back(std::move(body));
    }
  }

  void build_joints() {
    for (const auto& j : movable_joints_) {
      JointSpec spec;
      spec.name = j->name;
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          spec.type = JointType::kHinge;
          break;
        case urdf::Joint::PRISMATIC:
          spec.type = JointType::kSlider;
          break;
        default:
          fail(joint_el(j->name), "type '" + joint_type_name(j->type) +
                                      "' is not supported (use fixed, continuous, revolute or "
                                      "prismatic)");
      }
      spec.parent_body = body_index(j->parent_link_name);
      spec.child_body = body_index(j->child_link_name);
      const Eigen::Isometry3d child_in_root = info(j->child_link_name).in_root;
      Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      if (axis.norm() < 1e-9) fail(joint_el(j->name) + " <axis>", "axis has zero length");
      axis = child_in_root.linear() * axis.normalized();
      spec.anchor_in_root_m = to_vec(child_in_root.translation());
      spec.axis_in_root = to_vec(axis);
      if (j->limits) {
        spec.effort_limit = j->limits->effort;
        spec.velocity_limit = j->limits->velocity;
        if (j->type != urdf::Joint::CONTINUOUS) {
          spec.limited = true;
          spec.lower = j->limits->lower;
          spec.upper = j->limits->upper;
          if (spec.lower > spec.upper) fail(joint_el(j->name) + " <limit>", "lower > upper");
        }
      }
      if (j->dynamics) {
        spec.damping = j->dynamics->damping;
        spec.friction = j->dynamics->friction;
      }
      model_.joints_.push_back(spec);
    }
    // Shapes after joints are known, since wheel links get the wheel material.
    for (std::size_t b = 0; b < model_.bodies_.size(); ++b) {
      for (const auto& l : links_) {
        if (l.head != heads_[b]) continue;
        for (const auto& c : l.link->collision_array) add_shape(b, l, *c);
      }
    }
  }

  void add_shape(std::size_t b, const LinkInfo& l, const urdf::Collision& c) {
    const std::string el = link_el(l.link->name) + " <collision" +
                           (c.name.empty() ? std::string() : " name=\"" + c.name + "\"") + ">";
    if (!c.geometry) fail(el, "no <geometry>");
    Shape s;
    s.link = l.link->name;
    s.collision = c.name;
    const Eigen::Isometry3d in_body = body_in_root_[b].inverse() * l.in_root * to_eigen(c.origin);
    s.pose_in_body = to_pose(in_body);
    const std::string n = lower(c.name);
    s.material =
        (starts_with(n, "caster") || starts_with(n, "skid")) ? Material::kCaster : Material::kBody;
    auto positive = [&](double v, const char* what) {
      if (!finite(v) || !(v > 0.0)) fail(el + " <geometry>", std::string(what) + " must be > 0");
    };
    switch (c.geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& g = static_cast<const urdf::Box&>(*c.geometry);
        positive(g.dim.x, "box size");
        positive(g.dim.y, "box size");
        positive(g.dim.z, "box size");
        s.type = ShapeType::kBox;
        s.size_m = {g.dim.x, g.dim.y, g.dim.z};
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& g = static_cast<const urdf::Cylinder&>(*c.geometry);
        positive(g.radius, "cylinder radius");
        positive(g.length, "cylinder length");
        s.type = ShapeType::kCylinder;
        s.size_m = {g.radius, 0.0, g.length};
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& g = static_cast<const urdf::Sphere&>(*c.geometry);
        positive(g.radius, "sphere radius");
        s.type = ShapeType::kSphere;
        s.size_m = {g.radius, 0.0, 0.0};
        break;
      }
      default:
        fail(el + " <geometry>", "mesh geometry is not supported (use box, cylinder, sphere)");
    }
    model_.bodies_[b].shapes.push_back(s);
  }

  static double wheel_shape_radius(const BodySpec& body) {
    double r = 0.0;
    for (const auto& s : body.shapes) {
      if (s.type == ShapeType::kCylinder || s.type == ShapeType::kSphere) {
        r = std::max(r, s.size_m.x);
      }
    }
    return r;
  }

  std::size_t named_wheel(const std::string& name) const {
    for (std::size_t i = 0; i < model_.joints_.size(); ++i) {
      if (model_.joints_[i].name == name) return i;
    }
    fail(joint_el(name), "wheel joint named in the configuration is not a movable joint of " +
                             std::string("the model"));
  }

  // The wheels: named in the configuration, else the only two continuous lateral joints with
  // a round child link; then checked and taken into the model.
  void find_wheels() {
    const auto [left, right] = wheel_names_.left.empty() && wheel_names_.right.empty()
                                   ? detected_wheels()
                                   : named_wheels();
    check_wheel(left);
    check_wheel(right);
    adopt_wheels(left, right);
  }

  std::pair<std::size_t, std::size_t> named_wheels() const {
    if (wheel_names_.left.empty() || wheel_names_.right.empty()) {
      fail("<robot>", "name both wheel joints (left and right) or neither");
    }
    const std::size_t left = named_wheel(wheel_names_.left);
    const std::size_t right = named_wheel(wheel_names_.right);
    if (left == right) fail(joint_el(wheel_names_.left), "left and right wheel are the same joint");
    return {left, right};
  }

  std::pair<std::size_t, std::size_t> detected_wheels() const {
    const auto& joints = model_.joints_;
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const auto urdf_joint = urdf_.getJoint(joints[i].name);
      if (urdf_joint->type != urdf::Joint::CONTINUOUS) continue;
      if (std::abs(joints[i].axis_in_root.y) < 0.9) continue;
      if (wheel_shape_radius(model_.bodies_[joints[i].child_body]) <= 0.0) continue;
      candidates.push_back(i);
    }
    if (candidates.empty()) {
      fail("<robot name=\"" + model_.name_ + "\">",
           "no wheels: expected two continuous joints with a lateral (y) axis whose child link "
           "has a cylinder or sphere collision");
    }
    if (candidates.size() != 2) {
      std::string names;
      for (auto c : candidates) names += (names.empty() ? "" : ", ") + joints[c].name;
      fail("<robot name=\"" + model_.name_ + "\">",
           "found " + std::to_string(candidates.size()) + " candidate wheel joints (" + names +
               "); name the two drive wheels: left_wheel_joint and right_wheel_joint in a "
               "scenario's robot_model or a world file's robots.models.<name>");
    }
    std::size_t left = candidates[0];
    std::size_t right = candidates[1];
    if (joints[left].anchor_in_root_m.y < joints[right].anchor_in_root_m.y) std::swap(left, right);
    return {left, right};
  }

  void check_wheel(std::size_t w) const {
    const JointSpec& j = model_.joints_[w];
    const std::string el = joint_el(j.name);
    if (j.type != JointType::kHinge || j.limited) {
      fail(el, "a wheel joint must be continuous");
    }
    if (!(j.effort_limit > 0.0) || !(j.velocity_limit > 0.0)) {
      fail(el + " <limit>", "a wheel joint needs effort > 0 and velocity > 0");
    }
    if (std::abs(j.axis_in_root.y) < 0.9) fail(el + " <axis>", "a wheel axis must be lateral (y)");
    if (j.parent_body != 0) fail(el, "a wheel must be attached to the root body");
    if (wheel_shape_radius(model_.bodies_[j.child_body]) <= 0.0) {
      fail(link_el(model_.bodies_[j.child_body].name),
           "a wheel link needs a cylinder or sphere collision (its radius is the wheel radius)");
    }
  }

  void adopt_wheels(std::size_t left, std::size_t right) {
    const auto& joints = model_.joints_;
    const double sep = joints[left].anchor_in_root_m.y - joints[right].anchor_in_root_m.y;
    if (!(sep > 1e-4)) {
      fail(joint_el(joints[left].name), "left wheel must be at larger y than the right wheel");
    }
    const double rl = wheel_shape_radius(model_.bodies_[joints[left].child_body]);
    const double rr = wheel_shape_radius(model_.bodies_[joints[right].child_body]);
    if (std::abs(rl - rr) > 0.01 * std::max(rl, rr)) {
      fail(joint_el(joints[right].name), "left and right wheel radii differ");
    }
    model_.left_wheel_joint_ = left;
    model_.right_wheel_joint_ = right;
    model_.left_wheel_sign_ = joints[left].axis_in_root.y > 0 ? 1 : -1;
    model_.right_wheel_sign_ = joints[right].axis_in_root.y > 0 ? 1 : -1;
    model_.wheel_radius_m_ = 0.5 * (rl + rr);
    model_.wheel_separation_m_ = sep;
    model_.max_wheel_speed_radps_ =
        std::min(joints[left].velocity_limit, joints[right].velocity_limit);
    model_.max_wheel_torque_nm_ = std::min(joints[left].effort_limit, joints[right].effort_limit);
    // A wheel touches the floor at one point: its collision becomes a sphere of the wheel radius
    // (a cylinder lying on a plane gives several jittering contacts and costs solver rows).
    for (std::size_t w : {left, right}) {
      for (auto& s : model_.bodies_[joints[w].child_body].shapes) {
        s.material = Material::kWheel;
        if (s.type == ShapeType::kCylinder) {
          s.type = ShapeType::kSphere;
          s.size_m = {s.size_m.x, 0.0, 0.0};
        }
      }
    }
  }

  void compute_rest_height() {
    double min_z = 0.0;
    bool any = false;
    for (std::size_t b = 0; b < model_.bodies_.size(); ++b) {
      for (const auto& s : model_.bodies_[b].shapes) {
        const auto& q = s.pose_in_body.orientation;
        const auto& p = s.pose_in_body.position_m;
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        t.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
        t.translation() = Eigen::Vector3d(p.x, p.y, p.z);
        const Eigen::Isometry3d w = body_in_root_[b] * t;
        const Eigen::Matrix3d& r = w.linear();
        double extent = 0.0;
        switch (s.type) {
          case ShapeType::kSphere:
            extent = s.size_m.x;
            break;
          case ShapeType::kBox:
            extent = 0.5 * (std::abs(r(2, 0)) * s.size_m.x + std::abs(r(2, 1)) * s.size_m.y +
                            std::abs(r(2, 2)) * s.size_m.z);
            break;
          case ShapeType::kCylinder:
            extent = std::abs(r(2, 2)) * 0.5 * s.size_m.z +
                     std::sqrt(std::max(0.0, 1.0 - r(2, 2) * r(2, 2))) * s.size_m.x;
            break;
        }
        // Horizontal reach: the shape's bounding sphere (boxes: their xy half-diagonal).
        double reach = s.size_m.x;
        if (s.type == ShapeType::kBox) reach = 0.5 * std::hypot(s.size_m.x, s.size_m.y);
        if (s.type == ShapeType::kCylinder) reach = std::hypot(s.size_m.x, 0.5 * s.size_m.z);
        model_.footprint_radius_m_ =
            std::max(model_.footprint_radius_m_,
                     std::hypot(w.translation().x(), w.translation().y()) + reach);
        const double z = w.translation().z() - extent;
        min_z = any ? std::min(min_z, z) : z;
        any = true;
      }
    }
    if (!any) fail("<robot name=\"" + model_.name_ + "\">", "no collision geometry");
    model_.rest_height_m_ = -min_z;
  }

  const urdf::ModelInterface& urdf_;
  std::string source_;
  WheelJointNames wheel_names_;
  RobotModel model_;
  std::vector<LinkInfo> links_;
  std::vector<std::string> heads_;
  std::vector<Eigen::Isometry3d> body_in_root_;
  std::vector<urdf::JointConstSharedPtr> movable_joints_;
};

RobotModel RobotModel::load_file(const std::string& path, const WheelJointNames& wheels) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path, wheels);
}

RobotModel RobotModel::load_string(const std::string& urdf_xml, const std::string& source_name,
                                   const WheelJointNames& wheels) {
  if (const int line = line_past_max_depth(urdf_xml)) {
    throw ModelError(source_name + ":" + std::to_string(line) + ": invalid URDF: elements nested " +
                     "deeper than " + std::to_string(kMaxXmlDepth) + " levels");
  }
  if (const int line = line_of_bad_utf8(urdf_xml)) {
    throw ModelError(source_name + ":" + std::to_string(line) +
                     ": invalid URDF: not UTF-8 (a byte outside a well-formed sequence)");
  }
  // urdfdom either misreports tree errors (a loop is "no root link") or silently keeps the
  // last of two parents: check the joint graph first.
  const std::string tree = diagnose_tree(urdf_xml);
  if (!tree.empty()) throw ModelError(source_name + ": invalid URDF: " + tree);
  urdf::ModelInterfaceSharedPtr urdf;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    CapturingHandler handler;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    try {
      urdf = urdf::parseURDF(urdf_xml);
    } catch (const std::exception& e) {
      handler.messages += std::string(handler.messages.empty() ? "" : "; ") + e.what();
    }
    console_bridge::useOutputHandler(previous);
    messages = handler.messages;
  }
  if (!urdf || !messages.empty()) {
    throw ModelError(source_name + ": invalid URDF: " +
                     (messages.empty() ? std::string("urdfdom gave no reason") : messages));
  }
  return RobotModelBuilder(*urdf, source_name, wheels).build();
}

double RobotModel::total_mass_kg() const {
  double m = 0.0;
  for (const auto& b : bodies_) m += b.mass_kg;
  return m;
}

}  // namespace ode_world
