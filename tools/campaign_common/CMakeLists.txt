# What the experiment campaigns share (runs.h): parallel lockstep runs through the test runner.
add_library(plexus_campaign_common STATIC runs.cpp)
target_link_libraries(plexus_campaign_common PUBLIC plexus_testrun Threads::Threads)
target_include_directories(plexus_campaign_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
