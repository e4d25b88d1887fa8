target_sources(plexus_orientation_components PRIVATE finger_mekf_filter.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_orientation_component_test(plexus_orientation_finger_mekf_filter_test
    SOURCES finger_mekf_filter_test.cpp)
endif()
