// Needs a symbol that no library provides, so dlopen() itself fails.
#include "plexus/plugin.h"
#include "test_components.h"

extern "C" int plexus_test_symbol_nobody_defines();

PLEXUS_PLUGIN("test_unresolved", "1.0.0") {
  if (plexus_test_symbol_nobody_defines() == 0) return;
  plugin.Add<plexus::test_plugins::Constant>("test/Unresolved", "never registered");
}
