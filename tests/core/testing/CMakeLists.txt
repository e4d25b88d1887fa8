# Tests of the SDK's unit-testing support (plexus/testing/).
plexus_test(component_harness_test SOURCES component_harness_test.cpp LIBRARIES plexus)
