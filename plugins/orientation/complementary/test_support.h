// File: orientation/complementary/test_support.h
//
// What the filters' tests share: noise-free samples of a sensor at a known orientation, the bad
// input no estimator may turn into a NaN orientation, and the checks Madgwick's and Mahony's
// tests both make.
#pragma once

#include <gtest/gtest.h>
#include <plexus/testing/allocation_counter.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "orientation/broad/errors.h"
#include "orientation/estimation/estimator.h"
#include "orientation/estimation/imu_sample.h"
#include "orientation/estimation/rotation.h"

namespace plexus::orientation::testing {

// Berlin's field, roughly: 18 uT north, 45 uT down (ENU).
inline const Eigen::Vector3d kEarthField(0.0, 18.0, -45.0);

// The sample a sensor at sensor-to-ENU `orientation` reads at rest, turning at `gyr_rad_s`.
inline ImuSample SampleAt(const Eigen::Quaterniond& orientation,
                          const Eigen::Vector3d& gyr_rad_s = Eigen::Vector3d::Zero()) {
  const Eigen::Quaterniond earth_to_sensor = orientation.conjugate();
  return {.gyr_rad_s = gyr_rad_s,
          .acc_m_s2 = earth_to_sensor * Eigen::Vector3d(0.0, 0.0, 9.81),
          .mag = earth_to_sensor * kEarthField,
          .has_mag = true};
}

inline Eigen::Quaterniond Yaw(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}

// The heading part of the rotation from b to a, BROAD's heading error.
inline double HeadingDifference(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return ErrorBetween(a, b).heading_rad;
}

// BROAD's sample interval.
inline constexpr double kBroadIntervalS = 0.0035;

// A sensor at rest at `truth`, turning at `gyr_rad_s` (a gyroscope bias, at rest), for `seconds`.
inline void HoldAt(OrientationEstimator& filter, const Eigen::Quaterniond& truth, double seconds,
                   const Eigen::Vector3d& gyr_rad_s = Eigen::Vector3d::Zero()) {
  for (int k = 0; k < static_cast<int>(seconds / kBroadIntervalS); ++k) {
    filter.Update(SampleAt(truth, gyr_rad_s), kBroadIntervalS);
  }
}

// Started level, fed samples turned 30 deg in heading whose field is not new, the 9D filter takes
// exactly the steps of the 6D one.
inline void ExpectAStaleFieldGivesTheSixAxisStep(OrientationEstimator& nine_d,
                                                 OrientationEstimator& six_d) {
  nine_d.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  six_d.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  ImuSample stale = SampleAt(Yaw(std::numbers::pi / 6.0));
  stale.has_mag = false;
  for (int k = 0; k < 100; ++k) {
    nine_d.Update(stale, kBroadIntervalS);
    six_d.Update(stale, kBroadIntervalS);
  }
  EXPECT_EQ(nine_d.Orientation().coeffs(), six_d.Orientation().coeffs());
}

struct BadInput {
  std::string name;
  ImuSample sample;
  double dt_s;
};

// Each a sample of a sensor turning about a tilted axis with one thing wrong with it.
inline std::vector<BadInput> BadInputs() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()));
  const ImuSample good = SampleAt(tilted, {0.3, -0.2, 0.5});
  const auto with = [&good](auto change) {
    ImuSample sample = good;
    change(sample);
    return sample;
  };
  return {
      {"nan gyroscope", with([&](ImuSample& s) { s.gyr_rad_s.y() = nan; }), 0.01},
      {"infinite gyroscope", with([&](ImuSample& s) { s.gyr_rad_s.x() = inf; }), 0.01},
      {"saturated gyroscope", with([](ImuSample& s) { s.gyr_rad_s.setConstant(34.9); }), 0.01},
      {"nan accelerometer", with([&](ImuSample& s) { s.acc_m_s2.z() = nan; }), 0.01},
      {"zero accelerometer", with([](ImuSample& s) { s.acc_m_s2.setZero(); }), 0.01},
      {"huge accelerometer", with([](ImuSample& s) { s.acc_m_s2 *= 1e300; }), 0.01},
      {"nan magnetometer", with([&](ImuSample& s) { s.mag.x() = nan; }), 0.01},
      {"zero magnetometer", with([](ImuSample& s) { s.mag.setZero(); }), 0.01},
      {"field along gravity", with([](ImuSample& s) { s.mag = s.acc_m_s2; }), 0.01},
      {"all nan",
       {.gyr_rad_s = Eigen::Vector3d::Constant(nan),
        .acc_m_s2 = Eigen::Vector3d::Constant(nan),
        .mag = Eigen::Vector3d::Constant(nan),
        .has_mag = true},
       0.01},
      {"zero interval", good, 0.0},
      {"negative interval", good, -0.01},
      {"nan interval", good, nan},
      {"infinite interval", good, inf},
      {"a gap of an hour", good, 3600.0},
  };
}

