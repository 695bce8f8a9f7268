cmake_minimum_required(VERSION 3.16)
project(herding_agents VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(herding_dds REQUIRED)
find_package(herding_msgs REQUIRED)
find_package(immune_core REQUIRED)
find_package(herding_control REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(herding_cli REQUIRED)

add_library(herding_agents SHARED
  src/bus_diagnostics.cpp
  src/sample_validator.cpp
  src/agent_runtime.cpp
  src/strategy_plugins.cpp
  src/agent_main.cpp)
target_include_directories(herding_agents PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(herding_agents
  PUBLIC herding_control::herding_control herding_dds::herding_dds herding_msgs::herding_msgs
         immune_core::immune_core
         Eigen3::Eigen
  PRIVATE herding_cli::herding_cli ${CMAKE_DL_LIBS})
add_library(herding_agents::herding_agents ALIAS herding_agents)

if(HERDING_PROGRAMS)
foreach(_app dog_agent sheep_agent)
  add_executable(${_app} apps/${_app}.cpp)
  target_link_libraries(${_app} PRIVATE herding_agents herding_cli::herding_cli)
  # Plugins dlopen()ed by the agent resolve immune_core's registry from the executable's
  # libraries: export them.
  set_target_properties(${_app} PROPERTIES ENABLE_EXPORTS ON)
endforeach()
install(TARGETS dog_agent sheep_agent RUNTIME DESTINATION lib/${PROJECT_NAME})
endif()
install(DIRECTORY config/ DESTINATION share/${PROJECT_NAME}/config)

herding_export(TARGETS herding_agents
               DEPENDENCIES "herding_control" "herding_dds" "herding_msgs" "immune_core" "Eigen3 3.3")

if(BUILD_TESTING)
  set(_libs herding_agents)
  foreach(_t bus_diagnostics sample_validator strategy_plugins)
    herding_add_gtest(test_${_t} SOURCES test/test_${_t}.cpp LIBRARIES ${_libs} TIMEOUT 60)
  endforeach()
  herding_add_gtest(test_agent_runtime SOURCES test/test_agent_runtime.cpp
    LIBRARIES ${_libs} DOMAIN_ID 40 TIMEOUT 60)

  # Test-only lockstep test world (point kinematics) for the multi-process tests.
  find_package(herding_testing REQUIRED)
  list(APPEND _libs herding_testing::herding_testing)
  target_link_libraries(test_agent_runtime PRIVATE herding_testing::herding_testing)  # poll_until
  add_executable(lockstep_test_world test/lockstep_test_world.cpp)
  target_link_libraries(lockstep_test_world PRIVATE herding_agents)
  set(_env "HERDING_DOG_AGENT=$<TARGET_FILE:dog_agent>"
           "HERDING_SHEEP_AGENT=$<TARGET_FILE:sheep_agent>"
           "HERDING_TEST_WORLD=$<TARGET_FILE:lockstep_test_world>"
           "HERDING_AGENTS_TEST_DIR=${CMAKE_CURRENT_SOURCE_DIR}/test")
  herding_add_gtest(test_agents_lockstep SOURCES test/test_agents_lockstep.cpp
    LIBRARIES ${_libs} DOMAIN_ID 41 TIMEOUT 120 ENV ${_env})
  herding_add_gtest(test_agents_dog_kill SOURCES test/test_agents_dog_kill.cpp
    LIBRARIES ${_libs} DOMAIN_ID 42 TIMEOUT 120 ENV ${_env})
  herding_add_gtest(test_agents_cli SOURCES test/test_agents_cli.cpp
    LIBRARIES ${_libs} DOMAIN_ID 43 TIMEOUT 60 ENV ${_env})

  # The same agents against the real ode_world executable (ODE physics) over DDS.
  find_package(ode_world REQUIRED)
  find_program(ODE_WORLD_EXE ode_world HINTS ${ode_world_DIR}/../../../bin NO_DEFAULT_PATH)
  if(NOT ODE_WORLD_EXE)
    message(FATAL_ERROR "ode_world executable not found next to ${ode_world_DIR}")
  endif()
  herding_add_gtest(test_agents_ode_world SOURCES test/test_agents_ode_world.cpp
    LIBRARIES ${_libs} DOMAIN_ID 44 TIMEOUT 180
    ENV ${_env} "HERDING_ODE_WORLD=${ODE_WORLD_EXE}")
endif()
