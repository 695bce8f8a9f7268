<?xml version="1.0"?>
<package format="3">
  <name>robot_bridge</name>
  <version>0.1.0</version>
  <description>Drives a real robot fleet with the unchanged agents: stands where ode_world stands on the bus. ROS 2 robots (Odometry/PoseStamped in, Twist out, rmw_cyclonedds naming) and overhead-camera micro-robots (UDP vision in, radio frames out), always-on safety, and an ODE fleet emulator speaking the camera/radio protocol.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_cli</depend>
  <depend>herding_dds</depend>
  <depend>herding_geometry</depend>
  <depend>herding_msgs</depend>
  <depend>herding_recording</depend>
  <depend>herding_live</depend>
  <depend>ode_world</depend>
  <!-- ROS 2's cyclonedds (Debian: cyclonedds-dev), idlc included (Debian: cyclonedds-tools) -->
  <depend>cyclonedds</depend>
  <depend>herding_config</depend>
  <depend>zlib</depend>
  <depend>libssl-dev</depend>
  <build_depend>cli11</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>herding_agents</test_depend>
  <test_depend>herding_testing</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
