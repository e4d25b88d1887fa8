# plexus_test(<name> SOURCES ... [LIBRARIES ...]): one GoogleTest executable, its tests registered
# with ctest one by one. Tests run with their own temporary directory as working directory.
function(plexus_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${PLEXUS_PRIVATE_INCLUDE}" "${CMAKE_SOURCE_DIR}/tests")
  target_compile_definitions(${name} PRIVATE
    PLEXUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PLEXUS_BINARY_DIR="${CMAKE_BINARY_DIR}"
    PLEXUS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endfunction()

set(PLEXUS_PRIVATE_INCLUDE "${CMAKE_SOURCE_DIR}/core/src")

add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(interop)
add_subdirectory(pneunet_campaign)
add_subdirectory(sdk)
add_subdirectory(testrun)
add_subdirectory(tools)

# Every *.test.xml under tests/ and configs/ is a ctest test of its own, run by `plexus test`
# (docs/testing.md): adding a file adds a test.
file(GLOB_RECURSE PLEXUS_TEST_FILES CONFIGURE_DEPENDS
  "${CMAKE_SOURCE_DIR}/tests/*.test.xml" "${CMAKE_SOURCE_DIR}/configs/*.test.xml")
foreach(test_file IN LISTS PLEXUS_TEST_FILES)
  file(RELATIVE_PATH name "${CMAKE_SOURCE_DIR}" "${test_file}")
  add_test(NAME "stack/${name}" COMMAND plexus_cli test "${test_file}")
  set_tests_properties("stack/${name}" PROPERTIES TIMEOUT 120)
endforeach()
