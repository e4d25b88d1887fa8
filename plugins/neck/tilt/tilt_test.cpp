#include "neck/tilt/tilt.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace plexus::neck {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond About(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

// The platform's rotation in the base frame (z up, x towards cable 1) for inclination alpha and
// orientation beta: tilted by alpha about the horizontal axis perpendicular to azimuth beta,
// built as Rz(beta) Ry(alpha) Rz(-beta), independently of tilt.h's conversion.
Eigen::Quaterniond Platform(double alpha_rad, double beta_rad) {
  return About(beta_rad, Eigen::Vector3d::UnitZ()) * About(alpha_rad, Eigen::Vector3d::UnitY()) *
         About(-beta_rad, Eigen::Vector3d::UnitZ());
}

// The base's heading in East-North-Up: any, since nothing may depend on it.
const Eigen::Quaterniond kBase = About(1.2, Eigen::Vector3d::UnitZ());

// The sensor-to-ENU orientation of a sensor mounted on the platform by `sensor_to_platform`.
Eigen::Vector3d UpOf(double alpha_rad, double beta_rad,
                     const Eigen::Quaterniond& sensor_to_platform) {
  return UpInSensor(kBase * Platform(alpha_rad, beta_rad) * sensor_to_platform);
}

// |a - b| on the circle, rad.
double AzimuthError(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi));
}

// The paper's orientation error bound at inclination alpha (README.md): its beta satisfies
// tan(beta_paper) = tan(beta) / cos(alpha), off most where tan(beta) = sqrt(cos(alpha)).
double PaperOrientationBound(double alpha_rad) {
  const double c = std::sqrt(std::cos(alpha_rad));
  return std::atan(1.0 / c) - std::atan(c);
}

TEST(Tilt, PitchAndRollAreSparkFunsAndIgnoreTheHeading) {
  for (const Eigen::Quaterniond& q :
       {About(0.3, {1, 2, 3}), About(-1.1, {0.2, -1, 0.5}), About(0.05, {1, 0, 0})}) {
    const PitchRoll angles = PitchRollOf(UpInSensor(q));
    // SparkFun's formulas on the quaternion (q0 the scalar).
    const double q0 = q.w(), q1 = q.x(), q2 = q.y(), q3 = q.z();
    EXPECT_NEAR(angles.pitch_rad, -std::asin(2.0 * (q1 * q3 - q0 * q2)), 1e-12);
    EXPECT_NEAR(angles.roll_rad,
                std::atan2(2.0 * (q0 * q1 + q2 * q3), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3),
                1e-12);
    const PitchRoll turned = PitchRollOf(UpInSensor(About(0.9, Eigen::Vector3d::UnitZ()) * q));
    EXPECT_NEAR(turned.pitch_rad, angles.pitch_rad, 1e-12);
    EXPECT_NEAR(turned.roll_rad, angles.roll_rad, 1e-12);
    EXPECT_LT((UpFrom(angles) - UpInSensor(q)).norm(), 1e-12);
  }
  // The signs SparkFun's comments give: x below the horizon is positive pitch, y above it
  // positive roll.
  EXPECT_GT(PitchRollOf(UpInSensor(About(0.2, Eigen::Vector3d::UnitY()))).pitch_rad, 0.0);
  EXPECT_GT(PitchRollOf(UpInSensor(About(0.2, Eigen::Vector3d::UnitX()))).roll_rad, 0.0);
}

TEST(Tilt, TheOffsetsAreTheRecursiveMeanOfEqs6And7) {
  std::vector<PitchRoll> samples;
  for (int k = 0; k < 500; ++k) {
    samples.push_back({.pitch_rad = 0.03 + 0.01 * std::sin(0.7 * k),
                       .roll_rad = -0.02 + 0.008 * std::cos(1.3 * k + 0.4)});
  }
  PitchRollMean mean;
  double theta = 0.0, phi = 0.0, theta_sum = 0.0, phi_sum = 0.0;
  for (std::size_t i = 1; i <= samples.size(); ++i) {
    mean.Add(samples[i - 1]);
    theta = theta / i * (i - 1) + samples[i - 1].pitch_rad / i;  // eq. 6
    phi = phi / i * (i - 1) + samples[i - 1].roll_rad / i;       // eq. 7
    theta_sum += samples[i - 1].pitch_rad;
    phi_sum += samples[i - 1].roll_rad;
    ASSERT_EQ(mean.mean().pitch_rad, theta) << i;
    ASSERT_EQ(mean.mean().roll_rad, phi) << i;
  }
  EXPECT_EQ(mean.count(), 500);
  EXPECT_NEAR(mean.mean().pitch_rad, theta_sum / 500.0, 1e-15);
  EXPECT_NEAR(mean.mean().roll_rad, phi_sum / 500.0, 1e-15);
  mean.Reset();
  EXPECT_EQ(mean.count(), 0);
}

