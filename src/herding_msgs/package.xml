<?xml version="1.0"?>
<package format="3">
  <name>herding_msgs</name>
  <version>0.1.0</version>
  <description>Message types of the herding workspace in IDL (ROS 2 rmw_cyclonedds naming), compiled by idlc into an installed library, with the equivalent ROS 2 .msg files, and the one ArenaInfo builder (from herding_geometry's arena).</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_dds</depend>
  <depend>herding_geometry</depend>
  <!-- ROS 2's cyclonedds (Debian: cyclonedds-dev), idlc included (Debian: cyclonedds-tools) -->
  <depend>cyclonedds</depend>
  <test_depend>gtest</test_depend>
  <test_depend>herding_testing</test_depend>
  <test_depend>ament_index_cpp</test_depend>
  <!-- as rosidl interface packages are: ROS 2 build tools group them by this -->
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
