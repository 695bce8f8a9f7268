cmake_minimum_required(VERSION 3.16)
project(example_strategy VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(herding_agents REQUIRED)

# The plugin: a shared library whose static registrar adds "example-behind" to the registry
# when dog_agent loads it (--plugin libexample_strategy.so or strategy.plugins).
add_library(example_strategy MODULE src/behind_sheep_dog.cpp)
target_include_directories(example_strategy PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(example_strategy PRIVATE herding_agents::herding_agents)
# find_package(example_strategy) gives example_strategy::example_strategy, an imported module:
# $<TARGET_FILE:example_strategy::example_strategy> is the library to load.
herding_export(TARGETS example_strategy DEPENDENCIES "herding_agents")
# A scenario that names the plugin and picks its strategy, run by experiment_runner.
install(DIRECTORY scenarios DESTINATION share/${PROJECT_NAME})

if(BUILD_TESTING)
  find_program(DOG_AGENT dog_agent REQUIRED
               HINTS ${herding_agents_DIR}/../../../lib/herding_agents NO_DEFAULT_PATH)
  find_package(experiment_runner REQUIRED)
  find_package(herding_testing REQUIRED)
  find_program(EXPERIMENT_RUNNER experiment_runner REQUIRED
               HINTS ${experiment_runner_DIR}/../../../bin NO_DEFAULT_PATH)
  herding_add_gtest(test_behind_sheep_dog SOURCES test/test_behind_sheep_dog.cpp
    LIBRARIES herding_agents::herding_agents herding_testing::herding_testing DOMAIN_ID 60
    TIMEOUT 120
    ENV "EXAMPLE_STRATEGY_PLUGIN=$<TARGET_FILE:example_strategy>" "HERDING_DOG_AGENT=${DOG_AGENT}"
        "HERDING_EXPERIMENT_RUNNER=${EXPERIMENT_RUNNER}"
        "EXAMPLE_SCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/scenarios/behind_sheep_1dog_1sheep.yaml")
  add_dependencies(test_behind_sheep_dog example_strategy)
  # A DDS batch of the plugin on reused and on fresh processes (issue 28): 1 job, domain 61.
  find_package(nlohmann_json 3 REQUIRED)
  herding_add_gtest(test_reused_plugin_workers SOURCES test/test_reused_plugin_workers.cpp
    LIBRARIES herding_testing::herding_testing nlohmann_json::nlohmann_json DOMAIN_ID 61
    TIMEOUT 500
    ENV "EXAMPLE_STRATEGY_PLUGIN=$<TARGET_FILE:example_strategy>"
        "HERDING_EXPERIMENT_RUNNER=${EXPERIMENT_RUNNER}"
        "TIME_LIMIT_SCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/test/behind_sheep_2dogs_2sheep_2s.yaml")
  add_dependencies(test_reused_plugin_workers example_strategy)
  # tools/new-package's package built in an overlay on this workspace's install (the CI test
  # that keeps the template building), and the CMake conventions it relies on.
  get_filename_component(_workspace_install ${CMAKE_INSTALL_PREFIX} DIRECTORY)
  herding_add_gtest(test_new_package SOURCES test/test_new_package.cpp DOMAIN_ID 170 TIMEOUT 900
    ENV "HERDING_NEW_PACKAGE=${CMAKE_CURRENT_SOURCE_DIR}/../../tools/new-package"
        "HERDING_WORKSPACE_SETUP=${_workspace_install}/setup.sh")
  # docs/extending.md's C++ blocks, each a translation unit of an object library that only
  # test_docs_snippets builds: a page that no longer compiles fails that test, not the build.
  set(_extending_md ${CMAKE_CURRENT_SOURCE_DIR}/../../docs/extending.md)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_extending_md})
  execute_process(
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/extract_snippets.py
            ${_extending_md} ${CMAKE_CURRENT_BINARY_DIR}/snippets
    OUTPUT_VARIABLE _snippets RESULT_VARIABLE _extract_rc)
  if(NOT _extract_rc EQUAL 0)
    message(FATAL_ERROR "extract_snippets.py failed on ${_extending_md}")
  endif()
  add_library(extending_snippets OBJECT EXCLUDE_FROM_ALL ${_snippets})
  target_link_libraries(extending_snippets PRIVATE herding_agents::herding_agents)
  herding_add_gtest(test_docs_snippets SOURCES test/test_docs_snippets.cpp TIMEOUT 300
    ENV "HERDING_BUILD_DIR=${CMAKE_BINARY_DIR}" "EXTENDING_MD=${_extending_md}"
        "TEMPLATE_CMAKELISTS=${CMAKE_CURRENT_SOURCE_DIR}/../../tools/templates/my_herding/CMakeLists.txt")
endif()
