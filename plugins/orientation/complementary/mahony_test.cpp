#include "orientation/complementary/mahony.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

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

TEST(Mahony, StartsAtTheSamplesOrientationAndHoldsItAtRest) {
  const Eigen::Quaterniond truth(
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 1, -0.2).normalized()));
  MahonyFilter filter;
  filter.Initialize(SampleAt(truth));
  EXPECT_LT(AngleBetween(filter.Orientation(), truth), 1e-9);
  HoldAt(filter, truth, 10.0);
  // Unlike Madgwick's normalised step, the correction vanishes at the truth.
  EXPECT_LT(AngleBetween(filter.Orientation(), truth), 1e-9);
}

TEST(Mahony, PullsAWrongInclinationToGravityAtRateKp) {
  MahonyFilter filter({.kp = 1.0, .ki = 0.0, .use_magnetometer = false});
  filter.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitX()));
  // |a x v| = sin(error): for small errors the error decays as exp(-kp t).
  HoldAt(filter, tilted, 1.0);
  const double after_one = AngleBetween(filter.Orientation(), tilted);
  EXPECT_GT(after_one, 20 * kDeg * std::exp(-1.0) * 0.9);
  EXPECT_LT(after_one, 20 * kDeg * std::exp(-1.0) * 1.1);
  HoldAt(filter, tilted, 10.0);
  EXPECT_LT(AngleBetween(filter.Orientation(), tilted), 0.01 * kDeg);
}

TEST(Mahony, CorrectsHeadingWithTheMagnetometerAndOnlyThen) {
  // The field is 68 deg steep: its cross product turns the heading at about kp cos^2(68 deg).
  MahonyFilter nine_d({.kp = 1.0, .ki = 0.0});
  MahonyFilter six_d({.kp = 1.0, .ki = 0.0, .use_magnetometer = false});
  testing::ExpectOnlyTheMagnetometerCorrectsTheHeading(nine_d, six_d, 120.0);
}

TEST(Mahony, ASampleWithoutANewFieldGetsGravityAlone) {
  MahonyFilter nine_d;
  MahonyFilter six_d({.use_magnetometer = false});
  ExpectAStaleFieldGivesTheSixAxisStep(nine_d, six_d);
}

TEST(Mahony, TheIntegralLearnsAConstantGyroscopeBias) {
  // Gains whose loop settles in a few minutes even about the vertical, which only the 68 deg steep
  // field corrects (BROAD's ki would take an hour).
  MahonyFilter filter({.kp = 1.0, .ki = 0.5});
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()));
  const Eigen::Vector3d bias(0.01, -0.02, 0.015);
  filter.Initialize(SampleAt(truth));
  HoldAt(filter, truth, 300.0, bias);
  EXPECT_LT((filter.GyroscopeBias() - bias).norm(), 1e-6) << filter.GyroscopeBias().transpose();
  EXPECT_LT(AngleBetween(filter.Orientation(), truth), 1e-6);
  // Proportional feedback alone learns nothing and holds the orientation off (by bias / kp about a
  // horizontal axis, more about the vertical, which the steep field corrects weakly).
  MahonyFilter proportional({.kp = 1.0, .ki = 0.0});
  proportional.Initialize(SampleAt(truth));
  HoldAt(proportional, truth, 60.0, bias);
  EXPECT_EQ(proportional.GyroscopeBias(), Eigen::Vector3d::Zero());
  EXPECT_GT(AngleBetween(proportional.Orientation(), truth), bias.norm());
  // Initialize forgets the bias.
  filter.Initialize(SampleAt(truth));
  EXPECT_EQ(filter.GyroscopeBias(), Eigen::Vector3d::Zero());
}

TEST(Mahony, WithoutCorrectionIntegratesAConstantRotation) {
  MahonyFilter filter({.kp = 0.0, .ki = 0.0});
  testing::ExpectItIntegratesAConstantRotation(filter);
}

TEST(Mahony, BadInputNeverMakesTheOrientationNaN) {
  testing::ExpectBadInputNeverMakesTheOrientationNaN(
      [](bool use_magnetometer) { return MahonyFilter({.use_magnetometer = use_magnetometer}); },
      [](const MahonyFilter& filter, const std::string& name) {
        EXPECT_TRUE(filter.GyroscopeBias().allFinite()) << name;
      });
}

