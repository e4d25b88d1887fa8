# plexus_neck_tilt: inclination and orientation of the neck from its IMU's orientation estimate
# (README.md): the conversion (tilt.h, Eigen only) and the neck/TiltSensor component. Its tests
# run it behind orientation/Mahony, whose components library it links for the message conversion.
add_library(plexus_neck_tilt STATIC tilt.cpp tilt_sensor.cpp)
target_include_directories(plexus_neck_tilt PUBLIC "${PLEXUS_NECK_INCLUDE_DIR}")
# libplexus after the archives on the plugin's link line (plexus_orientation_components ends with
# it): with the toolchain's --as-needed, a libplexus named only before them would be dropped.
target_link_libraries(plexus_neck_tilt PUBLIC plexus_orientation_components)
add_dependencies(plexus_neck_tilt plexus_msgs)
set_target_properties(plexus_neck_tilt PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_neck_tilt_test SOURCES tilt_test.cpp LIBRARIES plexus_neck_tilt)
  plexus_component_test(plexus_neck_tilt_sensor_test
    SOURCES tilt_sensor_test.cpp LIBRARIES plexus_neck_tilt)
endif()
