// File: std/common/test_util.h
//
// What the plugin's unit tests share: the declared topology compared field by field with the
// tables in each README, and heap allocations counted over many steps.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "plexus/component.h"
#include "plexus/msg/signals.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/component_harness.h"

namespace plexus::std_blocks::test {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
inline constexpr const char* kScalar = "plexus::msg::Scalar";

// A Scalar sample holding `value` (the port fills in the header).
inline msg::Scalar Sample(double value) {
  msg::Scalar sample;
  sample.value(value);
  return sample;
}

struct ExpectedPort {
  std::string name;
  PortDirection direction = PortDirection::kInput;
  std::string type = kScalar;  // "" for a port of any type
  bool required = true;
  bool direct_feedthrough = true;
  bool has_safe_value = false;
};

// Expects exactly `expected`, in declaration order.
inline void ExpectPorts(const Component& component, const std::vector<ExpectedPort>& expected) {
  ASSERT_EQ(component.ports().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const PortSchema& port = component.ports()[i]->schema();
    const ExpectedPort& want = expected[i];
    SCOPED_TRACE("port " + want.name);
    EXPECT_EQ(port.name, want.name);
    EXPECT_EQ(port.direction, want.direction);
    // Ports of any type (AnyInputs) have no type: "" in `expected`.
    EXPECT_EQ(port.type != nullptr ? std::string(port.type->name) : std::string(), want.type);
    if (want.direction == PortDirection::kInput) {
      EXPECT_EQ(port.required, want.required);
      EXPECT_EQ(port.direct_feedthrough, want.direct_feedthrough);
    } else {
      EXPECT_EQ(port.has_safe_value, want.has_safe_value);
    }
  }
}

struct ExpectedParameter {
  std::string name;
  ParameterType type = ParameterType::kReal;
  ParameterValue default_value;
  double min = -kInfinity;
  double max = kInfinity;
  std::string unit;
  std::vector<std::string> choices;
};

// Expects exactly `expected`, in declaration order; every parameter has a default.
inline void ExpectParameters(const Component& component,
                             const std::vector<ExpectedParameter>& expected) {
  ASSERT_EQ(component.parameter_schemas().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const ParameterSchema& schema = component.parameter_schemas()[i];
    const ExpectedParameter& want = expected[i];
    SCOPED_TRACE("parameter " + want.name);
    EXPECT_EQ(schema.name, want.name);
    EXPECT_EQ(schema.type, want.type);
    ASSERT_TRUE(schema.default_value.has_value());
    EXPECT_EQ(FormatParameterValue(*schema.default_value),
              FormatParameterValue(want.default_value));
    EXPECT_EQ(schema.min, want.min);
    EXPECT_EQ(schema.max, want.max);
    EXPECT_EQ(schema.unit, want.unit);
    EXPECT_EQ(schema.choices, want.choices);
    EXPECT_FALSE(schema.doc.empty());
  }
}

inline void ExpectPeriodic(const Component& component, double rate_hz) {
  EXPECT_EQ(component.trigger().kind, Trigger::Kind::kPeriodic);
  EXPECT_EQ(component.trigger().rate_hz, rate_hz);
}

// Runs `steps` steps `period` apart from `first_ns`, calling feed(k) before step k outside the
// count, expects each to succeed, and returns the heap allocations the steps themselves made.
template <typename Feed>
std::uint64_t AllocationsInSteps(plexus::testing::ComponentHarness& harness, int steps,
                                 TimeNs first_ns, TimeNs period, Feed feed) {
  std::uint64_t allocations = 0;
  for (int k = 0; k < steps; ++k) {
    feed(k);
    const plexus::testing::AllocationScope scope;
    const StepResult result = harness.Step(first_ns + k * period);
    allocations += scope.allocations();
    EXPECT_EQ(result, StepResult::kOk) << "step " << k;
  }
  return allocations;
}

}  // namespace plexus::std_blocks::test
