cmake_minimum_required(VERSION 3.16)
project(herding_control VERSION 0.1.0 LANGUAGES CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(herding_geometry REQUIRED)
find_package(immune_core REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(herding_config REQUIRED)

# The control library links no DDS and no physics: the DDS runtime (herding_agents) and the
# in-process engine (experiment_runner) both run it, so a change here changes both paths.
add_library(herding_control SHARED
  src/agent_config.cpp
  src/world_snapshot.cpp
  src/perception_model.cpp
  src/neighbour_grid.cpp
  src/fault_schedule.cpp
  src/heading_controller.cpp
  src/peer_tracker.cpp
  src/dog_brain.cpp
  src/sheep_brain.cpp
  src/controller_host.cpp
  src/point_world.cpp
  src/point_robot_harness.cpp)
target_include_directories(herding_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(herding_control
  PUBLIC herding_geometry::herding_geometry immune_core::immune_core Eigen3::Eigen
         herding_config::herding_config)
add_library(herding_control::herding_control ALIAS herding_control)

herding_export(TARGETS herding_control
               DEPENDENCIES "herding_geometry" "immune_core" "Eigen3 3.3" "herding_config")

# docs/immune_model.md section 10: the strategies over random starts on the harness.
if(HERDING_PROGRAMS)
find_package(herding_cli REQUIRED)
find_package(herding_stats REQUIRED)
add_executable(harness_sweep apps/harness_sweep.cpp)
target_link_libraries(harness_sweep PRIVATE herding_control herding_cli::herding_cli
                                            herding_stats::herding_stats)
# docs/results.md: Strömbom et al. 2014's single shepherd in its own units on the harness.
add_executable(strombom_reproduce apps/strombom_reproduce.cpp)
target_link_libraries(strombom_reproduce PRIVATE herding_control herding_cli::herding_cli
                                                 herding_stats::herding_stats)
# docs/results.md: Lama & di Bernardo 2023's herders ("lama2023") in their own setting.
add_executable(lama_reproduce apps/lama_reproduce.cpp)
target_link_libraries(lama_reproduce PRIVATE herding_control herding_cli::herding_cli
                                             herding_stats::herding_stats)
install(TARGETS harness_sweep strombom_reproduce lama_reproduce
        RUNTIME DESTINATION lib/${PROJECT_NAME})
endif()

if(BUILD_TESTING)
  foreach(_t agent_config perception_model neighbour_grid fault_schedule heading_controller peer_tracker
             dog_brain sheep_brain world_snapshot point_robot_harness strategy_behaviour)
    herding_add_gtest(test_${_t} SOURCES test/test_${_t}.cpp LIBRARIES herding_control TIMEOUT 60)
  endforeach()
  find_package(herding_testing REQUIRED)
  herding_add_gtest(test_study_programs SOURCES test/test_study_programs.cpp
    LIBRARIES herding_testing::herding_testing TIMEOUT 120)
  target_compile_definitions(test_study_programs PRIVATE
    HARNESS_SWEEP_EXE="$<TARGET_FILE:harness_sweep>"
    STROMBOM_REPRODUCE_EXE="$<TARGET_FILE:strombom_reproduce>"
    LAMA_REPRODUCE_EXE="$<TARGET_FILE:lama_reproduce>")
endif()
