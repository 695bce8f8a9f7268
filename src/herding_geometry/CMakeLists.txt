cmake_minimum_required(VERSION 3.16)
project(herding_geometry VERSION 0.1.0 LANGUAGES CXX)

find_package(herding_cmake REQUIRED)
herding_package()

# The workspace's shared vocabulary (arena geometry, robot role, angle wrapping) at the bottom
# of the dependency graph: no DDS, no physics, no algorithms, so every package may use it.
add_library(herding_geometry SHARED src/arena.cpp)
target_include_directories(herding_geometry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
add_library(herding_geometry::herding_geometry ALIAS herding_geometry)

herding_export(TARGETS herding_geometry)

if(BUILD_TESTING)
  foreach(_t test_arena test_angle test_role)
    herding_add_gtest(${_t} SOURCES test/${_t}.cpp LIBRARIES herding_geometry)
  endforeach()
endif()
