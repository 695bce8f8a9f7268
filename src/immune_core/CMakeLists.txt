cmake_minimum_required(VERSION 3.16)
project(immune_core VERSION 0.1.0 LANGUAGES CXX)

find_package(herding_cmake REQUIRED)
herding_package()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(herding_geometry REQUIRED)

add_library(immune_core SHARED
  src/parameters.cpp
  src/registry.cpp
  src/antigen.cpp
  src/potential_field.cpp
  src/immune_network.cpp
  src/idiotypic_coupling.cpp
  src/immune_memory.cpp
  src/response_memory.cpp
  src/zone_entries.cpp
  src/immune_dog.cpp
  src/immune_plus_dog.cpp
  src/greedy_dog.cpp
  src/strombom_dog.cpp
  src/lama_dog.cpp
  src/paper_sheep.cpp
  src/strombom_sheep.cpp
  src/plugin_loader.cpp
)
add_library(immune_core::immune_core ALIAS immune_core)
target_include_directories(immune_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(immune_core PUBLIC Eigen3::Eigen herding_geometry::herding_geometry
                                  PRIVATE ${CMAKE_DL_LIBS})

herding_export(TARGETS immune_core DEPENDENCIES "Eigen3 3.3" "herding_geometry")

if(BUILD_TESTING)
  foreach(_t parameters registry antigen potential_field immune_network idiotypic_coupling
             immune_memory response_memory zone_entries immune_dog immune_plus_dog greedy_dog strombom_dog lama_dog paper_sheep strombom_sheep)
    herding_add_gtest(test_${_t} SOURCES test/test_${_t}.cpp LIBRARIES immune_core TIMEOUT 60)
  endforeach()
  # A plugin built only for the test: loading it must register its strategy.
  add_library(test_plugin_dog MODULE test/plugin/test_plugin_dog.cpp)
  target_link_libraries(test_plugin_dog PRIVATE immune_core)
  herding_add_gtest(test_plugin_loader SOURCES test/test_plugin_loader.cpp LIBRARIES immune_core
    TIMEOUT 60 ENV "TEST_PLUGIN_LIBRARY=$<TARGET_FILE:test_plugin_dog>")
  add_dependencies(test_plugin_loader test_plugin_dog)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  herding_add_benchmark(bench_immune_core SOURCES benchmark/bench_immune_core.cpp
                        LIBRARIES immune_core)
endif()
