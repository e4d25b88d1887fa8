#include "hand/tracking_control/feedforward_curve.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace plexus::hand {
namespace {

using ::testing::DoubleEq;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(FitFeedforward, TakesTheMeanOfTheUpAndDownSweeps) {
  const Result<FeedforwardTable> table =
      FitFeedforward({0, 5e4, 1e5}, {0.10, 0.90, 1.50}, {0.14, 0.96, 1.50}, 1e-3);
  ASSERT_TRUE(table.ok()) << table.message();
  EXPECT_THAT(table->angles_rad, ElementsAre(DoubleEq(0.12), DoubleEq(0.93), DoubleEq(1.50)));
  EXPECT_THAT(table->pressures_pa, ElementsAre(0, 5e4, 1e5));
}

TEST(FitFeedforward, LeavesOutPointsThatDoNotRise) {
  // On the flexion stop the angle stays at 1.75 while the pressure rises: no inverse there.
  const Result<FeedforwardTable> table = FitFeedforward(
      {0, 1e5, 1.5e5, 2e5}, {0.1, 1.6, 1.75, 1.7505}, {0.1, 1.6, 1.75, 1.7505}, 1e-3);
  ASSERT_TRUE(table.ok()) << table.message();
  EXPECT_THAT(table->angles_rad, ElementsAre(0.1, 1.6, 1.75));
  EXPECT_THAT(table->pressures_pa, ElementsAre(0, 1e5, 1.5e5));
}

TEST(FitFeedforward, RefusesASweepItCannotInvert) {
  EXPECT_THAT(FitFeedforward({0, 1e5}, {0.1}, {0.1, 0.2}, 0).message(),
              HasSubstr("2 pressures, 1 up, 2 down"));
  EXPECT_THAT(FitFeedforward({1e5, 0}, {0.1, 0.2}, {0.1, 0.2}, 0).message(),
              HasSubstr("pressure 1 (0 Pa) is not above 1e+05 Pa"));
  EXPECT_THAT(FitFeedforward({0, 1e5}, {0.3, 0.2}, {0.3, 0.2}, 0).message(),
              HasSubstr("does not rise"));
}

TEST(MakeFeedforward, InvertsTheCurveAndHoldsItsEnds) {
  Result<std_blocks::PiecewiseLinear> ff =
      MakeFeedforward("index_upper", {0.12, 0.93, 1.5}, {0, 5e4, 1e5});
  ASSERT_TRUE(ff.ok()) << ff.message();
  EXPECT_DOUBLE_EQ((*ff)(0.93), 5e4);
  EXPECT_DOUBLE_EQ((*ff)(0.525), 2.5e4);
  EXPECT_DOUBLE_EQ((*ff)(0.0), 0.0);  // below the sag: the lowest pressure
  EXPECT_DOUBLE_EQ((*ff)(2.0), 1e5);
}

TEST(MakeFeedforward, RefusesATableThatIsNotMonotoneNamingTheDof) {
  EXPECT_THAT(MakeFeedforward("ring_lower", {0.1, 0.5, 0.9}, {0, 6e4, 5e4}).message(),
              HasSubstr("feedforward_pressures_ring_lower must not decrease"));
  EXPECT_THAT(MakeFeedforward("ring_lower", {0.1, 0.1}, {0, 6e4}).message(),
              HasSubstr("feedforward_angles_ring_lower must increase"));
}

}  // namespace
}  // namespace plexus::hand
