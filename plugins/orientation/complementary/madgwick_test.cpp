#include "orientation/complementary/madgwick.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "orientation/complementary/test_support.h"
#include "orientation/estimation/rotation.h"

namespace plexus::orientation {
namespace {

using testing::ExpectAStaleFieldGivesTheSixAxisStep;
using testing::HeadingDifference;
using testing::HoldAt;
using testing::SampleAt;
using testing::Yaw;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.0035;

TEST(Madgwick, StartsAtTheSamplesOrientationInEastNorthUp) {
  const Eigen::Quaterniond truth =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 3).normalized()));
  MadgwickFilter filter;
  filter.Initialize(SampleAt(truth));
  EXPECT_LT(AngleBetween(filter.Orientation(), truth), 1e-9);
}

TEST(Madgwick, ALevelSensorFacingNorthIsAQuarterTurnFromEast) {
  // Sensor x along the horizontal field: north, ENU +y.
  MadgwickFilter filter;
  filter.Initialize({.acc_m_s2 = {0, 0, 9.81}, .mag = {18, 0, -45}, .has_mag = true});
  EXPECT_TRUE((filter.Orientation() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(Madgwick, AgreeingExactlyWithTheMeasurementLeavesTheGyroscopeAlone) {
  // Turning about up with gravity exactly where predicted: the gradient is exactly zero, and
  // normalising it must neither make the estimate NaN nor drop the gyroscope's turn.
  MadgwickFilter filter({.use_magnetometer = false});
  MadgwickFilter uncorrected({.beta = 0.0, .use_magnetometer = false});
  const ImuSample turning{.gyr_rad_s = {0, 0, 0.5}, .acc_m_s2 = {0, 0, 1}};
  filter.Initialize(turning);
  uncorrected.Initialize(turning);
  for (int k = 0; k < 100; ++k) {
    filter.Update(turning, kDt);
    uncorrected.Update(turning, kDt);
  }
  EXPECT_EQ(filter.Orientation().coeffs(), uncorrected.Orientation().coeffs());
  EXPECT_NEAR(AngleBetween(filter.Orientation(), Eigen::Quaterniond::Identity()), 100 * kDt * 0.5,
              1e-6);
}

TEST(Madgwick, HoldsTheTrueOrientationAtRest) {
  const Eigen::Quaterniond truth(
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 1, -0.2).normalized()));
  MadgwickFilter filter;
  filter.Initialize(SampleAt(truth));
  HoldAt(filter, truth, 10.0);
  // The normalised step keeps moving by beta dt: it dithers about the truth by about that.
  EXPECT_LT(AngleBetween(filter.Orientation(), truth), 2 * 0.12 * kDt * 2);
}

TEST(Madgwick, PullsAWrongInclinationToGravityAtAboutTwiceBeta) {
  MadgwickFilter filter({.beta = 0.12, .use_magnetometer = false});
  filter.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitX()));
  // 2 beta = 0.24 rad/s = 13.8 deg/s: 20 deg take about 1.5 s.
  HoldAt(filter, tilted, 1.0);
  EXPECT_GT(AngleBetween(filter.Orientation(), tilted), 5 * kDeg);
  HoldAt(filter, tilted, 2.0);
  EXPECT_LT(AngleBetween(filter.Orientation(), tilted), 0.1 * kDeg);
}

TEST(Madgwick, CorrectsHeadingWithTheMagnetometerAndOnlyThen) {
  MadgwickFilter nine_d;
  MadgwickFilter six_d({.use_magnetometer = false});
  testing::ExpectOnlyTheMagnetometerCorrectsTheHeading(nine_d, six_d, 20.0);
  EXPECT_LT(AngleBetween(nine_d.Orientation(), Yaw(30 * kDeg)), 0.1 * kDeg);
}

TEST(Madgwick, ASampleWithoutANewFieldGetsTheSixAxisStep) {
  MadgwickFilter nine_d;
  MadgwickFilter six_d({.use_magnetometer = false});
  ExpectAStaleFieldGivesTheSixAxisStep(nine_d, six_d);
}

TEST(Madgwick, TheHalfLengthFieldReferenceTakesAnotherPathToTheSameTruth) {
  // The reference C code compares the measured unit field with a reference half as long: the
  // residual never vanishes, but at the truth its gradient points along q itself, which
  // normalisation discards. The path there differs, the fixed point does not.
  MadgwickFilter report;
  MadgwickFilter reference_code({.magnetic_reference_scale = 0.5});
  report.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  reference_code.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  const Eigen::Quaterniond turned = Yaw(30 * kDeg);
  HoldAt(report, turned, 1.0);
  HoldAt(reference_code, turned, 1.0);
  EXPECT_GT(std::abs(HeadingDifference(reference_code.Orientation(), turned) -
                     HeadingDifference(report.Orientation(), turned)),
            1 * kDeg);
  HoldAt(report, turned, 60.0);
  HoldAt(reference_code, turned, 60.0);
  EXPECT_LT(AngleBetween(report.Orientation(), turned), 0.1 * kDeg);
  EXPECT_LT(AngleBetween(reference_code.Orientation(), turned), 0.1 * kDeg);
}

TEST(Madgwick, WithoutCorrectionIntegratesAConstantRotation) {
  MadgwickFilter filter({.beta = 0.0});
  testing::ExpectItIntegratesAConstantRotation(filter);
}

TEST(Madgwick, BadInputNeverMakesTheOrientationNaN) {
  testing::ExpectBadInputNeverMakesTheOrientationNaN(
      [](bool use_magnetometer) { return MadgwickFilter({.use_magnetometer = use_magnetometer}); });
}

TEST(Madgwick, AnUnusableGyroscopeOrIntervalLeavesTheEstimate) {
  testing::ExpectAnUnusableGyroscopeOrIntervalLeavesTheEstimate([] { return MadgwickFilter(); });
}

TEST(Madgwick, WithoutAnAccelerometerTheGyroscopeAloneAdvances) {
  MadgwickFilter filter;
  MadgwickFilter uncorrected({.beta = 0.0});
  filter.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  uncorrected.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  const ImuSample no_gravity{.gyr_rad_s = {0.1, 0.2, 0.3}, .mag = {0, 18, -45}, .has_mag = true};
  filter.Update(no_gravity, kDt);
  uncorrected.Update(no_gravity, kDt);
  EXPECT_EQ(filter.Orientation().coeffs(), uncorrected.Orientation().coeffs());
}

TEST(Madgwick, UpdateAllocatesNothing) {
  MadgwickFilter filter;
  testing::ExpectUpdateAllocatesNothing(filter);
}

}  // namespace
}  // namespace plexus::orientation
