# One finger's MEKF (palm, lower and upper phalanx) with the paper's checks across phalanges.
target_sources(plexus_orientation_estimation PRIVATE finger_mekf.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_orientation_test(plexus_orientation_finger_mekf_test SOURCES finger_mekf_test.cpp)
endif()
