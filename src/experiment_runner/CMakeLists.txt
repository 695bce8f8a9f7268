cmake_minimum_required(VERSION 3.16)
project(experiment_runner VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()

find_package(herding_dds REQUIRED)
find_package(herding_geometry REQUIRED)
find_package(herding_msgs REQUIRED)
find_package(herding_recording REQUIRED)
find_package(herding_live REQUIRED)
find_package(herding_config REQUIRED)
find_package(herding_scenario REQUIRED)
find_package(herding_stats REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(herding_cli REQUIRED)
find_package(Threads REQUIRED)
# The in-process engine runs the agents' control library on the world library.
find_package(immune_core REQUIRED)
find_package(herding_control REQUIRED)
find_package(ode_world REQUIRED)

# An application over libraries, each one concern, each using only those before it. They are
# static and private to this package (headers in src/): nothing outside links them.
set(_public_deps herding_control::herding_control immune_core::immune_core
    herding_geometry::herding_geometry herding_msgs::herding_msgs herding_dds::herding_dds
    nlohmann_json::nlohmann_json herding_config::herding_config
    herding_scenario::herding_scenario herding_stats::herding_stats yaml-cpp Threads::Threads)
function(experiment_runner_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;USES" ${ARGN})
  add_library(experiment_runner_${name} STATIC ${ARG_SOURCES})
  target_include_directories(experiment_runner_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(experiment_runner_${name} PUBLIC ${_public_deps} ${ARG_USES})
  target_compile_definitions(experiment_runner_${name} PRIVATE
    EXPERIMENT_RUNNER_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
    EXPERIMENT_RUNNER_SCRIPTS_DIR="${CMAKE_INSTALL_PREFIX}/lib/experiment_runner")
endfunction()
# Child processes: started, watched, stopped with their group, found in the install tree.
experiment_runner_library(supervision SOURCES src/process_supervisor.cpp src/duration_text.cpp)
# Judging an episode and writing its results: the monitor, the text report, the result files.
experiment_runner_library(judging
  SOURCES src/episode_monitor.cpp src/episode_report.cpp src/result_writer.cpp
  USES experiment_runner_supervision)
# The start gate of a recorded episode, the runner's side (START, then RECORDED for tick 0):
# the DDS engine's and `record`'s.
experiment_runner_library(start_gate SOURCES src/start_gate.cpp
  USES herding_recording::herding_recording)
# The two episode engines (DDS processes, in process) and what they share: the process files,
# the secured bus, the parity check; a DDS episode's live view (--live).
experiment_runner_library(engines
  SOURCES src/process_configs.cpp src/dds_episode.cpp src/dds_heartbeat.cpp src/episode_security.cpp
          src/bus_guard.cpp src/inproc_world.cpp src/inproc_episode.cpp src/engine_parity.cpp
  USES experiment_runner_judging experiment_runner_start_gate ode_world::ode_world
       herding_recording::herding_recording herding_live::herding_live)
# Monte Carlo batches: episodes as child runs, their domains and fingerprints, the tables.
experiment_runner_library(batch
  SOURCES src/batch.cpp src/job_domains.cpp src/fingerprint.cpp
  USES experiment_runner_judging)
# Batches as Slurm array jobs.
experiment_runner_library(slurm SOURCES src/slurm_job.cpp USES experiment_runner_batch)
# Runs started by hand: their bus recorded (`record`), then judged from the recording as a
# simulated episode is (`judge`).
experiment_runner_library(replay
  SOURCES src/hand_run_recorder.cpp src/recording_judge.cpp src/judge_command.cpp
  USES experiment_runner_judging experiment_runner_start_gate herding_recording::herding_recording)
# Everything, for the application and the tests.
add_library(experiment_runner INTERFACE)
target_link_libraries(experiment_runner INTERFACE experiment_runner_engines
                      experiment_runner_batch experiment_runner_slurm experiment_runner_replay)

add_executable(experiment_runner_exe apps/experiment_runner.cpp)
set_target_properties(experiment_runner_exe PROPERTIES OUTPUT_NAME experiment_runner)
target_link_libraries(experiment_runner_exe PRIVATE experiment_runner herding_cli::herding_cli)
install(TARGETS experiment_runner_exe RUNTIME DESTINATION lib/${PROJECT_NAME})  # ros2 run
# The figure scripts, run by `run`, `batch` and `merge` from here (result_writer.hpp).
install(PROGRAMS scripts/plot_episode.py scripts/plot_batch.py scripts/learning_curve.py
        DESTINATION lib/${PROJECT_NAME})

# find_package(experiment_runner) downstream finds the program (bin/ beside this config) and
# experiment_runner::experiment_runner_exe.
herding_export(TARGETS experiment_runner_exe)

if(BUILD_TESTING)
  herding_add_gtest(test_process_configs SOURCES test/test_process_configs.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  target_compile_definitions(test_process_configs PRIVATE
    SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios")
  herding_add_gtest(test_episode_monitor SOURCES test/test_episode_monitor.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  find_package(herding_testing REQUIRED)
  herding_add_gtest(test_process_supervisor SOURCES test/test_process_supervisor.cpp
    LIBRARIES experiment_runner herding_testing::herding_testing TIMEOUT 60)
  # The start gate's answers on a WorldControl writer, read back by a second participant.
  herding_add_gtest(test_start_gate SOURCES test/test_start_gate.cpp
    LIBRARIES experiment_runner herding_testing::herding_testing DOMAIN_ID 173 TIMEOUT 60)
  herding_add_gtest(test_bus_guard SOURCES test/test_bus_guard.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  herding_add_gtest(test_job_domains SOURCES test/test_job_domains.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  herding_add_gtest(test_duration_text SOURCES test/test_duration_text.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  herding_add_gtest(test_dds_heartbeat SOURCES test/test_dds_heartbeat.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  # The DDS batch test runs 2 jobs: domains 72 and 73 (73 is taken by no other test).
  herding_add_gtest(test_batch SOURCES test/test_batch.cpp
    LIBRARIES experiment_runner DOMAIN_ID 72 TIMEOUT 170)
  # bus.mcap is checked with herding_recording's MCAP reader and CDR decoder (test support).
  herding_add_gtest(test_run_cli SOURCES test/test_run_cli.cpp
    LIBRARIES experiment_runner herding_recording::testing DOMAIN_ID 71 TIMEOUT 170)
  add_dependencies(test_run_cli test_throwing_plugin)
  target_compile_definitions(test_run_cli PRIVATE
    THROWING_PLUGIN="$<TARGET_FILE:test_throwing_plugin>")
  # DDS episodes with every core busy: one with the runner niced below its children, and 30
  # short lockstep ones against the in-process result (issue 28's stress test).
  herding_add_gtest(test_recording_under_load SOURCES test/test_recording_under_load.cpp
    LIBRARIES experiment_runner DOMAIN_ID 171 TIMEOUT 500)
  # A wall-clock episode: alone (REALTIME), so lockstep episodes cannot starve it.
  herding_add_gtest(test_realtime_episode SOURCES test/test_realtime_episode.cpp
    DOMAIN_ID 141 TIMEOUT 170 REALTIME)
  # A rogue participant forging herding samples (attack tests, docs/reliability.md).
  add_executable(rogue_peer test/rogue_peer.cpp)
  target_link_libraries(rogue_peer PRIVATE herding_msgs::herding_msgs herding_dds::herding_dds
                                           CLI11::CLI11)
  herding_add_gtest(test_attacks SOURCES test/test_attacks.cpp
    LIBRARIES experiment_runner DOMAIN_ID 150 TIMEOUT 400)
  target_compile_definitions(test_attacks PRIVATE ROGUE_PEER_EXE="$<TARGET_FILE:rogue_peer>"
    TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tools")
  # One identity per robot: valid keys of the wrong robot (domain 230, the governance's last).
  herding_add_gtest(test_identity_attacks SOURCES test/test_identity_attacks.cpp
    LIBRARIES experiment_runner DOMAIN_ID 230 TIMEOUT 900)
  target_compile_definitions(test_identity_attacks PRIVATE ROGUE_PEER_EXE="$<TARGET_FILE:rogue_peer>"
    TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tools")
  herding_add_gtest(test_orphans SOURCES test/test_orphans.cpp
    LIBRARIES experiment_runner DOMAIN_ID 151 TIMEOUT 120)
  # Two jobs: domains 75 and 76.
  herding_add_gtest(test_reused_processes SOURCES test/test_reused_processes.cpp
    LIBRARIES experiment_runner DOMAIN_ID 75 TIMEOUT 700)
  # A live episode watched with Foxglove's client library (Node; tools/setup installs it).
  herding_add_gtest(test_live_view SOURCES test/test_live_view.cpp
    LIBRARIES nlohmann_json::nlohmann_json DOMAIN_ID 180 TIMEOUT 240 REALTIME)
  target_compile_definitions(test_live_view PRIVATE
    LIVE_CLIENT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/live"
    FOXGLOVE_LAYOUT="${CMAKE_CURRENT_SOURCE_DIR}/../../docs/foxglove_layout.json")
  foreach(_t test_batch test_run_cli test_recording_under_load test_realtime_episode test_attacks
          test_identity_attacks test_orphans test_reused_processes test_live_view)
    target_link_libraries(${_t} PRIVATE herding_testing::herding_testing)
    target_compile_definitions(${_t} PRIVATE
      SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios"
      EXPERIMENT_RUNNER_EXE="$<TARGET_FILE:experiment_runner_exe>")
  endforeach()
  # bus.mcap of a short DDS episode read by Foxglove's ROS 2 decoders (node; tools/setup runs
  # npm ci in tools/js/ros2_bag).
  herding_add_gtest(test_ros2_bag SOURCES test/test_ros2_bag.cpp
    LIBRARIES herding_testing::herding_testing DOMAIN_ID 220 TIMEOUT 170)
  target_compile_definitions(test_ros2_bag PRIVATE
    SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios"
    ROS2_BAG_JS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tools/js/ros2_bag"
    EXPERIMENT_RUNNER_EXE="$<TARGET_FILE:experiment_runner_exe>")
  # A recorded run judged by a scenario's rules, from recordings written by the test (no DDS).
  herding_add_gtest(test_recording_judge SOURCES test/test_recording_judge.cpp
    LIBRARIES experiment_runner TIMEOUT 60)
  target_compile_definitions(test_recording_judge PRIVATE
    SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios")
  # configs' printed commands run by hand on the secured bus, then judged.
  herding_add_gtest(test_hand_run SOURCES test/test_hand_run.cpp
    LIBRARIES herding_testing::herding_testing nlohmann_json::nlohmann_json DOMAIN_ID 167
    TIMEOUT 300)
  target_compile_definitions(test_hand_run PRIVATE
    SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios"
    EXPERIMENT_RUNNER_EXE="$<TARGET_FILE:experiment_runner_exe>")
  herding_add_gtest(test_slurm_job SOURCES test/test_slurm_job.cpp
    LIBRARIES experiment_runner herding_testing::herding_testing TIMEOUT 60)
  # A single-node Slurm of its own (root; skips otherwise), in-process episodes: no domain.
  herding_add_gtest(test_slurm_batch SOURCES test/test_slurm_batch.cpp
    LIBRARIES experiment_runner herding_testing::herding_testing TIMEOUT 300)
  target_compile_definitions(test_slurm_batch PRIVATE
    SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenarios"
    EXPERIMENT_RUNNER_EXE="$<TARGET_FILE:experiment_runner_exe>")
  # A dog strategy and a sheep model that throw (the fault-parity cases load it).
  add_library(test_throwing_plugin MODULE test/throwing_plugin.cpp)
  target_link_libraries(test_throwing_plugin PRIVATE immune_core::immune_core)
  # Each case runs 12 episodes in both engines (the DDS ones in lockstep, ~0.3-1 s each); the
  # fault cases one or two.
  herding_add_gtest(test_engine_parity SOURCES test/test_engine_parity.cpp
    LIBRARIES experiment_runner DOMAIN_ID 74 TIMEOUT 500)
  add_dependencies(test_engine_parity test_throwing_plugin)
  target_compile_definitions(test_engine_parity PRIVATE
    PARITY_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/parity"
    THROWING_PLUGIN="$<TARGET_FILE:test_throwing_plugin>")
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  herding_add_benchmark(bench_episode SOURCES bench/bench_episode.cpp LIBRARIES experiment_runner)
endif()
