<?xml version="1.0"?>
<package format="3">
  <name>ode_world</name>
  <version>0.1.0</version>
  <description>ODE rigid-body world of URDF differential-drive micro-robots on a MiroSot field: library (no DDS), shipped robot URDF, YAML world configuration, tests and benchmark.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>herding_cmake</build_depend>

  <depend>herding_cli</depend>
  <depend>opende</depend>
  <depend>liburdfdom-dev</depend>
  <depend>liburdfdom-headers-dev</depend>
  <depend>libconsole-bridge-dev</depend>
  <depend>herding_config</depend>
  <depend>herding_geometry</depend>
  <depend>herding_dds</depend>
  <depend>herding_msgs</depend>
  <depend>cli11</depend>
  <build_depend>eigen</build_depend>

  <test_depend>gtest</test_depend>
  <test_depend>herding_testing</test_depend>
  <test_depend>benchmark</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