TEST(Tilt, TheTipAxisFormulaIsExactInEveryQuadrant) {
  const TipAxisConversion convert({}, 0.0);
  for (int alpha_deg = 0; alpha_deg <= 40; alpha_deg += 5) {
    for (int beta_deg = 0; beta_deg < 360; beta_deg += 15) {
      SCOPED_TRACE(::testing::Message() << "alpha " << alpha_deg << " beta " << beta_deg);
      const NeckAngles angles =
          convert(UpOf(alpha_deg * kDeg, beta_deg * kDeg, Eigen::Quaterniond::Identity()));
      EXPECT_NEAR(angles.inclination_rad, alpha_deg * kDeg, 1e-12);
      if (alpha_deg == 0) {
        EXPECT_FALSE(angles.orientation_rad.has_value());
        continue;
      }
      ASSERT_TRUE(angles.orientation_rad.has_value());
      EXPECT_GE(*angles.orientation_rad, 0.0);
      EXPECT_LT(*angles.orientation_rad, 2.0 * std::numbers::pi);
      EXPECT_LT(AzimuthError(*angles.orientation_rad, beta_deg * kDeg), 1e-12);
    }
  }
}

TEST(Tilt, TheMountingIsRemovedAsARotation) {
  // A sensor tilted 4 deg on the platform, and another also turned 70 deg about the platform's
  // up (its x axis 70 deg from cable 1), which sensor_x_azimuth gives.
  const Eigen::Quaterniond tilted = About(4.0 * kDeg, {1.0, 2.0, 0.0});
  const double twist = 70.0 * kDeg;
  for (const auto& [mounting, azimuth] :
       {std::pair{tilted, 0.0},
        std::pair{About(twist, Eigen::Vector3d::UnitZ()) * tilted, twist}}) {
    const PitchRoll offset = PitchRollOf(UpOf(0.0, 0.0, mounting));
    const TipAxisConversion convert(offset, azimuth);
    EXPECT_NEAR(convert(UpOf(0.0, 0.0, mounting)).inclination_rad, 0.0, 1e-12);
    for (int beta_deg = 0; beta_deg < 360; beta_deg += 15) {
      const NeckAngles angles = convert(UpOf(25.0 * kDeg, beta_deg * kDeg, mounting));
      EXPECT_NEAR(angles.inclination_rad, 25.0 * kDeg, 1e-12) << beta_deg;
      EXPECT_LT(AzimuthError(*angles.orientation_rad, beta_deg * kDeg), 1e-12) << beta_deg;
    }
  }
}

TEST(Tilt, ThePapersFormulaHasTheRightInclinationAndAnOrientationSkewedByTaitBryan) {
  for (int alpha_deg = 0; alpha_deg <= 40; alpha_deg += 5) {
    double worst = 0.0;
    for (int beta_deg = 0; beta_deg < 360; beta_deg += 15) {
      SCOPED_TRACE(::testing::Message() << "alpha " << alpha_deg << " beta " << beta_deg);
      const Eigen::Vector3d up = UpOf(alpha_deg * kDeg, beta_deg * kDeg, {1, 0, 0, 0});
      const NeckAngles angles = PaperConversion(PitchRollOf(up), {}, 0.0);
      EXPECT_NEAR(angles.inclination_rad, alpha_deg * kDeg, 1e-7);
      if (alpha_deg == 0) {
        // The lab's 0/0: no orientation rather than NaN.
        EXPECT_FALSE(angles.orientation_rad.has_value());
        continue;
      }
      ASSERT_TRUE(angles.orientation_rad.has_value());
      const double error = AzimuthError(*angles.orientation_rad, beta_deg * kDeg);
      // The mirroring puts it in the right half turn; within the skew's bound.
      EXPECT_LE(error, PaperOrientationBound(alpha_deg * kDeg) + 1e-12);
      worst = std::max(worst, error);
    }
    // The bound is nearly reached at 15 deg steps (its worst beta is near 41-45 deg).
    if (alpha_deg > 0) {
      EXPECT_GT(worst, 0.9 * PaperOrientationBound(alpha_deg * kDeg));
    }
  }
  EXPECT_NEAR(PaperOrientationBound(40.0 * kDeg) / kDeg, 7.6, 0.05);
}

TEST(Tilt, ThePapersOffsetSubtractionLeavesAMountingError) {
  // The same 4 deg mounting: subtracting pitch and roll offsets is not undoing a rotation.
  const Eigen::Quaterniond tilted = About(4.0 * kDeg, {1.0, 2.0, 0.0});
  const PitchRoll offset = PitchRollOf(UpOf(0.0, 0.0, tilted));
  double worst_inclination = 0.0;
  for (int beta_deg = 0; beta_deg < 360; beta_deg += 15) {
    const NeckAngles angles =
        PaperConversion(PitchRollOf(UpOf(25.0 * kDeg, beta_deg * kDeg, tilted)), offset, 0.0);
    worst_inclination = std::max(worst_inclination, std::abs(angles.inclination_rad - 25.0 * kDeg));
  }
  EXPECT_GT(worst_inclination, 0.1 * kDeg);
  EXPECT_LT(worst_inclination, 4.0 * kDeg);
}

TEST(Tilt, WrapsToAFullTurn) {
  EXPECT_EQ(WrapToFullTurn(0.0), 0.0);
  EXPECT_NEAR(WrapToFullTurn(-0.5), 2.0 * std::numbers::pi - 0.5, 1e-15);
  EXPECT_NEAR(WrapToFullTurn(2.0 * std::numbers::pi + 0.25), 0.25, 1e-15);
  EXPECT_EQ(WrapToFullTurn(-1e-300), 0.0);
}

}  // namespace
}  // namespace plexus::neck
