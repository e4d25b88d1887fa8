# plexus_orientation: orientation from inertial sensors for every IMU robot (README.md). The
# estimators are a library of their own, on Eigen and nothing of Plexus, so that the BROAD
# benchmark (tools/broad_benchmark), the micro benchmarks and the components share one
# implementation: target_link_libraries(<target> PRIVATE plexus_orientation_estimation) and
# #include "orientation/<folder>/<file>.h".
#
# Each folder adds its sources to the library and its tests (target_sources from a folder of its
# own, F Prime style): estimation/ the conventions every estimator shares, imu_csv/ the reader of
# IMU recordings in CSV, complementary/ Madgwick and Mahony, attitude/ QUEST and TRIAD, mekf/ the
# hand paper's MEKF, broad/ the BROAD trials and their error measures.
#
# The components (README.md, "Components") are compiled once, into plexus_orientation_components,
# which the plugin and the component tests link; a folder adds its component's sources with
# target_sources(plexus_orientation_components PRIVATE ...) and its tests with
# plexus_orientation_component_test().

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Sources include "orientation/<folder>/<file>.h", from the plugins/ directory.
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_ORIENTATION_INCLUDE_DIR)

add_library(plexus_orientation_estimation STATIC)
target_include_directories(plexus_orientation_estimation PUBLIC
  "${PLEXUS_ORIENTATION_INCLUDE_DIR}")
target_link_libraries(plexus_orientation_estimation PUBLIC Eigen3::Eigen)
set_target_properties(plexus_orientation_estimation PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

# Only the SDK's headers and libplexus after the archives on the plugin's link line: with the
# toolchain's --as-needed, a libplexus named only before them would be dropped.
add_library(plexus_orientation_components STATIC)
target_link_libraries(plexus_orientation_components PUBLIC plexus_orientation_estimation plexus)
add_dependencies(plexus_orientation_components plexus_msgs)
set_target_properties(plexus_orientation_components PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

plexus_add_plugin(plexus_orientation
  SOURCES plugin.cpp
  LIBRARIES plexus_orientation_components
  INSTALL)

if(PLEXUS_BUILD_TESTS)
  # plexus_orientation_test(<name> SOURCES ...): a GoogleTest executable on the estimation library.
  function(plexus_orientation_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
    plexus_component_test(${name} SOURCES ${ARG_SOURCES}
      LIBRARIES plexus_orientation_estimation ${ARG_LIBRARIES})
  endfunction()
  # plexus_orientation_component_test(<name> SOURCES ...): the same on the components.
  function(plexus_orientation_component_test name)
    plexus_component_test(${name} ${ARGN} LIBRARIES plexus_orientation_components)
  endfunction()
endif()

add_subdirectory(estimation)
add_subdirectory(imu_csv)
add_subdirectory(estimator_component)
add_subdirectory(imu_csv_source)
add_subdirectory(joint_angle)
add_subdirectory(complementary)
add_subdirectory(broad)
add_subdirectory(attitude)
add_subdirectory(mekf)
add_subdirectory(finger_mekf)
add_subdirectory(bias_aware)
add_subdirectory(madgwick_filter)
add_subdirectory(mahony_filter)
add_subdirectory(mekf_filter)
add_subdirectory(finger_mekf_filter)
add_subdirectory(bias_aware_filter)
add_subdirectory(orientation_error)
