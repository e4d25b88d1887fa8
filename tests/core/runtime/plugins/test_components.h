// A minimal component shared by the test plugins.
#pragma once

#include "plexus/component.h"
#include "plexus/msg/signals.h"

namespace plexus::test_plugins {

class Constant final : public Component {
 public:
  Constant() { SetPeriodicTrigger(10.0); }
  StepResult Step(const StepContext&) override {
    plexus::msg::Scalar sample;
    sample.value(value_);
    out_.Write(sample);
    return StepResult::kOk;
  }

 private:
  const double& value_ = DeclareReal("value", {.default_value = 1.0, .doc = "what to write"});
  Output<plexus::msg::Scalar>& out_ = DeclareOutput<plexus::msg::Scalar>("out", {});
};

}  // namespace plexus::test_plugins
