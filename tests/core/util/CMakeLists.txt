# Tests of core/src/util, the shared utilities.
plexus_test(text_file_test SOURCES text_file_test.cpp LIBRARIES plexus_util)
plexus_test(text_distance_test SOURCES text_distance_test.cpp LIBRARIES plexus_util)
plexus_test(dds_discovery_test SOURCES dds_discovery_test.cpp LIBRARIES plexus_util fastrtps)
