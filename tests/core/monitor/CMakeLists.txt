# Tests of core/src/monitor (the DDS tools' library), one executable per source.
plexus_test(qos_match_test SOURCES qos_match_test.cpp LIBRARIES plexus)
plexus_test(expectation_test SOURCES expectation_test.cpp LIBRARIES plexus)
plexus_test(topic_statistics_test SOURCES topic_statistics_test.cpp LIBRARIES plexus)
