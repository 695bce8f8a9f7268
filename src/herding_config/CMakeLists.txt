cmake_minimum_required(VERSION 3.16)
project(herding_config VERSION 0.1.0 LANGUAGES CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(yaml-cpp REQUIRED)

# Strict reading of the workspace's YAML files. No DDS, no algorithms: every package that reads
# a configuration file links this and nothing else for it.
add_library(herding_config SHARED
  src/config_error.cpp
  src/document.cpp
  src/node.cpp
  src/map_schema.cpp
  src/utf8.cpp)
target_include_directories(herding_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Node wraps a YAML::Node, so yaml-cpp is part of the public interface.
target_link_libraries(herding_config PUBLIC yaml-cpp)
add_library(herding_config::herding_config ALIAS herding_config)

herding_export(TARGETS herding_config DEPENDENCIES "yaml-cpp")

if(BUILD_TESTING)
  foreach(_t config_error document node map_schema utf8)
    herding_add_gtest(test_${_t} SOURCES test/test_${_t}.cpp LIBRARIES herding_config TIMEOUT 60)
  endforeach()
endif()
