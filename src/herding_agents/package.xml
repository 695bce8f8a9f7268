<?xml version="1.0"?>
<package format="3">
  <name>herding_agents</name>
  <version>0.1.0</version>
  <description>DDS runtime of the control library (herding_control): the dog_agent and sheep_agent processes, lockstep command loop, sample validation, bus diagnostics, ImmuneSignal peer exchange with liveliness, strategy plugins; executables dog_agent and sheep_agent.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_cli</depend>
  <depend>herding_control</depend>
  <depend>herding_dds</depend>
  <depend>herding_msgs</depend>
  <depend>immune_core</depend>
  <depend>eigen</depend>
  <build_depend>cli11</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>ode_world</test_depend>
  <test_depend>herding_testing</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
