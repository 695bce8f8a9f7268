// A differential-drive robot described by URDF, reduced to what the ODE world builds: rigid
// bodies (fixed joints merged), hinge/slider joints, collision shapes and the two drive wheels.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace ode_world {

// Thrown for a missing or malformed URDF; what() names the file and the offending element.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// ODE order (w, x, y, z); URDF's x, y, z, w is converted on load.
struct Quat {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

struct Pose3 {
  Vec3 position_m;
  Quat orientation;
};

enum class ShapeType { kBox, kCylinder, kSphere };

// Contact material of a shape. Wheel links are kWheel; collisions named "caster*" or "skid*"
// are kCaster (low friction); everything else is kBody.
enum class Material { kBody, kWheel, kCaster };

struct Shape {
  ShapeType type = ShapeType::kBox;
  // Box: full x, y, z lengths. Cylinder: radius in x, length in z (axis along local z).
  // Sphere: radius in x.
  Vec3 size_m;
  Pose3 pose_in_body;  // relative to the body frame (origin at the body's centre of mass)
  Material material = Material::kBody;
  std::string link;       // URDF link it came from
  std::string collision;  // URDF collision name (may be empty)
};

// One rigid body: a URDF link plus every link merged into it through fixed joints.
struct BodySpec {
  std::string name;                // the link that heads the merged group
  std::vector<std::string> links;  // all merged links, head first
  double mass_kg = 0.0;
  // Inertia about the centre of mass in body axes: ixx, iyy, izz, ixy, ixz, iyz (kg m^2).
  std::array<double, 6> inertia_kgm2{};
  // Body frame (origin at the centre of mass, axes of the head link) in the root link frame
  // with all joints at zero.
  Pose3 pose_in_root;
  std::vector<Shape> shapes;
};

enum class JointType { kHinge, kSlider };

struct JointSpec {
  std::string name;
  JointType type = JointType::kHinge;
  std::size_t parent_body = 0;
  std::size_t child_body = 0;
  Vec3 anchor_in_root_m;  // joint origin in the root link frame
  Vec3 axis_in_root;      // unit axis in the root link frame
  bool limited = false;   // revolute/prismatic: position limits apply
  double lower = 0.0;
  double upper = 0.0;
  double effort_limit = 0.0;    // N m or N, 0 when absent
  double velocity_limit = 0.0;  // rad/s or m/s, 0 when absent
  double damping = 0.0;         // N m s/rad (viscous)
  double friction = 0.0;        // N m (Coulomb)
};

// Names of the drive wheel joints; empty names mean "find them in the model".
struct WheelJointNames {
  std::string left;
  std::string right;
};

class RobotModel {
 public:
  // Parses a URDF file. Throws ModelError naming the file and element on any problem.
  static RobotModel load_file(const std::string& path, const WheelJointNames& wheels = {});
  // Parses URDF text; source_name is used in error messages in place of a file name.
  static RobotModel load_string(const std::string& urdf_xml, const std::string& source_name,
                                const WheelJointNames& wheels = {});

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::vector<BodySpec>& bodies() const { return bodies_; }  // bodies()[0] is the root
  const std::vector<JointSpec>& joints() const { return joints_; }
  std::size_t left_wheel_joint() const { return left_wheel_joint_; }
  std::size_t right_wheel_joint() const { return right_wheel_joint_; }
  // +1 when a positive joint rate drives that wheel forward, -1 when it drives it backward.
  int left_wheel_sign() const { return left_wheel_sign_; }
  int right_wheel_sign() const { return right_wheel_sign_; }

  double wheel_radius_m() const { return wheel_radius_m_; }
  double wheel_separation_m() const { return wheel_separation_m_; }
  double max_wheel_speed_radps() const { return max_wheel_speed_radps_; }
  double max_wheel_torque_nm() const { return max_wheel_torque_nm_; }
  double max_linear_mps() const { return max_wheel_speed_radps_ * wheel_radius_m_; }
  double max_angular_radps() const { return 2.0 * max_linear_mps() / wheel_separation_m_; }
  double total_mass_kg() const;
  // Height of the root link origin above the floor when every collision shape is above it and
  // the lowest one touches it.
  double rest_height_m() const { return rest_height_m_; }
  // Radius about the root origin, in the floor plane, that holds every collision shape.
  double footprint_radius_m() const { return footprint_radius_m_; }

 private:
  RobotModel() = default;

  std::string name_;
  std::string source_;
  std::vector<BodySpec> bodies_;
  std::vector<JointSpec> joints_;
  std::size_t left_wheel_joint_ = 0;
  std::size_t right_wheel_joint_ = 0;
  int left_wheel_sign_ = 1;
  int right_wheel_sign_ = 1;
  double wheel_radius_m_ = 0.0;
  double wheel_separation_m_ = 0.0;
  double max_wheel_speed_radps_ = 0.0;
  double max_wheel_torque_nm_ = 0.0;
  double rest_height_m_ = 0.0;
  double footprint_radius_m_ = 0.0;

  friend class RobotModelBuilder;
};

}  // namespace ode_world
