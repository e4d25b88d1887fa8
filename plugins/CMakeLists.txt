# Plugins shipped with Plexus, one folder each (each folder's README lists its components).

if(PLEXUS_BUILD_TESTS)
  # plexus_component_test(<name> SOURCES ... [LIBRARIES ...]): a GoogleTest executable against
  # component libraries, the SDK runtime (libplexus, as the plugin links it: no host) and its test
  # helpers (Plexus::testing), whose allocation counter is for the real-time tests.
  function(plexus_component_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_include_directories(${name} PRIVATE "${CMAKE_SOURCE_DIR}/tests")
    target_link_libraries(${name} PRIVATE
      ${ARG_LIBRARIES} plexus_testing GTest::gtest_main GTest::gmock)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
  endfunction()
endif()

add_subdirectory(common)
add_subdirectory(std)
add_subdirectory(pneunet)
add_subdirectory(orientation)
add_subdirectory(canopen)
add_subdirectory(neck)
add_subdirectory(hand)
