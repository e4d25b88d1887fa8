# Tests of the plexus executable, run as users run it.
add_library(test_lifecycle MODULE plugins/lifecycle_probe_plugin.cpp)
target_link_libraries(test_lifecycle PRIVATE plexus)
set_target_properties(test_lifecycle PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/test_plugins")

plexus_test(plexus_cli_test
  SOURCES plexus_cli_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp")
target_compile_definitions(plexus_cli_test PRIVATE
  PLEXUS_TEST_PLUGIN_FILE="$<TARGET_FILE:test_lifecycle>")
add_dependencies(plexus_cli_test test_lifecycle plexus_cli plexus_std)
