cmake_minimum_required(VERSION 3.16)
project(herding_testing VERSION 0.1.0 LANGUAGES CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # episode_files.hpp reads summaries

# Test support at the bottom of the dependency graph (no DDS, no physics), so the tests of every
# package can run their programs the one way: find_package(herding_testing) inside
# if(BUILD_TESTING). Installed only because colcon packages find each other through their
# install prefixes; a static library, so no program carries it at run time.
add_library(herding_testing STATIC src/child_process.cpp src/poll_until.cpp)
target_include_directories(herding_testing PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(herding_testing PUBLIC Threads::Threads nlohmann_json::nlohmann_json)
add_library(herding_testing::herding_testing ALIAS herding_testing)

herding_export(TARGETS herding_testing DEPENDENCIES "Threads" "nlohmann_json 3")

if(BUILD_TESTING)
  foreach(_t test_child_process test_poll_until)
    herding_add_gtest(${_t} SOURCES test/${_t}.cpp LIBRARIES herding_testing TIMEOUT 60)
  endforeach()
endif()