TEST(Mahony, AnUnusableGyroscopeOrIntervalLeavesTheEstimate) {
  testing::ExpectAnUnusableGyroscopeOrIntervalLeavesTheEstimate(
      [] { return MahonyFilter(); },
      [](const MahonyFilter& filter, const std::string& name) {
        EXPECT_EQ(filter.GyroscopeBias(), Eigen::Vector3d::Zero()) << name;
      });
}

TEST(Mahony, WithoutAnAccelerometerTheBiasCorrectedGyroscopeAdvances) {
  MahonyFilter filter({.kp = 1.0, .ki = 0.5});
  const Eigen::Quaterniond truth = Yaw(0.3);
  const Eigen::Vector3d bias(0.01, -0.02, 0.015);
  filter.Initialize(SampleAt(truth));
  HoldAt(filter, truth, 300.0, bias);
  const Eigen::Quaterniond before = filter.Orientation();
  // Only the biased gyroscope, and the filter knows its bias: the estimate stays put.
  const ImuSample no_gravity{.gyr_rad_s = bias, .mag = SampleAt(truth).mag, .has_mag = true};
  for (int k = 0; k < 1000; ++k) filter.Update(no_gravity, kDt);
  EXPECT_LT(AngleBetween(filter.Orientation(), before), 1e-5);
}

// One update of SparkFun's MahonyQuaternionUpdate worked out by hand in its own terms: q = (q0, q1,
// q2, q3) sensor-to-NWU, the unit measurements a and m, the field's earth direction
// b = (bx, 0, bz), the error e = a x v + m x w, the rate g + kp e, and the scalar part stepped
// before the vector part, which uses the stepped scalar.
Eigen::Quaterniond SparkFunStep(const Eigen::Quaterniond& q_nwu, const ImuSample& sample, double kp,
                                double dt) {
  const double q0 = q_nwu.w(), q1 = q_nwu.x(), q2 = q_nwu.y(), q3 = q_nwu.z();
  const Eigen::Vector3d a = sample.acc_m_s2.normalized();
  const Eigen::Vector3d m = sample.mag.normalized();
  // The rows of the sensor-to-earth matrix.
  const Eigen::Vector3d r1(1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3),
                           2 * (q1 * q3 + q0 * q2));
  const Eigen::Vector3d r2(2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3),
                           2 * (q2 * q3 - q0 * q1));
  const Eigen::Vector3d r3(2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1),
                           1 - 2 * (q1 * q1 + q2 * q2));
  const double bx = std::hypot(r1.dot(m), r2.dot(m));
  const double bz = r3.dot(m);
  // Earth's up and the field's reference in the sensor frame: the columns of the transpose.
  const Eigen::Vector3d v = r3;
  const Eigen::Vector3d w = bx * r1 + bz * r3;
  const Eigen::Vector3d g = sample.gyr_rad_s + kp * (a.cross(v) + m.cross(w));
  const double h = 0.5 * dt;
  const double p0 = q0 + (-q1 * g.x() - q2 * g.y() - q3 * g.z()) * h;
  const double p1 = q1 + (p0 * g.x() + q2 * g.z() - q3 * g.y()) * h;
  const double p2 = q2 + (p0 * g.y() - q1 * g.z() + q3 * g.x()) * h;
  const double p3 = q3 + (p0 * g.z() + q1 * g.y() - q2 * g.x()) * h;
  return Eigen::Quaterniond(p0, p1, p2, p3).normalized();
}

