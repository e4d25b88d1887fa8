// The fixture of the campaigns' tests (tests/pneunet_campaign, tests/neck_campaign): the build's
// plugins, loaded once per test suite from PLEXUS_BUILD_PLUGIN_DIR (the test target defines it),
// for the runs each test starts. Header-only.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runtime/plugin_loader.h"

namespace plexus::campaign {

class CampaignTestFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plugins_ = new internal::PluginCatalog(std::vector<std::string>{PLEXUS_BUILD_PLUGIN_DIR});
    plugins_->LoadAll();
  }
  static void TearDownTestSuite() { delete plugins_; }

  static inline internal::PluginCatalog* plugins_ = nullptr;
};

}  // namespace plexus::campaign
