# Tests of core/src/monitor (the DDS tools' library), one executable per source.
plexus_test(qos_match_test SOURCES qos_match_test.cpp LIBRARIES plexus)
plexus_test(expectation_test SOURCES expectation_test.cpp LIBRARIES plexus)
plexus_test(topic_statistics_test SOURCES topic_statistics_test.cpp LIBRARIES plexus)
plexus_test(mcap_test SOURCES mcap_test.cpp LIBRARIES plexus ZLIB::ZLIB)  # zlib: the test recomputes CRCs itself
