# neck_campaign: the soft-neck paper's experiments in simulation (README.md). The library holds
# the campaign so that tests/neck_campaign runs it in small; the executable lands in <build>/bin.
add_library(neck_campaign_lib STATIC campaign.cpp)
target_link_libraries(neck_campaign_lib PUBLIC plexus_campaign_common plexus_std_fractional_pi)
target_include_directories(neck_campaign_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# The runs load these plugins' components.
add_dependencies(neck_campaign_lib plexus_std plexus_neck plexus_canopen_plugin plexus_orientation)

add_executable(neck_campaign main.cpp)
target_link_libraries(neck_campaign PRIVATE neck_campaign_lib plexus_campaign_command_line)
target_compile_definitions(neck_campaign PRIVATE
  PLEXUS_NECK_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs/neck")
set_target_properties(neck_campaign PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
