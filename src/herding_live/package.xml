<?xml version="1.0"?>
<package format="3">
  <name>herding_live</name>
  <version>0.1.0</version>
  <description>The live view: a Foxglove WebSocket server (foxglove.websocket.v1) that serves the bus as it runs - every recorded topic as CDR with its schema, a foxglove.SceneUpdate of the arena and robots, and sim time - for experiment_runner run --live.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_dds</depend>
  <depend>herding_msgs</depend>
  <depend>herding_recording</depend>
  <depend>nlohmann-json-dev</depend>
  <!-- the WebSocket server (header-only), on standalone Asio -->
  <depend>libwebsocketpp-dev</depend>
  <depend>asio</depend>
  <test_depend>gtest</test_depend>
  <test_depend>herding_testing</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
