# The hand campaign (tools/hand_campaign) in small, end to end.
plexus_test(hand_campaign_test SOURCES campaign_test.cpp LIBRARIES hand_campaign_lib)
target_compile_definitions(hand_campaign_test PRIVATE
  PLEXUS_BUILD_PLUGIN_DIR="${PLEXUS_PLUGIN_OUTPUT_DIR}")
