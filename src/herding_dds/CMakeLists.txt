cmake_minimum_required(VERSION 3.16)
project(herding_dds VERSION 0.1.0 LANGUAGES C CXX)

find_package(herding_cmake REQUIRED)
herding_package()
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # reads the validity of DDS Security identities (security.cpp)

add_library(herding_dds SHARED
  src/error.cpp src/domain_config.cpp src/participant.cpp src/qos.cpp src/listeners.cpp
  src/waitset.cpp src/shutdown.cpp src/writer.cpp src/scheduling.cpp src/serialized_reader.cpp
  src/cdr.cpp src/writer_tracker.cpp
  src/parent_watch.cpp src/endpoint_identity.cpp src/security.cpp src/credentials.cpp
  src/episode_channel.cpp src/writer_identities.cpp)
target_include_directories(herding_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(herding_dds PUBLIC CycloneDDS::ddsc Threads::Threads
  PRIVATE OpenSSL::Crypto)
add_library(herding_dds::herding_dds ALIAS herding_dds)
# Cyclone's DDS Security plugins: Debian ships them beside libddsc, outside the linker's path.
find_path(HERDING_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
  NO_DEFAULT_PATH)
if(NOT HERDING_DDS_SECURITY_PLUGIN_DIR)
  set(HERDING_DDS_SECURITY_PLUGIN_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian)
endif()
# Where make-security lands (below), for programs that make credentials on first use.
target_compile_definitions(herding_dds PRIVATE
  HERDING_DDS_SECURITY_PLUGIN_DIR="${HERDING_DDS_SECURITY_PLUGIN_DIR}"
  HERDING_DDS_MAKE_SECURITY="${CMAKE_INSTALL_PREFIX}/lib/${PROJECT_NAME}/make-security")

add_executable(herding_dds_config apps/herding_dds_config.cpp)
target_link_libraries(herding_dds_config PRIVATE herding_dds)
install(TARGETS herding_dds_config RUNTIME DESTINATION lib/${PROJECT_NAME})
# The DDS Security credentials maker (openssl); experiment_runner runs it on first use.
install(PROGRAMS scripts/make-security DESTINATION lib/${PROJECT_NAME})
# The same configuration as a file, for Cyclone's own tools (ddsperf):
#   CYCLONEDDS_URI=file://<prefix>/share/herding_dds/cyclonedds_localhost.xml
# The built-in defaults, whatever HERDING_DDS_HEARTBEAT_MS the building shell has.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds_localhost.xml
  COMMAND ${CMAKE_COMMAND} -E env --unset=HERDING_DDS_HEARTBEAT_MS $<TARGET_FILE:herding_dds_config>
          > ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds_localhost.xml
  DEPENDS herding_dds_config)
add_custom_target(herding_dds_config_xml ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds_localhost.xml)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds_localhost.xml DESTINATION share/${PROJECT_NAME})

herding_export(TARGETS herding_dds DEPENDENCIES "CycloneDDS" "Threads")

if(BUILD_TESTING)
  idlc_generate(TARGET herding_dds_test_types FILES test/idl/TestSample.idl
                DEFAULT_EXTENSIBILITY final)
  find_package(herding_testing REQUIRED)
  add_library(herding_dds_test_support STATIC test/test_sample_support.cpp)
  target_link_libraries(herding_dds_test_support PUBLIC herding_dds herding_dds_test_types
                        herding_testing::herding_testing)
  target_include_directories(herding_dds_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
  add_executable(dds_test_peer test/dds_test_peer.cpp)
  target_link_libraries(dds_test_peer PRIVATE herding_dds_test_support)
  set(_peer "HERDING_DDS_TEST_PEER=$<TARGET_FILE:dds_test_peer>")
  herding_add_gtest(test_domain_config SOURCES test/test_domain_config.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 3)
  herding_add_gtest(test_reader_writer SOURCES test/test_reader_writer.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 4 ENV ${_peer})
  herding_add_gtest(test_liveliness SOURCES test/test_liveliness.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 5 ENV ${_peer})
  herding_add_gtest(test_multi_host SOURCES test/test_multi_host.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 7 ENV ${_peer} TIMEOUT 90)
  herding_add_gtest(test_waitset SOURCES test/test_waitset.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 6)
  herding_add_gtest(test_gated_reader SOURCES test/test_gated_reader.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 8)
  herding_add_gtest(test_scheduling SOURCES test/test_scheduling.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 9)
  herding_add_gtest(test_cdr SOURCES test/test_cdr.cpp LIBRARIES herding_dds_test_support)
  herding_add_gtest(test_writer_tracker SOURCES test/test_writer_tracker.cpp
    LIBRARIES herding_dds)
  herding_add_gtest(test_episode_channel SOURCES test/test_episode_channel.cpp
    LIBRARIES herding_dds)
  herding_add_gtest(test_credentials SOURCES test/test_credentials.cpp LIBRARIES herding_dds)
  herding_add_gtest(test_security SOURCES test/test_security.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 152)
  herding_add_gtest(test_writer_identities SOURCES test/test_writer_identities.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 231)
  herding_add_gtest(test_serialized_reader SOURCES test/test_serialized_reader.cpp
    LIBRARIES herding_dds_test_support DOMAIN_ID 10)
endif()
