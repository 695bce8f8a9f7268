<?xml version="1.0"?>
<package format="3">
  <name>herding_geometry</name>
  <version>0.1.0</version>
  <description>The workspace's one vocabulary for the field and the robots: the arena (bounds, walls with height and thickness, corner triangles, circular obstacles, the safety zone, the walls' inner faces), the robot Role and wrap_angle. No DDS, no physics, no algorithms: ode_world, robot_bridge, herding_msgs, herding_control and experiment_runner all build on it.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
