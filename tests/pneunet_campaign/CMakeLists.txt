# The PneuNet campaign (tools/pneunet_campaign) in small, and its statistics.
plexus_test(pneunet_campaign_test SOURCES campaign_test.cpp LIBRARIES pneunet_campaign_lib)
target_compile_definitions(pneunet_campaign_test PRIVATE
  PLEXUS_BUILD_PLUGIN_DIR="${PLEXUS_PLUGIN_OUTPUT_DIR}")
