cmake_minimum_required(VERSION 3.16)
project(herding_live VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()

find_package(herding_dds REQUIRED)
find_package(herding_msgs REQUIRED)
find_package(herding_recording REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(websocketpp REQUIRED)
find_package(Threads REQUIRED)

# The Foxglove WebSocket server (websocketpp on standalone Asio, both header-only and kept out
# of the public headers), the scene drawn from herding messages, and the bus served live.
add_library(herding_live SHARED
  src/foxglove_server.cpp src/listen_address.cpp src/scene_builder.cpp src/live_bus.cpp)
target_include_directories(herding_live PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(herding_live PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(herding_live
  PUBLIC herding_msgs::herding_msgs herding_recording::herding_recording
         nlohmann_json::nlohmann_json
  PRIVATE websocketpp::websocketpp Threads::Threads)
add_library(herding_live::herding_live ALIAS herding_live)

herding_export(TARGETS herding_live
  DEPENDENCIES "herding_msgs" "herding_recording" "nlohmann_json 3")

if(BUILD_TESTING)
  find_package(herding_testing REQUIRED)
  herding_add_gtest(test_listen_address SOURCES test/test_listen_address.cpp
    LIBRARIES herding_live TIMEOUT 30)
  herding_add_gtest(test_scene_builder SOURCES test/test_scene_builder.cpp
    LIBRARIES herding_live TIMEOUT 30)
  # The server against websocketpp's own client, on loopback (no DDS).
  herding_add_gtest(test_foxglove_server SOURCES test/test_foxglove_server.cpp
    LIBRARIES herding_live herding_testing::herding_testing websocketpp::websocketpp Threads::Threads
    TIMEOUT 60)
  target_compile_definitions(test_foxglove_server PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
endif()
