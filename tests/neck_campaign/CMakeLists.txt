# The soft-neck campaign (tools/neck_campaign) in small, end to end.
plexus_test(neck_campaign_test SOURCES campaign_test.cpp LIBRARIES neck_campaign_lib)
target_compile_definitions(neck_campaign_test PRIVATE
  PLEXUS_BUILD_PLUGIN_DIR="${PLEXUS_PLUGIN_OUTPUT_DIR}")
