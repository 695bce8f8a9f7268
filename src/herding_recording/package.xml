<?xml version="1.0"?>
<package format="3">
  <name>herding_recording</name>
  <version>0.1.0</version>
  <description>Records DDS topics to MCAP as they crossed the wire as ROS 2 bags (serialized CDR with ros2msg schemas and the metadata rosbag2 writes, written atomically): the experiment runner's bus.mcap and robot_bridge's fleet recordings. Its MCAP reader and schema-only CDR decoder read recordings back (experiment_runner judge, and the tests that check recordings).</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_dds</depend>
  <depend>herding_msgs</depend>
  <depend>zlib</depend>
  <!-- the CDR decoder returns JSON -->
  <depend>nlohmann-json-dev</depend>
  <!-- the rosbag2 metadata and offered_qos_profiles are YAML, written as rosbag2 does -->
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <test_depend>herding_testing</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
