# What the experiment campaigns share (runs.h): parallel lockstep runs through the test runner.
add_library(plexus_campaign_common STATIC runs.cpp)
target_link_libraries(plexus_campaign_common PUBLIC plexus_testrun Threads::Threads)
target_include_directories(plexus_campaign_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")

# What the campaign tools' mains share (command_line.h): their command line and the run around
# the campaign. It brings the CLI's argument parser, which the mains used to compile each.
add_library(plexus_campaign_command_line STATIC
  command_line.cpp "${CMAKE_SOURCE_DIR}/core/src/cli/arguments.cpp")
target_link_libraries(plexus_campaign_command_line PUBLIC plexus_campaign_common plexus_cli_headers)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_campaign_command_line_test
    SOURCES command_line_test.cpp LIBRARIES plexus_campaign_command_line)
endif()
