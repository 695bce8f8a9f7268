<?xml version="1.0"?>
<package format="3">
  <name>herding_agents</name>
  <version>0.1.0</version>
  <description>Runtime that turns immune_core dog strategies and sheep models into DDS processes: perception model, heading controller, lockstep command loop, ImmuneSignal peer exchange with liveliness, strategy plugins; executables dog_agent and sheep_agent.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_dds</depend>
  <depend>herding_msgs</depend>
  <depend>immune_core</depend>
  <depend>yaml-cpp</depend>
  <depend>eigen</depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>ode_world</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
