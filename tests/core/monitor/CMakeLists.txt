# Tests of core/src/monitor (the DDS tools' library), one executable per source.
plexus_test(mcap_test SOURCES mcap_test.cpp LIBRARIES plexus ZLIB::ZLIB)  # zlib: the test recomputes CRCs itself
