# hand/tracking_control: hand/TrackingControl, the per-DOF 2-DOF tracking controller (std/Pid's
# PidLaw plus a fitted angle-pressure feedforward), and the fit of that feedforward.
add_library(plexus_hand_feedforward_curve STATIC feedforward_curve.cpp)
target_link_libraries(plexus_hand_feedforward_curve PUBLIC plexus_hand_layout plexus)
set_target_properties(plexus_hand_feedforward_curve PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(plexus_hand_tracking_control STATIC tracking_control.cpp)
target_link_libraries(plexus_hand_tracking_control PUBLIC
  plexus_hand_feedforward_curve plexus_std_pid_law plexus)
add_dependencies(plexus_hand_tracking_control plexus_msgs)
set_target_properties(plexus_hand_tracking_control PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_hand_feedforward_curve_test
    SOURCES feedforward_curve_test.cpp LIBRARIES plexus_hand_feedforward_curve)
  plexus_component_test(plexus_hand_tracking_control_test
    SOURCES tracking_control_test.cpp LIBRARIES plexus_hand_tracking_control)
endif()
