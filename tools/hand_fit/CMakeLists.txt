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
