#include "neck/kinematics/spine_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "plexus/testing/allocation_counter.h"

namespace plexus::neck {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The difference of two orientations in degrees, wrapped into (-180, 180].
double AngleDifference(double a, double b) { return std::remainder(a - b, 360.0); }

TEST(SpineKinematics, ZeroTiltGivesEqualCablesAtTheRestLengthAndZeroMotorAngles) {
  const SpineGeometry geometry;
  const CableTriple lengths = CableLengths(geometry, {});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(lengths[i], 0.1, 1e-15) << i;
  for (double angle : MotorAnglesOf(geometry, lengths)) EXPECT_NEAR(angle, 0.0, 1e-12);
  // Unequal radii: still three equal cables, each the hypotenuse of height and radius difference.
  const CableTriple slanted = CableLengths({.base_radius = 0.05, .platform_radius = 0.03}, Bend{});
  for (double length : slanted) EXPECT_NEAR(length, std::hypot(0.1, 0.02), 1e-15);
}

TEST(SpineKinematics, PoseIsAnArcEndTurnedByEulerZyzWithoutTwist) {
  const double alpha = 30 * kDeg, beta = 70 * kDeg, length = 0.1;
  const SpinePose pose = PoseOf(Bend::FromAngles(alpha, beta), length);
  // Independently: Rz(beta) Ry(alpha) Rz(-beta) from Eigen's angle-axis products.
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(-beta, Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  EXPECT_LT((pose.rotation - expected).norm(), 1e-14);
  // A circle of radius L / alpha in the vertical plane at beta.
  const double radius = length / alpha;
  EXPECT_NEAR(pose.position.x(), radius * (1 - std::cos(alpha)) * std::cos(beta), 1e-15);
  EXPECT_NEAR(pose.position.y(), radius * (1 - std::cos(alpha)) * std::sin(beta), 1e-15);
  EXPECT_NEAR(pose.position.z(), radius * std::sin(alpha), 1e-15);
  // Near zero the series replace the quotients: the same arc, to rounding (exact formulas in
  // long double, whose 1 - cos itself keeps only about 11 digits here).
  const long double tiny_alpha = 0.99e-4L;
  const SpinePose tiny = PoseOf(Bend::FromAngles(static_cast<double>(tiny_alpha), 0.0), length);
  EXPECT_NEAR(tiny.position.x(),
              static_cast<double>(length * (1 - std::cos(tiny_alpha)) / tiny_alpha), 1e-15);
  EXPECT_NEAR(tiny.position.z(), static_cast<double>(length * std::sin(tiny_alpha) / tiny_alpha),
              1e-17);
}

// Eq. 1's closed form against its definition, |P + R B_i - A_i| from the pose, over the
// workspace, near zero (the series) and with unequal radii, to rounding.
TEST(SpineKinematics, CableLengthsAreTheAnchorDistancesThroughThePose) {
  for (const SpineGeometry& geometry : {SpineGeometry{}, SpineGeometry{.base_radius = 0.05,
                                                         .platform_radius = 0.035,
                                                         .spine_length = 0.09,
                                                         .first_cable_angle = 30 * kDeg}}) {
    double worst = 0;
    for (double alpha : {0.0, 1e-6, 0.5e-2, 1.01e-2, 0.3, 2.5, 10.0, 25.0, 40.0}) {
      for (double beta = 0.0; beta < 360.0; beta += 15.0) {
        const Bend bend = Bend::FromAngles(alpha * kDeg, beta * kDeg);
        const SpinePose pose = PoseOf(bend, geometry.spine_length);
        const CableTriple lengths = CableLengths(geometry, bend);
        for (int i = 0; i < 3; ++i) {
          const double phi = geometry.first_cable_angle + i * 2 * std::numbers::pi / 3;
          const Eigen::Vector3d direction(std::cos(phi), std::sin(phi), 0.0);
          const double expected =
              (pose.position + pose.rotation * (geometry.platform_radius * direction) -
               geometry.base_radius * direction)
                  .norm();
          worst = std::max(worst, std::abs(lengths[i] - expected));
        }
      }
    }
    EXPECT_LT(worst, 1e-15);  // rounding: ten units in the last place of 0.1 m
  }
}

TEST(SpineKinematics, TiltingTowardACableShortensItAndLengthensTheOthers) {
  const SpineGeometry geometry;
  for (int i = 0; i < 3; ++i) {
    const CableTriple lengths = CableLengths(geometry, Bend::FromAngles(20 * kDeg, i * 120 * kDeg));
    for (int j = 0; j < 3; ++j) {
      if (j == i) {
        EXPECT_LT(lengths[j], 0.1 - 0.9 * 0.04 * 20 * kDeg) << i;  // about r alpha shorter
      } else {
        EXPECT_GT(lengths[j], 0.1) << i << " " << j;
      }
    }
    EXPECT_GT(MotorAnglesOf(geometry, lengths)[i], 0.0);  // winding in is a positive angle
  }
}

TEST(SpineKinematics, OrientationPlus120DegreesPermutesTheCables) {
  const SpineGeometry geometry;
  for (double beta : {0.0, 17.0, 95.0, 200.0, 333.0}) {
    const CableTriple a = CableLengths(geometry, Bend::FromAngles(25 * kDeg, beta * kDeg));
    const CableTriple b = CableLengths(geometry, Bend::FromAngles(25 * kDeg, (beta + 120) * kDeg));
    // Cable i at beta + 120 sees what cable i - 1 saw at beta.
    EXPECT_NEAR(b[0], a[2], 1e-15) << beta;
    EXPECT_NEAR(b[1], a[0], 1e-15) << beta;
    EXPECT_NEAR(b[2], a[1], 1e-15) << beta;
  }
}

TEST(SpineKinematics, WinchFormulaIsTheLabsBothWays) {
  const SpineGeometry geometry;
  // theta = (0.1 - L) 180 / (0.01 pi): 1 cm of cable is one radian of a 1 cm winch.
  const CableTriple angles = MotorAnglesOf(geometry, {0.09, 0.1, 0.11});
  EXPECT_NEAR(angles[0], 180.0 / std::numbers::pi, 1e-12);
  EXPECT_NEAR(angles[1], 0.0, 1e-12);
  EXPECT_NEAR(angles[2], -180.0 / std::numbers::pi, 1e-12);
  const CableTriple back = CableLengthsOf(geometry, angles);
  EXPECT_NEAR(back[0], 0.09, 1e-15);
  EXPECT_NEAR(back[2], 0.11, 1e-15);
}

// Inverse then forward, over the default workspace (inclination 0-40 deg, every orientation)
// and over an asymmetric geometry, within 1e-6 deg.
TEST(SpineKinematics, ForwardInvertsInverseOverTheWorkspaceWithin1e6Degrees) {
  for (const SpineGeometry& geometry : {SpineGeometry{}, SpineGeometry{.base_radius = 0.05,
                                                         .platform_radius = 0.035,
                                                         .spine_length = 0.09,
                                                         .first_cable_angle = 30 * kDeg}}) {
    double worst_inclination = 0, worst_orientation = 0;
    int most_iterations = 0;
    for (double alpha = 0.0; alpha <= 40.0; alpha += 2.5) {
      for (double beta = 0.0; beta < 360.0; beta += 15.0) {
        const CableTriple angles = MotorAnglesOf(
            geometry, CableLengths(geometry, Bend::FromAngles(alpha * kDeg, beta * kDeg)));
        const ForwardSolution solution = SolveForward(geometry, CableLengthsOf(geometry, angles));
        EXPECT_TRUE(solution.converged) << alpha << " " << beta;
        EXPECT_LT(solution.residual, 1e-12);
        worst_inclination =
            std::max(worst_inclination, std::abs(solution.bend.inclination() / kDeg - alpha));
        if (alpha > 0) {
          worst_orientation =
              std::max(worst_orientation,
                       std::abs(AngleDifference(solution.bend.orientation() / kDeg, beta)));
        }
        most_iterations = std::max(most_iterations, solution.iterations);
      }
    }
    EXPECT_LT(worst_inclination, 1e-6);
    EXPECT_LT(worst_orientation, 1e-6);
    EXPECT_LE(most_iterations, 8);  // the closed-form start is close: a few Gauss-Newton steps
  }
}

// Warm started from the previous solution along a motion at the simulated neck's 1 kHz (here
// 50 deg/s of bend, faster than the neck moves), each solve takes at most 3 iterations and
// lands where the cold start does.
TEST(SpineKinematics, ForwardFromThePreviousSolutionTakesAFewIterations) {
  const SpineGeometry geometry;
  Bend previous;
  int most_iterations = 0;
  double worst = 0;
  for (int k = 0; k <= 800; ++k) {
    const double t = k * 1e-3;
    const Bend bend = Bend::FromAngles(50 * kDeg * t, 90 * kDeg * t);
    const CableTriple lengths = CableLengths(geometry, bend);
    const ForwardSolution warm = SolveForward(geometry, lengths, previous);
    const ForwardSolution cold = SolveForward(geometry, lengths);
    EXPECT_TRUE(warm.converged) << t;
    most_iterations = std::max(most_iterations, warm.iterations);
    worst =
        std::max({worst, std::abs(warm.bend.x - cold.bend.x), std::abs(warm.bend.y - cold.bend.y)});
    previous = warm.bend;
  }
  EXPECT_LE(most_iterations, 3);
  EXPECT_LT(worst, 1e-13);
}

TEST(SpineKinematics, FollowingForwardOneIterationAStepStaysWithinTheSquareOfTheMotion) {
  // A sweep at 1 kHz leaning up to 40 deg and turning at 6 rad/s: the bend changes by up to
  // 4.2e-3 rad per step (cables at about 0.17 m/s, the motors at 160 rpm through the 10 mm
  // winch). One iteration from the last step's bend
  // stays within 2.9e-7 rad of the converged solve: 0.016 times the square of the motion.
  const SpineGeometry geometry;
  Bend followed;
  double worst = 0, largest_motion = 0;
  Bend last;
  for (int k = 0; k <= 800; ++k) {
    const double t = k * 1e-3;
    const Bend bend = Bend::FromAngles(0.7 * std::sin(4 * t), 6 * t);
    const CableTriple lengths = CableLengths(geometry, bend);
    if (k > 0) {
      followed = FollowForward(geometry, lengths, followed);
      largest_motion = std::max(largest_motion, std::hypot(bend.x - last.x, bend.y - last.y));
    } else {
      followed = SolveForward(geometry, lengths).bend;
    }
    last = bend;
    const Bend converged = SolveForward(geometry, lengths, followed).bend;
    worst = std::max(worst, std::hypot(followed.x - converged.x, followed.y - converged.y));
  }
  EXPECT_GT(largest_motion, 2e-3);
  EXPECT_LT(worst, 0.05 * largest_motion * largest_motion);
}

TEST(SpineKinematics, ForwardFitsInconsistentLengthsInTheLeastSquaresSense) {
  // All three cables 2 mm shorter than the straight neck: no bend explains it; the best fit is
  // the straight neck, with a residual of about 2 mm.
  const ForwardSolution solution = SolveForward(SpineGeometry{}, {0.098, 0.098, 0.098});
  EXPECT_LT(solution.bend.inclination(), 1e-9);
  EXPECT_NEAR(solution.residual, 0.002, 1e-4);
}

TEST(SpineKinematics, ForwardAndInverseAllocateNothing) {
  const SpineGeometry geometry;
  const plexus::testing::AllocationScope scope;
  double sum = 0;
  for (int k = 0; k < 100; ++k) {
    const CableTriple lengths = CableLengths(geometry, Bend::FromAngles(0.3, 0.1 * k));
    sum += SolveForward(geometry, lengths).bend.x;
    sum += SolveForward(geometry, lengths, Bend{}).bend.y;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace plexus::neck
