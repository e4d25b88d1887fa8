// A shared object without a Plexus descriptor.
extern "C" __attribute__((visibility("default"))) int plexus_test_not_a_plugin() { return 42; }
