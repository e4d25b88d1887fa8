#include "plexus/plugin.h"
#include "test_components.h"

PLEXUS_PLUGIN("test_good", "1.0.0") {
  plugin.Add<plexus::test_plugins::Constant>("test/Constant", "writes a constant");
}