TEST(Mahony, TheSparkFunVariantTakesSparkFunsStep) {
  const Eigen::Quaterniond start(
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1.0, 0.4).normalized()));
  // A sample of another pose, turning fast, over a long interval: the orders differ visibly.
  const ImuSample sample = SampleAt(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1.0, -0.3, 0.6).normalized())),
      {0.4, -1.2, 0.9});
  const double dt = 0.05;
  const Eigen::Quaterniond nwu_from_enu = EastNorthUpFrom(EarthFrame::kNorthWestUp).conjugate();
  const auto step = [&](MahonyVariant variant) {
    MahonyFilter filter({.kp = kSparkFunKp, .ki = kSparkFunKi, .variant = variant});
    filter.Initialize(SampleAt(start));
    filter.Update(sample, dt);
    return filter.Orientation();
  };
  const Eigen::Quaterniond by_hand = EastNorthUpFrom(EarthFrame::kNorthWestUp) *
                                     SparkFunStep(nwu_from_enu * start, sample, kSparkFunKp, dt);
  EXPECT_LT(AngleBetween(step(MahonyVariant::kSparkFun), by_hand), 1e-12);
  // The published Euler step is another one, by O(dt^2).
  EXPECT_GT(AngleBetween(step(MahonyVariant::kStandard), by_hand), 1e-4);
  // The lab's sketch takes the same step with the gyroscope zeroed.
  ImuSample still = sample;
  still.gyr_rad_s.setZero();
  EXPECT_LT(AngleBetween(step(MahonyVariant::kSparkFunZeroGyro),
                         EastNorthUpFrom(EarthFrame::kNorthWestUp) *
                             SparkFunStep(nwu_from_enu * start, still, kSparkFunKp, dt)),
            1e-12);
}

TEST(Mahony, TheZeroGyroVariantNeverReadsTheGyroscope) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()));
  std::vector<Eigen::Quaterniond> ends;
  for (const Eigen::Vector3d& rate :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, -2, 1), Eigen::Vector3d(nan, 0, 0)}) {
    MahonyFilter filter(
        {.kp = kSparkFunKp, .ki = 0.0, .variant = MahonyVariant::kSparkFunZeroGyro});
    filter.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
    HoldAt(filter, truth, 0.2, rate);
    ends.push_back(filter.Orientation());
  }
  EXPECT_EQ(ends[1].coeffs(), ends[0].coeffs());
  EXPECT_EQ(ends[2].coeffs(), ends[0].coeffs());
}

TEST(Mahony, TheZeroGyroVariantPullsToTheAccelerometerAndMagnetometerPoseAtRateKp) {
  // 6D: a wrong inclination decays as exp(-kp t) (|a x v| = sin(error)), whatever the gyroscope
  // says (here a turn that would carry the standard filter away).
  const Eigen::Vector3d spinning(0.5, -0.3, 1.0);
  MahonyFilter six_d({.kp = kSparkFunKp,
                      .ki = 0.0,
                      .use_magnetometer = false,
                      .variant = MahonyVariant::kSparkFunZeroGyro});
  six_d.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitX()));
  HoldAt(six_d, tilted, 1.0 / kSparkFunKp, spinning);
  const double after_one = AngleBetween(six_d.Orientation(), tilted);
  EXPECT_GT(after_one, 20 * kDeg * std::exp(-1.0) * 0.9);
  EXPECT_LT(after_one, 20 * kDeg * std::exp(-1.0) * 1.1);
  // 9D: the whole pose, heading included, the one the accelerometer and field give.
  MahonyFilter nine_d({.kp = kSparkFunKp, .ki = 0.0, .variant = MahonyVariant::kSparkFunZeroGyro});
  nine_d.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  const Eigen::Quaterniond pose = Yaw(40 * kDeg) * tilted;
  // The heading converges far slower than kp (by about kp cos^2(68 deg) / 2: the steep field's
  // horizontal part is small), hence the long hold.
  HoldAt(nine_d, pose, 30.0, spinning);
  EXPECT_LT(AngleBetween(nine_d.Orientation(), pose), 1e-6);
}

TEST(Mahony, TheSparkFunVariantsNeverMakeTheOrientationNaN) {
  for (const testing::BadInput& bad : testing::BadInputs()) {
    for (const MahonyVariant variant :
         {MahonyVariant::kSparkFun, MahonyVariant::kSparkFunZeroGyro}) {
      MahonyFilter filter({.kp = kSparkFunKp, .ki = 0.0, .variant = variant});
      filter.Initialize(bad.sample);
      for (int k = 0; k < 10; ++k) filter.Update(bad.sample, bad.dt_s);
      EXPECT_TRUE(testing::IsUnitAndFinite(filter.Orientation())) << bad.name;
    }
  }
}

TEST(Mahony, UpdateAllocatesNothing) {
  for (const MahonyVariant variant :
       {MahonyVariant::kStandard, MahonyVariant::kSparkFun, MahonyVariant::kSparkFunZeroGyro}) {
    MahonyFilter filter({.variant = variant});
    testing::ExpectUpdateAllocatesNothing(filter);
  }
}

}  // namespace
}  // namespace plexus::orientation
