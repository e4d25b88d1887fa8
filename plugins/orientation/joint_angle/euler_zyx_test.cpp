#include "orientation/joint_angle/euler_zyx.h"

#include <gtest/gtest.h>

#include <numbers>

namespace plexus::orientation {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Quaterniond Zyx(double z, double y, double x) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(z, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(y, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(x, Eigen::Vector3d::UnitX()));
}

TEST(EulerZyx, RecoversTheAnglesInEveryQuadrant) {
  // alpha and gamma in each of the four quadrants and beta in both halves, each against the
  // rotation Eigen composes from them and against Eigen's own eulerAngles(2, 1, 0).
  for (const double z : {0.3, 1.9, -0.4, -2.6}) {
    for (const double y : {0.7, -1.2, 0.0}) {
      for (const double x : {0.2, 2.2, -1.0, -3.0}) {
        SCOPED_TRACE(testing::Message() << z << " " << y << " " << x);
        const Eigen::Quaterniond q = Zyx(z, y, x);
        const EulerZyx angles = DecomposeZyx(q);
        EXPECT_NEAR(angles.z, z, 1e-12);
        EXPECT_NEAR(angles.y, y, 1e-12);
        EXPECT_NEAR(angles.x, x, 1e-12);
        // Eigen's ranges differ (its first angle in [0, pi]), the rotation they give does not.
        const Eigen::Vector3d eigen = q.toRotationMatrix().eulerAngles(2, 1, 0);
        EXPECT_TRUE(Zyx(angles.z, angles.y, angles.x)
                        .toRotationMatrix()
                        .isApprox(Zyx(eigen[0], eigen[1], eigen[2]).toRotationMatrix(), 1e-12));
      }
    }
  }
}

TEST(EulerZyx, ASwivelAndABendAreTheirOwnAngles) {
  // A finger swivelled 0.3 rad and bent 1.2 rad: no roll, and neither angle leaks into the other.
  const EulerZyx angles = DecomposeZyx(Zyx(0.3, 1.2, 0.0));
  EXPECT_NEAR(angles.z, 0.3, 1e-12);
  EXPECT_NEAR(angles.y, 1.2, 1e-12);
  EXPECT_NEAR(angles.x, 0.0, 1e-12);
}

TEST(EulerZyx, TheSignOfTheQuaternionAndItsNormDoNotMatter) {
  const Eigen::Quaterniond q = Zyx(-2.0, 0.5, 1.0);
  const Eigen::Quaterniond scaled(-3.0 * q.w(), -3.0 * q.x(), -3.0 * q.y(), -3.0 * q.z());
  const EulerZyx angles = DecomposeZyx(scaled);
  EXPECT_NEAR(angles.z, -2.0, 1e-12);
  EXPECT_NEAR(angles.y, 0.5, 1e-12);
  EXPECT_NEAR(angles.x, 1.0, 1e-12);
}

TEST(EulerZyx, AtGimbalLockTheTurnIsAllInZ) {
  for (const double y : {kPi / 2, -kPi / 2}) {
    const EulerZyx angles = DecomposeZyx(Zyx(0.8, y, 0.0));
    EXPECT_NEAR(angles.y, y, 1e-7);
    EXPECT_EQ(angles.x, 0.0);
    EXPECT_TRUE(Zyx(angles.z, angles.y, angles.x)
                    .toRotationMatrix()
                    .isApprox(Zyx(0.8, y, 0.0).toRotationMatrix(), 1e-7));
  }
}

TEST(EulerZyx, AHalfTurnIsPiNotMinusPi) {
  EXPECT_EQ(DecomposeZyx(Zyx(kPi, 0.0, 0.0)).z, DecomposeZyx(Zyx(kPi, 0.0, 0.0)).z);
  EXPECT_GT(DecomposeZyx(Zyx(kPi, 0.0, 0.0)).z, 0.0);
  EXPECT_GT(DecomposeZyx(Zyx(0.0, 0.0, kPi)).x, 0.0);
}

}  // namespace
}  // namespace plexus::orientation
