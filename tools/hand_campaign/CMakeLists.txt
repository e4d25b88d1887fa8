# hand_campaign: the hand paper's experiments in simulation (README.md). The library holds the
# campaign so that tests/hand_campaign runs it in small; the executable lands in <build>/bin.
add_library(hand_campaign_lib STATIC campaign.cpp)
target_link_libraries(hand_campaign_lib PUBLIC plexus_campaign_common plexus_hand_layout)
target_include_directories(hand_campaign_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# The runs load these plugins' components.
add_dependencies(hand_campaign_lib plexus_std plexus_hand plexus_orientation)

add_executable(hand_campaign main.cpp)
target_link_libraries(hand_campaign PRIVATE hand_campaign_lib plexus_campaign_command_line)
target_compile_definitions(hand_campaign PRIVATE
  PLEXUS_HAND_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs/hand")
set_target_properties(hand_campaign PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
