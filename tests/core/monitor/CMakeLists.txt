# Tests of core/src/monitor (the DDS tools' library), one executable per source.

# Runs tests/tools/dds_peer, a plain Fast DDS application, as the foreign publisher.
plexus_test(type_discovery_test
  SOURCES type_discovery_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
  LIBRARIES plexus)
target_compile_definitions(type_discovery_test PRIVATE DDS_PEER_PATH="$<TARGET_FILE:dds_peer>")
add_dependencies(type_discovery_test dds_peer)
