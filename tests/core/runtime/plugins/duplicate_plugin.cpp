// Defines a type that good_plugin.cpp defines too.
#include "plexus/plugin.h"
#include "test_components.h"

PLEXUS_PLUGIN("test_duplicate", "1.0.0") {
  plugin.Add<plexus::test_plugins::Constant>("test/Constant", "the same name again");
}
