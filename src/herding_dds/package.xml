<?xml version="1.0"?>
<package format="3">
  <name>herding_dds</name>
  <version>0.1.0</version>
  <description>A thin C++17 layer over the Cyclone DDS C API: RAII entities, typed readers and writers, waitsets, QoS profiles, status callbacks, and the built-in loopback-only configuration.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <!-- ROS 2's cyclonedds (Debian: cyclonedds-dev), idlc included (Debian: cyclonedds-tools) -->
  <depend>cyclonedds</depend>
  <!-- OpenSSL 3: an identity's certificate validity, checked before Cyclone is handed it -->
  <depend>libssl-dev</depend>
  <test_depend>gtest</test_depend>
  <test_depend>herding_testing</test_depend>
  <!-- tools/make-security makes the DDS Security credentials; the attack tests run it -->
  <exec_depend>openssl</exec_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
