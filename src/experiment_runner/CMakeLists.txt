cmake_minimum_required(VERSION 3.16)
project(experiment_runner VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()

find_package(herding_dds REQUIRED)
find_package(herding_msgs REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# The in-process engine needs the world library and the algorithms; without them the package
# still builds (multi-process runs, recording, scenarios) and `--inproc` says what is missing.
find_package(immune_core QUIET)
find_package(ode_world QUIET)

add_library(experiment_runner SHARED
  src/mcap_writer.cpp
  src/mcap_reader.cpp
  src/cdr_decoder.cpp
  src/bus_recorder.cpp
  src/scenario.cpp
  src/episode_monitor.cpp
  src/result_writer.cpp
  src/process_supervisor.cpp
  src/process_configs.cpp
  src/dds_episode.cpp
  src/batch.cpp
  src/job_domains.cpp
)
if(immune_core_FOUND AND ode_world_FOUND)
  target_sources(experiment_runner PRIVATE src/inproc_episode.cpp)
  target_link_libraries(experiment_runner PRIVATE immune_core::immune_core ode_world::ode_world)
  message(STATUS "experiment_runner: in-process engine enabled")
else()
  target_sources(experiment_runner PRIVATE src/inproc_episode_unavailable.cpp)
  message(WARNING "experiment_runner: immune_core/ode_world not found: --inproc disabled")
endif()
target_compile_definitions(experiment_runner PRIVATE
  EXPERIMENT_RUNNER_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
  EXPERIMENT_RUNNER_SCRIPTS_DIR="${CMAKE_INSTALL_PREFIX}/lib/experiment_runner")
add_library(experiment_runner::experiment_runner ALIAS experiment_runner)
target_include_directories(experiment_runner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(experiment_runner
  PUBLIC herding_msgs::herding_msgs herding_dds::herding_dds nlohmann_json::nlohmann_json
         yaml-cpp Threads::Threads
  PRIVATE ZLIB::ZLIB)

add_executable(experiment_runner_exe apps/experiment_runner.cpp)
set_target_properties(experiment_runner_exe PROPERTIES OUTPUT_NAME experiment_runner)
target_link_libraries(experiment_runner_exe PRIVATE experiment_runner CLI11::CLI11)
install(TARGETS experiment_runner_exe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The figure scripts, run by `run`, `batch` and `merge` from here (result_writer.hpp).
install(PROGRAMS scripts/plot_episode.py scripts/plot_batch.py DESTINATION lib/${PROJECT_NAME})

herding_export(TARGETS experiment_runner
  DEPENDENCIES "herding_dds" "herding_msgs" "yaml-cpp" "nlohmann_json 3" "Threads")

if(BUILD_TESTING)
  herding_add_gtest(test_mcap_reader SOURCES test/test_mcap_reader.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  herding_add_gtest(test_bus_recorder SOURCES test/test_bus_recorder.cpp
    LIBRARIES experiment_runner DOMAIN_ID 70 TIMEOUT 60)
  herding_add_gtest(test_scenario SOURCES test/test_scenario.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  target_compile_definitions(test_scenario PRIVATE
    SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios")
  herding_add_gtest(test_episode_monitor SOURCES test/test_episode_monitor.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  herding_add_gtest(test_process_supervisor SOURCES test/test_process_supervisor.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  herding_add_gtest(test_job_domains SOURCES test/test_job_domains.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  # The DDS batch test runs 2 jobs: domains 72 and 73 (73 is taken by no other test).
  herding_add_gtest(test_batch SOURCES test/test_batch.cpp
    LIBRARIES experiment_runner DOMAIN_ID 72 TIMEOUT 170)
  herding_add_gtest(test_run_cli SOURCES test/test_run_cli.cpp
    LIBRARIES experiment_runner DOMAIN_ID 71 TIMEOUT 170)
  foreach(_t test_batch test_run_cli)
    target_compile_definitions(${_t} PRIVATE
      SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios"
      EXPERIMENT_RUNNER_EXE="$<TARGET_FILE:experiment_runner_exe>")
  endforeach()
  herding_add_gtest(test_cdr_decoder SOURCES test/test_cdr_decoder.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  herding_add_benchmark(bench_episode SOURCES bench/bench_episode.cpp LIBRARIES experiment_runner)
endif()
