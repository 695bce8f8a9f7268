cmake_minimum_required(VERSION 3.16)
project(robot_bridge VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(CycloneDDS REQUIRED)
find_package(herding_dds REQUIRED)
find_package(herding_geometry REQUIRED)
find_package(herding_msgs REQUIRED)
find_package(herding_recording REQUIRED)
find_package(herding_live REQUIRED)
find_package(ode_world REQUIRED)
find_package(herding_config REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED)  # HMAC-SHA256 of authenticated fleet frames
find_package(CLI11 REQUIRED)
find_package(herding_cli REQUIRED)
find_package(Threads REQUIRED)

# ROS 2 message types with rmw_cyclonedds naming; builtin_interfaces/Time comes from
# herding_msgs (its IDL is installed; its generated code lives in libherding_msgs), so the
# nested Time_ is not compiled twice.
set(_herding_msgs_idl ${herding_msgs_DIR}/../idl)
set(_ros_idl
  geometry_msgs/msg/Vector3 geometry_msgs/msg/Twist geometry_msgs/msg/Point
  geometry_msgs/msg/Quaternion geometry_msgs/msg/Pose geometry_msgs/msg/PoseStamped
  geometry_msgs/msg/PoseWithCovariance geometry_msgs/msg/TwistWithCovariance
  std_msgs/msg/Header std_msgs/msg/Bool nav_msgs/msg/Odometry)
set(_idl_files "")
foreach(_t ${_ros_idl})
  list(APPEND _idl_files ${CMAKE_CURRENT_SOURCE_DIR}/idl/${_t}.idl)
endforeach()
# @final everywhere: XCDR1, which ROS 2 nodes match.
idlc_generate(TARGET robot_bridge_idl FILES ${_idl_files}
              BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl ${_herding_msgs_idl}
              DEFAULT_EXTENSIBILITY final)
get_target_property(_generated robot_bridge_idl INTERFACE_SOURCES)
set_source_files_properties(${_generated} PROPERTIES COMPILE_OPTIONS "-w")

# Self-contained IDL of each ROS 2 type the bridge speaks (includes inlined, in dependency
# order): the omgidl texts of the wire types (ros2_idl_schema). Regenerated when an .idl changes.
set(_time ${_herding_msgs_idl}/builtin_interfaces/msg/Time.idl)
set(_g ${CMAKE_CURRENT_SOURCE_DIR}/idl/geometry_msgs/msg)
set(_header ${_time} ${CMAKE_CURRENT_SOURCE_DIR}/idl/std_msgs/msg/Header.idl)
set(_pose ${_g}/Point.idl ${_g}/Quaternion.idl ${_g}/Pose.idl)
set(_schema_std_msgs_Bool ${CMAKE_CURRENT_SOURCE_DIR}/idl/std_msgs/msg/Bool.idl)
set(_schema_geometry_msgs_Twist ${_g}/Vector3.idl ${_g}/Twist.idl)
set(_schema_geometry_msgs_PoseStamped ${_header} ${_pose} ${_g}/PoseStamped.idl)
set(_schema_nav_msgs_Odometry ${_header} ${_pose} ${_g}/PoseWithCovariance.idl ${_g}/Vector3.idl
    ${_g}/Twist.idl ${_g}/TwistWithCovariance.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/idl/nav_msgs/msg/Odometry.idl)
set(_inc "struct Schema { const char* name; const char* text; };\nconstexpr Schema kSchemas[] = {\n")
foreach(_t std_msgs_Bool geometry_msgs_Twist geometry_msgs_PoseStamped nav_msgs_Odometry)
  set(_text "")
  foreach(_f ${_schema_${_t}})
    file(READ ${_f} _part)
    string(REGEX REPLACE "#include[^\n]*\n" "" _part "${_part}")
    string(APPEND _text "${_part}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_f})
  endforeach()
  string(REGEX REPLACE "^([a-z_]+_msgs)_(.*)$" "\\1::msg::dds_::\\2_" _name ${_t})
  string(APPEND _inc "  {\"${_name}\", R\"idl(${_text})idl\"},\n")
endforeach()
string(APPEND _inc "};\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/schemas/ros2_idl_schemas.inc "${_inc}")

# The bridge library: configuration, wire frames, safety, tracking, transports, the bridge.
add_library(robot_bridge SHARED ${_generated}
  src/fleet_config.cpp src/frame_key.cpp src/wire_frames.cpp src/sequence_tracker.cpp src/safety_filter.cpp
  src/fleet_tracker.cpp src/udp_socket.cpp src/radio_link.cpp
  src/udp_fleet_link.cpp src/ros2_types.cpp
  src/ros2_fleet.cpp src/bridge_topics.cpp src/bridge.cpp)
add_dependencies(robot_bridge robot_bridge_idl_generate)
target_include_directories(robot_bridge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(robot_bridge PUBLIC herding_geometry::herding_geometry
                                          herding_msgs::herding_msgs herding_dds::herding_dds
                                          herding_recording::herding_recording
                                          herding_live::herding_live
                                          CycloneDDS::ddsc Threads::Threads
                                          herding_config::herding_config
                                   PRIVATE ZLIB::ZLIB OpenSSL::Crypto)
target_include_directories(robot_bridge PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/schemas)
add_library(robot_bridge::robot_bridge ALIAS robot_bridge)

# The fleet emulator (ODE world behind the camera/radio protocol), a library of its own so the
# bridge does not pull ODE in.
set(_exported robot_bridge)
if(HERDING_PROGRAMS)
add_library(robot_bridge_emulator SHARED src/fleet_emulator.cpp)
target_include_directories(robot_bridge_emulator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(robot_bridge_emulator PUBLIC robot_bridge ode_world::ode_world)
add_library(robot_bridge::robot_bridge_emulator ALIAS robot_bridge_emulator)

add_executable(robot_bridge_node apps/robot_bridge_main.cpp)
set_target_properties(robot_bridge_node PROPERTIES OUTPUT_NAME robot_bridge)
target_link_libraries(robot_bridge_node PRIVATE robot_bridge herding_cli::herding_cli)
add_executable(fleet_emulator apps/fleet_emulator_main.cpp)
target_link_libraries(fleet_emulator PRIVATE robot_bridge_emulator herding_cli::herding_cli)
install(TARGETS robot_bridge_node fleet_emulator RUNTIME DESTINATION lib/${PROJECT_NAME})
install(TARGETS robot_bridge_node fleet_emulator RUNTIME DESTINATION bin)
list(APPEND _exported robot_bridge_emulator)
endif()

herding_export(TARGETS ${_exported}
               DEPENDENCIES "CycloneDDS" "herding_dds" "herding_geometry" "herding_msgs"
                            "herding_recording" "herding_live" "herding_config" "ode_world"
                            "Threads")
foreach(_t ${_ros_idl})
  get_filename_component(_dir ${_t} DIRECTORY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${_t}.h DESTINATION include/${_dir})
endforeach()
install(DIRECTORY idl/ DESTINATION share/${PROJECT_NAME}/idl)
install(DIRECTORY config/ DESTINATION share/${PROJECT_NAME}/config)

if(BUILD_TESTING)
  find_package(herding_testing REQUIRED)
  set(_src ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(_t test_fleet_config test_frame_key test_wire_frames test_sequence_tracker test_safety_filter
             test_fleet_tracker test_radio_link)
    herding_add_gtest(${_t} SOURCES test/${_t}.cpp LIBRARIES robot_bridge)
    target_compile_definitions(${_t} PRIVATE ROBOT_BRIDGE_SOURCE_DIR="${_src}")
  endforeach()
  herding_add_gtest(test_udp_fleet_link SOURCES test/test_udp_fleet_link.cpp
    LIBRARIES robot_bridge)
  herding_add_gtest(test_ros2_fleet SOURCES test/test_ros2_fleet.cpp
    LIBRARIES robot_bridge herding_testing::herding_testing DOMAIN_ID 100)
  herding_add_gtest(test_bridge SOURCES test/test_bridge.cpp
    LIBRARIES robot_bridge herding_testing::herding_testing DOMAIN_ID 101)
  # Counts WorldStates per second over DDS (1 s windows, the best of up to 15 s under load).
  herding_add_gtest(test_world_state_rate SOURCES test/test_world_state_rate.cpp REALTIME
    LIBRARIES robot_bridge DOMAIN_ID 166 TIMEOUT 90)
  herding_add_gtest(test_fleet_emulator SOURCES test/test_fleet_emulator.cpp
    LIBRARIES robot_bridge_emulator ENV "ODE_WORLD_SHARE_DIR=${ode_world_DIR}/../../ode_world")
  herding_add_gtest(test_end_to_end SOURCES test/test_end_to_end.cpp REALTIME
    LIBRARIES robot_bridge_emulator herding_testing::herding_testing DOMAIN_ID 102 TIMEOUT 90
    ENV "ODE_WORLD_SHARE_DIR=${ode_world_DIR}/../../ode_world"
        "ROBOT_BRIDGE_BIN_DIR=${CMAKE_CURRENT_BINARY_DIR}")
  # herding_agents is found at run time only (a test fails without it; package.xml orders the build), so that its state does
  # not decide whether this package builds.
  get_filename_component(_install_root ${CMAKE_INSTALL_PREFIX} DIRECTORY)
  # Real time, like the field: it failed once in CI (sheep pushed into a corner) while
  # experiment_runner's lockstep episodes kept both cores busy; alone it herds in ~5 s.
  herding_add_gtest(test_physical_scenario SOURCES test/test_physical_scenario.cpp REALTIME
    LIBRARIES robot_bridge herding_testing::herding_testing DOMAIN_ID 103 TIMEOUT 100
    ENV "ROBOT_BRIDGE_EXE=$<TARGET_FILE:robot_bridge_node>"
        "ROBOT_BRIDGE_EMULATOR_EXE=$<TARGET_FILE:fleet_emulator>"
        "ROBOT_BRIDGE_DEFAULT_AGENTS_DIR=${_install_root}/herding_agents/lib/herding_agents")
  # The live view with Foxglove's client library: the Node client test_live_view uses, in
  # experiment_runner's test folder (tools/setup runs npm ci there).
  herding_add_gtest(test_live_bridge SOURCES test/test_live_bridge.cpp REALTIME
    LIBRARIES herding_testing::herding_testing DOMAIN_ID 181 TIMEOUT 90)
  target_compile_definitions(test_live_bridge PRIVATE
    ROBOT_BRIDGE_EXE="$<TARGET_FILE:robot_bridge_node>"
    LIVE_CLIENT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../experiment_runner/test/live")
  herding_add_gtest(test_record SOURCES test/test_record.cpp REALTIME
    LIBRARIES robot_bridge herding_recording::testing herding_testing::herding_testing DOMAIN_ID 104 TIMEOUT 90
    ENV "ROBOT_BRIDGE_EXE=$<TARGET_FILE:robot_bridge_node>"
        "ROBOT_BRIDGE_EMULATOR_EXE=$<TARGET_FILE:fleet_emulator>"
        "ODE_WORLD_SHARE_DIR=${ode_world_DIR}/../../ode_world")
  # The program's secured default, --insecure and the UDP key rule (docs/reliability.md).
  herding_add_gtest(test_bridge_security SOURCES test/test_bridge_security.cpp
    LIBRARIES robot_bridge herding_testing::herding_testing DOMAIN_ID 172 TIMEOUT 120
    ENV "ROBOT_BRIDGE_EXE=$<TARGET_FILE:robot_bridge_node>"
        "ROBOT_BRIDGE_EMULATOR_EXE=$<TARGET_FILE:fleet_emulator>"
        "ODE_WORLD_SHARE_DIR=${ode_world_DIR}/../../ode_world")
  herding_add_gtest(test_bridge_topics SOURCES test/test_bridge_topics.cpp
    LIBRARIES robot_bridge herding_recording::testing)
  # The bridge and ode_world's server side by side, each from its own configuration format.
  herding_add_gtest(test_arena_agreement SOURCES test/test_arena_agreement.cpp
    LIBRARIES robot_bridge ode_world::ode_world_server DOMAIN_ID 105
    ENV "ODE_WORLD_SHARE_DIR=${ode_world_DIR}/../../ode_world")
  foreach(_t test_udp_fleet_link test_ros2_fleet test_bridge test_fleet_emulator test_end_to_end
             test_physical_scenario test_record test_bridge_topics test_arena_agreement)
    target_compile_definitions(${_t} PRIVATE ROBOT_BRIDGE_SOURCE_DIR="${_src}")
  endforeach()
  # --record's file read by Foxglove's ROS 2 decoders (tools/setup runs npm ci there).
  target_compile_definitions(test_record PRIVATE
    ROS2_BAG_JS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tools/js/ros2_bag")
  # --record's file read by Foxglove's ROS 2 decoders (tools/setup runs npm ci there).
  target_compile_definitions(test_record PRIVATE
    ROS2_BAG_JS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tools/js/ros2_bag")
endif()

herding_add_benchmark(bench_robot_bridge SOURCES bench/bench_robot_bridge.cpp
                      LIBRARIES robot_bridge)
