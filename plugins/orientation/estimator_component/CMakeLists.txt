target_sources(plexus_orientation_components PRIVATE
  estimator_component.cpp message_conversion.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_orientation_component_test(plexus_orientation_estimator_component_test
    SOURCES estimator_component_test.cpp message_conversion_test.cpp)
  plexus_orientation_component_test(plexus_orientation_stamp_matcher_test
    SOURCES stamp_matcher_test.cpp)
endif()
