# pneunet_campaign: Table III of the PneuNet study in simulation (README.md). The library holds the
# campaign so that tests/pneunet_campaign runs it in small; the executable lands in <build>/bin.
add_library(pneunet_campaign_lib STATIC campaign.cpp statistics.cpp)
# It drives the test runner and the host, the layers below the CLI (core/CMakeLists.txt).
target_link_libraries(pneunet_campaign_lib PUBLIC plexus_campaign_common)
target_include_directories(pneunet_campaign_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# The trials load these plugins' components.
add_dependencies(pneunet_campaign_lib plexus_std plexus_pneunet)

add_executable(pneunet_campaign main.cpp)
target_link_libraries(pneunet_campaign PRIVATE pneunet_campaign_lib plexus_campaign_command_line)
target_compile_definitions(pneunet_campaign PRIVATE
  PLEXUS_PNEUNET_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs/pneunet")
set_target_properties(pneunet_campaign PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
