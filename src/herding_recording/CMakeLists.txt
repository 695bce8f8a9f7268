cmake_minimum_required(VERSION 3.16)
project(herding_recording VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()

find_package(herding_dds REQUIRED)
find_package(herding_msgs REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

# The .msg text of every type the workspace records, for the ros2msg schemas: herding_msgs'
# own (installed with it) and the ROS 2 types' in msg/<package>/ (builtin_interfaces,
# rosgraph_msgs, std_msgs, geometry_msgs, nav_msgs). Regenerated when one changes.
file(GLOB _herding_msg_files CONFIGURE_DEPENDS ${herding_msgs_DIR}/../msg/*.msg)
file(GLOB _ros2_msg_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/*/*.msg)
if(NOT _herding_msg_files)
  message(FATAL_ERROR "no .msg files in ${herding_msgs_DIR}/../msg: herding_msgs installs them")
endif()
set(_inc "struct MsgText { const char* type; const char* text; };\nconstexpr MsgText kMsgTexts[] = {\n")
foreach(_f ${_herding_msg_files} ${_ros2_msg_files})
  get_filename_component(_name ${_f} NAME_WE)
  if(_f IN_LIST _herding_msg_files)
    set(_package herding_msgs)
  else()
    get_filename_component(_dir ${_f} DIRECTORY)
    get_filename_component(_package ${_dir} NAME)
  endif()
  file(READ ${_f} _text)
  string(APPEND _inc "  {\"${_package}/${_name}\", R\"msg(${_text})msg\"},\n")
endforeach()
string(APPEND _inc "};\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2msg_texts.inc.tmp "${_inc}")
# Rewritten only when it changed, so an unchanged configure rebuilds nothing.
file(COPY_FILE ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2msg_texts.inc.tmp
     ${CMAKE_CURRENT_BINARY_DIR}/generated/ros2msg_texts.inc ONLY_IF_DIFFERENT)

# What ships: the MCAP writer and the bus recorder; the MCAP reader and the schema-only CDR
# decoder, which read a recording as a tool knowing only the file would (experiment_runner's
# judge, and the tests that check recordings).
add_library(herding_recording SHARED
  src/mcap_writer.cpp src/recorded_topic.cpp src/bus_recorder.cpp src/mcap_reader.cpp
  src/cdr_decoder.cpp src/ros2_message_definition.cpp src/rosbag2_metadata.cpp)
target_include_directories(herding_recording PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(herding_recording PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(herding_recording
  PUBLIC herding_msgs::herding_msgs herding_dds::herding_dds Threads::Threads
         nlohmann_json::nlohmann_json
  PRIVATE ZLIB::ZLIB yaml-cpp)
add_library(herding_recording::herding_recording ALIAS herding_recording)

# herding_recording::testing, which other packages' tests link: once the archive of the reader
# and decoder, now the library itself (and the old header paths, forwarding).
add_library(herding_recording_testing INTERFACE)
target_include_directories(herding_recording_testing INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/testing/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(herding_recording_testing INTERFACE herding_recording)
set_target_properties(herding_recording_testing PROPERTIES EXPORT_NAME testing)
add_library(herding_recording::testing ALIAS herding_recording_testing)
install(DIRECTORY testing/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

herding_export(TARGETS herding_recording herding_recording_testing
  DEPENDENCIES "herding_dds" "herding_msgs" "nlohmann_json 3" "Threads")

if(BUILD_TESTING)
  herding_add_gtest(test_mcap_reader SOURCES test/test_mcap_reader.cpp
    LIBRARIES herding_recording_testing TIMEOUT 60)
  herding_add_gtest(test_cdr_decoder SOURCES test/test_cdr_decoder.cpp
    LIBRARIES herding_recording_testing TIMEOUT 60)
  herding_add_gtest(test_ros2_message_definition SOURCES test/test_ros2_message_definition.cpp
    LIBRARIES herding_recording_testing TIMEOUT 60)
  herding_add_gtest(test_recorded_topic SOURCES test/test_recorded_topic.cpp
    LIBRARIES herding_recording_testing TIMEOUT 60)
  find_package(herding_testing REQUIRED)
  herding_add_gtest(test_bus_recorder SOURCES test/test_bus_recorder.cpp
    LIBRARIES herding_recording_testing herding_testing::herding_testing yaml-cpp DOMAIN_ID 70
    TIMEOUT 60)
endif()
