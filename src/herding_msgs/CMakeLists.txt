cmake_minimum_required(VERSION 3.16)
project(herding_msgs VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(CycloneDDS REQUIRED)
find_package(herding_dds REQUIRED)
find_package(herding_geometry REQUIRED)

set(_types RobotState WorldState VelocityCommand ImmuneSignal ArenaInfo EpisodeEvent WorldControl)
# rt/clock carries ROS 2's own rosgraph_msgs/msg/Clock, what a use_sim_time node reads.
set(_idl ${CMAKE_CURRENT_SOURCE_DIR}/idl/builtin_interfaces/msg/Time.idl
         ${CMAKE_CURRENT_SOURCE_DIR}/idl/rosgraph_msgs/msg/Clock.idl)
foreach(_t ${_types})
  list(APPEND _idl ${CMAKE_CURRENT_SOURCE_DIR}/idl/herding_msgs/msg/${_t}.idl)
endforeach()

# @final everywhere: XCDR1, which ROS 2 and XCDR1-only readers match.
idlc_generate(TARGET herding_msgs_idl FILES ${_idl}
              BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
              DEFAULT_EXTENSIBILITY final)
get_target_property(_generated herding_msgs_idl INTERFACE_SOURCES)

# Self-contained IDL of each top-level type (its includes inlined, in dependency order), for
# MCAP's omgidl schemas. Regenerated whenever an .idl changes.
set(_time idl/builtin_interfaces/msg/Time.idl)
set(_msg idl/herding_msgs/msg)
set(_schema_WorldState ${_time} ${_msg}/RobotState.idl ${_msg}/WorldState.idl)
set(_schema_VelocityCommand ${_msg}/VelocityCommand.idl)
set(_schema_ImmuneSignal ${_msg}/ImmuneSignal.idl)
set(_schema_ArenaInfo ${_msg}/ArenaInfo.idl)
set(_schema_Clock ${_time} idl/rosgraph_msgs/msg/Clock.idl)
set(_module_Clock rosgraph_msgs)
set(_schema_EpisodeEvent ${_time} ${_msg}/EpisodeEvent.idl)
set(_schema_WorldControl ${_msg}/WorldControl.idl)
set(_inc "struct Schema { const char* name; const char* text; };\nconstexpr Schema kSchemas[] = {\n")
foreach(_t WorldState VelocityCommand ImmuneSignal ArenaInfo Clock EpisodeEvent WorldControl)
  set(_text "")
  foreach(_f ${_schema_${_t}})
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${_f} _part)
    string(REGEX REPLACE "#include[^\n]*\n" "" _part "${_part}")
    string(APPEND _text "${_part}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_f})
  endforeach()
  set(_module herding_msgs)
  if(DEFINED _module_${_t})
    set(_module ${_module_${_t}})
  endif()
  string(APPEND _inc "  {\"${_module}::msg::dds_::${_t}_\", R\"idl(${_text})idl\"},\n")
endforeach()
string(APPEND _inc "};\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/schemas/idl_schemas.inc "${_inc}")

# Compile the generated C once into a real library instead of into every consumer.
add_library(herding_msgs SHARED ${_generated} src/idl_schema.cpp src/arena_info_builder.cpp
            src/arena_info_reader.cpp)
add_dependencies(herding_msgs herding_msgs_idl_generate)
target_include_directories(herding_msgs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(herding_msgs PUBLIC CycloneDDS::ddsc herding_dds::herding_dds
                                          herding_geometry::herding_geometry)
target_include_directories(herding_msgs PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/schemas)
set_source_files_properties(${_generated} PROPERTIES COMPILE_OPTIONS "-w")
add_library(herding_msgs::herding_msgs ALIAS herding_msgs)

herding_export(TARGETS herding_msgs DEPENDENCIES "CycloneDDS" "herding_dds" "herding_geometry")
foreach(_t ${_types})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/herding_msgs/msg/${_t}.h DESTINATION include/herding_msgs/msg)
endforeach()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/builtin_interfaces/msg/Time.h DESTINATION include/builtin_interfaces/msg)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rosgraph_msgs/msg/Clock.h DESTINATION include/rosgraph_msgs/msg)
install(DIRECTORY idl/ DESTINATION share/herding_msgs/idl)
install(DIRECTORY msg/ DESTINATION share/herding_msgs/msg)

# Registers the interfaces in the ament index as rosidl_generate_interfaces does: the resource
# rosidl_interfaces/herding_msgs lists them (msg/<Name>.msg, sorted), which is what ROS 2's
# `ros2 interface list/show` read. Only the .msg files: the IDL is idlc's (several types per
# file, @final), not rosidl_adapter's one type per msg/<Name>.idl.
file(GLOB _msg_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
list(SORT _msg_files)
string(REPLACE ";" "\n" _interface_lines "${_msg_files}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ament_index/herding_msgs "${_interface_lines}")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ament_index/herding_msgs
        DESTINATION share/ament_index/resource_index/rosidl_interfaces)

if(BUILD_TESTING)
  find_package(herding_testing REQUIRED)
  herding_add_gtest(test_msg_idl_agreement SOURCES test/test_msg_idl_agreement.cpp
    LIBRARIES herding_msgs
    ENV "HERDING_MSGS_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}")
  # ROS 2's own index reader (ament_index_cpp) against the installed prefix, as ros2 reads it.
  find_package(ament_index_cpp REQUIRED)
  herding_add_gtest(test_interface_index SOURCES test/test_interface_index.cpp
    LIBRARIES ament_index_cpp::ament_index_cpp
    ENV "AMENT_PREFIX_PATH=${CMAKE_INSTALL_PREFIX}"
        "HERDING_MSGS_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}")
  herding_add_gtest(test_arena_info_builder SOURCES test/test_arena_info_builder.cpp
    LIBRARIES herding_msgs)
  herding_add_gtest(test_arena_info_reader SOURCES test/test_arena_info_reader.cpp
    LIBRARIES herding_msgs)
  add_executable(msgs_roundtrip_peer test/msgs_roundtrip_peer.cpp)
  target_link_libraries(msgs_roundtrip_peer PRIVATE herding_msgs)
  herding_add_gtest(test_msgs_roundtrip SOURCES test/test_msgs_roundtrip.cpp
    LIBRARIES herding_msgs herding_testing::herding_testing DOMAIN_ID 2 TIMEOUT 120
    ENV "HERDING_ROUNDTRIP_PEER=$<TARGET_FILE:msgs_roundtrip_peer>")
endif()

# Round-trip benchmark against ddsperf: tools/bench/dds_roundtrip.sh
if(HERDING_PROGRAMS)
add_executable(bench_roundtrip bench/bench_roundtrip.cpp)
target_link_libraries(bench_roundtrip PRIVATE herding_msgs)
install(TARGETS bench_roundtrip RUNTIME DESTINATION lib/${PROJECT_NAME})
add_executable(bench_roundtrip_raw bench/bench_roundtrip_raw.c)
target_link_libraries(bench_roundtrip_raw PRIVATE herding_msgs)
install(TARGETS bench_roundtrip_raw RUNTIME DESTINATION lib/${PROJECT_NAME})
endif()
