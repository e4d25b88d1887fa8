#include "hand/layout/hand_layout.h"

#include <gtest/gtest.h>

#include <set>

namespace plexus::hand {
namespace {

TEST(HandLayout, EverySensorButThePalmMeasuresExactlyTheDofsThatMoveIt) {
  std::set<std::size_t> moved;
  for (const Dof& dof : kDofs) {
    ASSERT_EQ(dof.parent_sensor.has_value(), dof.child_sensor.has_value()) << dof.name;
    if (!dof.child_sensor) continue;
    EXPECT_LT(*dof.parent_sensor, kSensorCount) << dof.name;
    EXPECT_LT(*dof.child_sensor, kSensorCount) << dof.name;
    EXPECT_NE(*dof.parent_sensor, *dof.child_sensor) << dof.name;
    moved.insert(*dof.child_sensor);
  }
  EXPECT_EQ(moved.size(), kSensorCount - 1);
  EXPECT_FALSE(moved.contains(*SensorId("palm")));
}

TEST(HandLayout, OnlyTheUpperThumbPhalanxHasNoSensor) {
  int without = 0;
  for (const Dof& dof : kDofs) {
    if (!dof.child_sensor) {
      ++without;
      EXPECT_EQ(dof.name, "thumb_upper");
    }
  }
  EXPECT_EQ(without, 1);
}

TEST(HandLayout, SensorIdFindsNamesAndRefusesOthers) {
  EXPECT_EQ(SensorId("palm"), 0u);
  EXPECT_EQ(SensorId("little_upper"), 10u);
  EXPECT_FALSE(SensorId("thumb_upper").has_value());
}

}  // namespace
}  // namespace plexus::hand
