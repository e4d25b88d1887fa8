// test/ThrowsInConstructor: a component type whose constructor throws, as one that probes for
// hardware when it is made would. The loader reads a type's declarations from an instance, so
// this throws while the plugin loads.
#include <stdexcept>

#include "plexus/plugin.h"

namespace plexus::test_plugins {

class ThrowsInConstructor final : public Component {
 public:
  ThrowsInConstructor() { throw std::runtime_error("no hardware found"); }
  StepResult Step(const StepContext&) override { return StepResult::kOk; }
};

}  // namespace plexus::test_plugins

PLEXUS_PLUGIN("test_throwing_constructor", "1.0.0") {
  plugin.Add<plexus::test_plugins::ThrowsInConstructor>("test/ThrowsInConstructor",
                                                        "throws from its constructor");
}
