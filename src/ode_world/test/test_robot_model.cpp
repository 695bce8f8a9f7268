#include "ode_world/robot_model.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <regex>
#include <string>

namespace ode_world {
namespace {

const std::string kSource = ODE_WORLD_SOURCE_DIR;
const std::string kMiroSot = kSource + "/urdf/mirosot_robot.urdf";
const std::string kAlt = kSource + "/test/data/alt_diffdrive.urdf";

std::string read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// Loads a mutated copy of the MiroSot URDF and returns the error text ("" when it loads).
std::string error_of(const std::string& name, const std::string& text,
                     const WheelJointNames& wheels = {}) {
  const std::string path = write_temp(name, text);
  const auto start = std::chrono::steady_clock::now();
  try {
    RobotModel::load_file(path, wheels);
  } catch (const ModelError& e) {
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5)) << "hang?";
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << "error must name the file: " << what;
    return what;
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// Tests that the shipped robot becomes chassis + 2 wheels with the URDF's masses, the id plate
// merged into the chassis through its fixed joint.
TEST(RobotModel, ShippedRobotMassesComeFromUrdf) {
  const RobotModel m = RobotModel::load_file(kMiroSot);
  ASSERT_EQ(m.bodies().size(), 3u);
  ASSERT_EQ(m.joints().size(), 2u);
  EXPECT_EQ(m.bodies()[0].name, "base_link");
  EXPECT_EQ(m.bodies()[0].links.size(), 2u);  // base_link + id_plate
  EXPECT_NEAR(m.bodies()[0].mass_kg, 0.44, 1e-12);
  EXPECT_NEAR(m.total_mass_kg(), 0.50, 1e-12);
  // Merged CoM: (0.43 * (-0.006, 0, 0.018) + 0.01 * (0, 0, 0.0505)) / 0.44.
  const Vec3& c = m.bodies()[0].pose_in_root.position_m;
  EXPECT_NEAR(c.x, 0.43 * -0.006 / 0.44, 1e-12);
  EXPECT_NEAR(c.z, (0.43 * 0.018 + 0.01 * 0.0505) / 0.44, 1e-12);
  // Parallel-axis theorem: ixx = 3.53e-4 + 4.7e-6 + 0.43 d1^2 + 0.01 d2^2 (z offsets).
  const double d1 = 0.018 - c.z;
  const double d2 = 0.0505 - c.z;
  const double dx1 = -0.006 - c.x;
  const double dx2 = 0.0 - c.x;
  EXPECT_NEAR(m.bodies()[0].inertia_kgm2[0], 3.53e-4 + 4.7e-6 + 0.43 * d1 * d1 + 0.01 * d2 * d2,
              1e-12);
  EXPECT_NEAR(m.bodies()[0].inertia_kgm2[2], 4.03e-4 + 9.4e-6 + 0.43 * dx1 * dx1 + 0.01 * dx2 * dx2,
              1e-12);
  EXPECT_NEAR(m.bodies()[1].mass_kg, 0.03, 1e-12);
  EXPECT_NEAR(m.bodies()[1].inertia_kgm2[1], 7.59e-6, 1e-15);
}

// Tests that the wheel joints, radius, separation and limits are found in the shipped model.
TEST(RobotModel, ShippedRobotWheels) {
  const RobotModel m = RobotModel::load_file(kMiroSot);
  EXPECT_EQ(m.joints()[m.left_wheel_joint()].name, "left_wheel_joint");
  EXPECT_EQ(m.joints()[m.right_wheel_joint()].name, "right_wheel_joint");
  EXPECT_DOUBLE_EQ(m.wheel_radius_m(), 0.0225);
  EXPECT_DOUBLE_EQ(m.wheel_separation_m(), 0.065);
  EXPECT_DOUBLE_EQ(m.max_wheel_speed_radps(), 40.0);
  EXPECT_DOUBLE_EQ(m.max_wheel_torque_nm(), 0.012);
  EXPECT_EQ(m.left_wheel_sign(), 1);
  EXPECT_EQ(m.right_wheel_sign(), 1);
  EXPECT_NEAR(m.rest_height_m(), 0.0225, 1e-12);
  // The wheel contact spheres (y = 32.5 mm, r = 22.5 mm) reach furthest.
  EXPECT_NEAR(m.footprint_radius_m(), 0.055, 1e-9);
  // Within the MiroSot 7.5 cm cube.
  EXPECT_NEAR(m.max_linear_mps(), 0.9, 1e-12);
}

// Tests that URDF rpy rotations become ODE (w, x, y, z) quaternions: the wheel tyre cylinder
// rolled +90 degrees about x, and the tyre is turned into a one-contact sphere.
TEST(RobotModel, QuaternionOrderIsConverted) {
  const RobotModel m = RobotModel::load_file(kMiroSot);
  ASSERT_EQ(m.bodies()[1].shapes.size(), 1u);
  const Shape& tyre = m.bodies()[1].shapes[0];
  EXPECT_EQ(tyre.material, Material::kWheel);
  EXPECT_EQ(tyre.type, ShapeType::kSphere);
  EXPECT_NEAR(tyre.pose_in_body.orientation.w, std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(tyre.pose_in_body.orientation.x, std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(tyre.pose_in_body.orientation.y, 0.0, 1e-12);
  // Skids are low-friction caster material, the chassis box is body material.
  int casters = 0;
  for (const Shape& s : m.bodies()[0].shapes) casters += s.material == Material::kCaster;
  EXPECT_EQ(casters, 2);
}

// Tests that a differently built URDF (massless root, rolled wheel frames, reversed right
// axis, an extra continuous sensor joint) loads without naming anything.
TEST(RobotModel, OtherDiffDriveUrdfNeedsNoCodeChange) {
  const RobotModel m = RobotModel::load_file(kAlt);
  EXPECT_EQ(m.joints()[m.left_wheel_joint()].name, "wheel_left_joint");
  EXPECT_EQ(m.joints()[m.right_wheel_joint()].name, "wheel_right_joint");
  EXPECT_EQ(m.left_wheel_sign(), 1);
  EXPECT_EQ(m.right_wheel_sign(), 1);  // rolled +90 with axis -z is +y as well
  EXPECT_NEAR(m.wheel_radius_m(), 0.033, 1e-12);
  EXPECT_NEAR(m.wheel_separation_m(), 0.16, 1e-12);
  ASSERT_EQ(m.bodies().size(), 5u);  // footprint+base, two wheels, lidar, flap
  EXPECT_EQ(m.bodies()[0].name, "base_footprint");
  EXPECT_NEAR(m.bodies()[0].mass_kg, 1.0, 1e-12);
  EXPECT_NEAR(m.bodies()[0].pose_in_root.position_m.z, 0.05, 1e-12);
  EXPECT_NEAR(m.rest_height_m(), 0.0, 1e-9);  // wheels and skid reach z = 0 of the footprint
  bool damped = false;
  bool limited = false;
  for (const JointSpec& j : m.joints()) {
    damped |= (j.name == "lidar_joint" && j.damping == 0.001);
    if (j.name == "flap_joint") {
      limited = j.limited && j.lower == -0.5 && j.upper == 0.25 && j.friction == 0.001;
      EXPECT_NEAR(j.anchor_in_root_m.z, 0.09, 1e-12);  // 0.01 footprint offset + 0.08
    }
  }
  EXPECT_TRUE(damped);
  EXPECT_TRUE(limited);
}

// Tests that wheel joints named in the configuration are used, and a wrong name is an error
// naming the joint.
TEST(RobotModel, NamedWheelJoints) {
  const RobotModel m = RobotModel::load_file(kMiroSot, {"left_wheel_joint", "right_wheel_joint"});
  EXPECT_EQ(m.joints()[m.left_wheel_joint()].name, "left_wheel_joint");
  const std::string e = error_of("named.urdf", read(kMiroSot), {"left_wheel_joint", "nope"});
  EXPECT_NE(e.find("<joint name=\"nope\">"), std::string::npos) << e;
}

// Tests that a missing file is an error naming it.
TEST(RobotModelErrors, MissingFile) {
  try {
    RobotModel::load_file("/nonexistent/robot.urdf");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
}

// Tests that a joint whose parent link does not exist is an error naming that link.
TEST(RobotModelErrors, MissingLink) {
  const std::string e = error_of(
      "missing_link.urdf",
      replace(read(kMiroSot), "<parent link=\"base_link\"/>\n    <child link=\"left_wheel\"/>",
              "<parent link=\"ghost_link\"/>\n    <child link=\"left_wheel\"/>"));
  EXPECT_NE(e.find("ghost_link"), std::string::npos) << e;
}

// Tests that a joint loop (a link that is its ancestor's parent) is an error, not a hang.
TEST(RobotModelErrors, JointLoop) {
  std::string text = read(kMiroSot);
  text = replace(text, "</robot>",
                 "<joint name=\"loop_joint\" type=\"fixed\"><parent link=\"left_wheel\"/>"
                 "<child link=\"base_link\"/></joint>\n</robot>");
  const std::string e = error_of("loop.urdf", text);
  EXPECT_NE(e.find("joint loop"), std::string::npos) << e;
  EXPECT_NE(e.find("'loop_joint'"), std::string::npos) << e;
  EXPECT_NE(e.find("'left_wheel_joint'"), std::string::npos) << e;
  // A second parent for a link names both joints.
  std::string two =
      replace(read(kMiroSot), "</robot>",
              "<joint name=\"second_parent\" type=\"fixed\"><parent link=\"right_wheel\"/>"
              "<child link=\"left_wheel\"/></joint>\n</robot>");
  const std::string e2 = error_of("two_parents.urdf", two);
  EXPECT_NE(e2.find("second_parent"), std::string::npos) << e2;
  EXPECT_NE(e2.find("left_wheel_joint"), std::string::npos) << e2;
}

// Tests that a NaN length is an error naming the element that holds it.
TEST(RobotModelErrors, NanLength) {
  const std::string e = error_of(
      "nan.urdf", replace(read(kMiroSot), "<origin xyz=\"0 0.0325 0\"", "<origin xyz=\"0 nan 0\""));
  EXPECT_NE(e.find("left_wheel_joint"), std::string::npos) << e;
  const std::string e2 =
      error_of("nan_box.urdf",
               replace(read(kMiroSot), "size=\"0.075 0.075 0.065\"", "size=\"0.075 NaN 0.065\""));
  EXPECT_NE(e2.find("base_link"), std::string::npos) << e2;
  const std::string e3 = error_of(
      "nan_mass.urdf", replace(read(kMiroSot), "<mass value=\"0.43\"/>", "<mass value=\"nan\"/>"));
  EXPECT_NE(e3.find("mass"), std::string::npos) << e3;
}

// Tests that a model without wheel joints is an error saying so.
TEST(RobotModelErrors, NoWheels) {
  std::string text = read(kMiroSot);
  text = replace(text, "name=\"left_wheel_joint\" type=\"continuous\"",
                 "name=\"left_wheel_joint\" type=\"fixed\"");
  text = replace(text, "name=\"right_wheel_joint\" type=\"continuous\"",
                 "name=\"right_wheel_joint\" type=\"fixed\"");
  const std::string e = error_of("no_wheels.urdf", text);
  EXPECT_NE(e.find("no wheels"), std::string::npos) << e;
  EXPECT_NE(e.find("mirosot_robot"), std::string::npos) << e;
}

// Tests that a wheel without velocity/effort limits is refused, naming the joint's <limit>.
TEST(RobotModelErrors, WheelWithoutLimits) {
  const std::string e = error_of(
      "no_limit.urdf", replace(read(kMiroSot), "<limit effort=\"0.012\" velocity=\"40.0\"/>", ""));
  EXPECT_NE(e.find("left_wheel_joint"), std::string::npos) << e;
  EXPECT_NE(e.find("<limit>"), std::string::npos) << e;
}

// Tests that bad inertia (non positive definite, triangle inequality) names the link.
TEST(RobotModelErrors, BadInertia) {
  const std::string e = error_of(
      "bad_inertia.urdf",
      replace(read(kMiroSot),
              "ixx=\"3.53e-4\" ixy=\"0\" ixz=\"0\" iyy=\"3.53e-4\" iyz=\"0\" izz=\"4.03e-4\"",
              "ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" iyy=\"1e-5\" iyz=\"0\" izz=\"4.03e-4\""));
  EXPECT_NE(e.find("base_link"), std::string::npos) << e;
  EXPECT_NE(e.find("triangle"), std::string::npos) << e;
  const std::string e2 = error_of(
      "zero_mass.urdf", replace(read(kMiroSot), "<mass value=\"0.43\"/>", "<mass value=\"0\"/>"));
  EXPECT_NE(e2.find("base_link"), std::string::npos) << e2;
}

// Tests that garbage, empty and mesh-only files are errors, not crashes.
TEST(RobotModelErrors, MalformedXmlAndUnsupportedGeometry) {
  EXPECT_NE(error_of("garbage.urdf", "<robot name=\"x\"><link name=").find("garbage.urdf"),
            std::string::npos);
  EXPECT_FALSE(error_of("empty.urdf", "").empty());
  EXPECT_FALSE(
      error_of("number.urdf", replace(read(kMiroSot), "0.0325 0\"", "0.03x25 0\"")).empty());
  const std::string e =
      error_of("mesh.urdf", replace(read(kMiroSot), "<box size=\"0.075 0.075 0.065\"/>",
                                    "<mesh filename=\"chassis.stl\"/>"));
  EXPECT_NE(e.find("mesh"), std::string::npos) << e;
  EXPECT_NE(e.find("base_link"), std::string::npos) << e;
}

// Tests that a moving link without <inertial> and duplicate names are errors naming them.
TEST(RobotModelErrors, MissingInertialAndDuplicates) {
  std::string text = read(kMiroSot);
  const auto start = text.find("<link name=\"left_wheel\">");
  const auto from = text.find("<inertial>", start);
  const auto to = text.find("</inertial>", from) + std::string("</inertial>").size();
  text.erase(from, to - from);
  const std::string e = error_of("no_inertial.urdf", text);
  EXPECT_NE(e.find("left_wheel"), std::string::npos) << e;
  EXPECT_NE(e.find("inertial"), std::string::npos) << e;
  const std::string dup =
      replace(read(kMiroSot), "<link name=\"right_wheel\">", "<link name=\"left_wheel\">");
  const std::string e2 = error_of("duplicate.urdf", dup);
  EXPECT_NE(e2.find("left_wheel"), std::string::npos) << e2;
}

// Tests that a floating joint is refused naming the joint.
TEST(RobotModelErrors, UnsupportedJointType) {
  const std::string e =
      error_of("floating.urdf", replace(read(kMiroSot), "name=\"id_plate_joint\" type=\"fixed\"",
                                        "name=\"id_plate_joint\" type=\"floating\""));
  EXPECT_NE(e.find("id_plate_joint"), std::string::npos) << e;
}

// Tests that a URDF nested 100k elements deep is refused before TinyXML parses it (whose
// recursion overflowed the stack), naming the line, and that the real model, with comments
// and quoted '>' in attributes, is not affected by the bound.
TEST(RobotModelErrors, DeepNestingIsRefusedBeforeParsing) {
  std::string deep = "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n";
  for (int i = 0; i < 100000; ++i) deep += "<link name=\"l\">";
  const std::string e = error_of("deep.urdf", deep);
  EXPECT_NE(e.find("deep.urdf:3: invalid URDF: elements nested deeper than 64"), std::string::npos)
      << e;
  const std::string ok = replace(read(kMiroSot), "</robot>",
                                 "<!-- <a><b><c> --><material name=\"a>b\">"
                                 "<color rgba=\"1 0 0 1\"/></material>\n</robot>");
  EXPECT_NO_THROW(ode_world::RobotModel::load_string(ok, "ok.urdf"));
}

// Tests that text that is not UTF-8 is refused, naming the line, before TinyXML reads it (it
// read past the end for a lead byte last: corpus/urdf/crash-utf8-lead-byte-at-end), while
// well-formed multi-byte characters pass.
TEST(RobotModelErrors, NonUtf8IsRefusedBeforeParsing) {
  const std::string cut = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n<link name=\"a\xd0";
  const std::string e = error_of("cut.urdf", cut);
  EXPECT_NE(e.find("cut.urdf:3: invalid URDF: not UTF-8"), std::string::npos) << e;
  EXPECT_NE(error_of("latin1.urdf", "<robot name=\"caf\xe9\"/>").find("latin1.urdf:1: "),
            std::string::npos);
  const std::string ok =
      replace(read(kMiroSot), "</robot>",
              "<!-- Colour \xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x91 -->\n</robot>");
  EXPECT_NO_THROW(ode_world::RobotModel::load_string(ok, "ok.urdf"));
}

}  // namespace
}  // namespace ode_world
