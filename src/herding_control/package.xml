<?xml version="1.0"?>
<package format="3">
  <name>herding_control</name>
  <version>0.1.0</version>
  <description>The robots' control code, free of DDS and of physics: world snapshots, the perception model, timed faults, the heading controller, the peer tracker, the dog and sheep brains (RobotController), the agent configuration and one kinematic point world. dog_agent and sheep_agent run it over DDS; experiment_runner's in-process engine runs the very same code.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_cli</depend>
  <build_depend>herding_stats</build_depend>
  <exec_depend>herding_stats</exec_depend>
  <depend>herding_geometry</depend>
  <depend>immune_core</depend>
  <depend>herding_config</depend>
  <depend>eigen</depend>
  <build_depend>cli11</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>herding_testing</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