inline bool IsUnitAndFinite(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 1e-12;
}

// Started level and held 30 deg round in heading for `seconds`, the 9D filter turns to the new
// heading and the 6D one keeps its own.
inline void ExpectOnlyTheMagnetometerCorrectsTheHeading(OrientationEstimator& nine_d,
                                                        OrientationEstimator& six_d,
                                                        double seconds) {
  nine_d.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  six_d.Initialize(SampleAt(Eigen::Quaterniond::Identity()));
  const Eigen::Quaterniond turned = Yaw(std::numbers::pi / 6.0);
  HoldAt(nine_d, turned, seconds);
  HoldAt(six_d, turned, seconds);
  EXPECT_LT(std::abs(HeadingDifference(nine_d.Orientation(), turned)),
            0.1 * std::numbers::pi / 180);
  EXPECT_NEAR(HeadingDifference(six_d.Orientation(), turned), std::numbers::pi / 6.0, 1e-6);
}

// A filter whose corrections are off integrates a constant rate exactly: one Euler step turns by
// 2 atan(|w| dt / 2), short of |w| dt by (|w| dt)^3 / 12 per step.
inline void ExpectItIntegratesAConstantRotation(OrientationEstimator& uncorrected) {
  const Eigen::Quaterniond start(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  uncorrected.Initialize(SampleAt(start));
  const Eigen::Vector3d rate(0.4, -1.0, 0.7);  // rad/s in the sensor frame
  const double dt = 0.001;
  for (int k = 0; k < 1000; ++k) uncorrected.Update(SampleAt(start, rate), dt);
  EXPECT_LT(AngleBetween(uncorrected.Orientation(), start * QuaternionFromRotationVector(rate)),
            1e-6);
}

// What a test adds to the bad-input checks below: nothing.
struct NothingElse {
  template <typename Filter>
  void operator()(const Filter&, const std::string&) const {}
};

// Started on and fed each of BadInputs(), 6D and 9D (`make(use_magnetometer)`), a filter's
// orientation stays a unit quaternion; `also(filter, name)` checks what else must stay sane.
template <typename Make, typename Also = NothingElse>
void ExpectBadInputNeverMakesTheOrientationNaN(const Make& make, const Also& also = {}) {
  for (const BadInput& bad : BadInputs()) {
    for (const bool use_magnetometer : {false, true}) {
      auto filter = make(use_magnetometer);
      filter.Initialize(bad.sample);
      EXPECT_TRUE(IsUnitAndFinite(filter.Orientation())) << bad.name;
      for (int k = 0; k < 10; ++k) filter.Update(bad.sample, bad.dt_s);
      EXPECT_TRUE(IsUnitAndFinite(filter.Orientation())) << bad.name;
      also(filter, bad.name);
    }
  }
}

// A sample whose rate or interval cannot be integrated leaves the estimate of a filter from
// `make()` as it was; `also(filter, name)` checks what else it must leave.
template <typename Make, typename Also = NothingElse>
void ExpectAnUnusableGyroscopeOrIntervalLeavesTheEstimate(const Make& make, const Also& also = {}) {
  const Eigen::Quaterniond start(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  for (const BadInput& bad : BadInputs()) {
    const bool unusable =
        !bad.sample.gyr_rad_s.allFinite() || !(bad.dt_s > 0.0) || !std::isfinite(bad.dt_s);
    if (!unusable) continue;
    auto filter = make();
    filter.Initialize(SampleAt(start));
    const Eigen::Quaterniond before = filter.Orientation();
    filter.Update(bad.sample, bad.dt_s);
    EXPECT_EQ(filter.Orientation().coeffs(), before.coeffs()) << bad.name;
    also(filter, bad.name);
  }
}

// Update() allocates nothing, turning at a heading of 0.2 rad.
inline void ExpectUpdateAllocatesNothing(OrientationEstimator& filter) {
  const ImuSample sample = SampleAt(Yaw(0.2), {0.1, 0.2, 0.3});
  filter.Initialize(sample);
  plexus::testing::AllocationScope scope;
  for (int k = 0; k < 100; ++k) filter.Update(sample, kBroadIntervalS);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace plexus::orientation::testing
