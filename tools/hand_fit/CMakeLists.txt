# plexus_hand_fit: fits hand/TrackingControl's angle-pressure feedforward from a quasi-static
# sweep (lockstep runs of the simulated hand, or a recorded CSV) and writes it as a graph include
# file (README.md); the executable lands in <build>/bin.
add_executable(plexus_hand_fit main.cpp sweep.cpp "${CMAKE_SOURCE_DIR}/core/src/cli/arguments.cpp")
target_link_libraries(plexus_hand_fit PRIVATE
  plexus_campaign_common plexus_hand_feedforward_curve plexus_cli_headers)
target_include_directories(plexus_hand_fit PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(plexus_hand_fit PRIVATE
  PLEXUS_HAND_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs/hand")
# The sweeps load the simulated hand.
add_dependencies(plexus_hand_fit plexus_hand)
set_target_properties(plexus_hand_fit PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

if(PLEXUS_BUILD_TESTS)
  # The committed include is what the tool writes from the simulated hand's sweeps.
  add_test(NAME tools/hand_fit/sweep
           COMMAND plexus_hand_fit --output "${CMAKE_CURRENT_BINARY_DIR}/tracking_controller.xml")
  set_tests_properties(tools/hand_fit/sweep PROPERTIES FIXTURES_SETUP hand_fit_sweep
    PASS_REGULAR_EXPRESSION "thumb_upper points [0-9]+ angles 0\\.11[0-9]* \\.\\. 1\\.75")
  add_test(NAME tools/hand_fit/config_is_current
           COMMAND ${CMAKE_COMMAND} -E compare_files
                   "${CMAKE_CURRENT_BINARY_DIR}/tracking_controller.xml"
                   "${CMAKE_SOURCE_DIR}/configs/hand/tracking_controller.xml")
  set_tests_properties(tools/hand_fit/config_is_current PROPERTIES FIXTURES_REQUIRED hand_fit_sweep)
  # A recorded sweep: the mean of up and down, three points a DOF.
  add_test(NAME tools/hand_fit/recorded_csv
           COMMAND plexus_hand_fit --csv "${CMAKE_CURRENT_SOURCE_DIR}/testdata/sweep.csv"
                   --output "${CMAKE_CURRENT_BINARY_DIR}/recorded.xml")
  set_tests_properties(tools/hand_fit/recorded_csv PROPERTIES PASS_REGULAR_EXPRESSION
    "little_upper points 3 angles 0\\.12 \\.\\. 1\\.5 rad")
  add_test(NAME tools/hand_fit/refuses_unknown_dof
           COMMAND plexus_hand_fit --csv "${CMAKE_CURRENT_SOURCE_DIR}/testdata/bad_dof.csv"
                   --output "${CMAKE_CURRENT_BINARY_DIR}/bad.xml")
  set_tests_properties(tools/hand_fit/refuses_unknown_dof PROPERTIES PASS_REGULAR_EXPRESSION
    "bad_dof.csv:2: \"thumb\" is no DOF of the layout")
endif()
