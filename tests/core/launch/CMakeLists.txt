# Tests of core/src/launch: the system file's reader and check (with the real std plugin from the
# build tree), and the launcher with real child processes (/bin/sh programs that say when they
# start and stop). `plexus launch` as users run it is tests/cli/launch_command_test.cpp.
plexus_test(system_xml_test SOURCES system_xml_test.cpp LIBRARIES plexus_launch)
plexus_test(system_check_test SOURCES system_check_test.cpp
  LIBRARIES plexus_launch plexus_runtime)
target_compile_definitions(system_check_test PRIVATE
  PLEXUS_BUILD_PLUGIN_DIR="${PLEXUS_PLUGIN_OUTPUT_DIR}")
add_dependencies(system_check_test plexus_std)
plexus_test(launcher_test SOURCES launcher_test.cpp LIBRARIES plexus_launch)
