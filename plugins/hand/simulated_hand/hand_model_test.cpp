#include "hand/simulated_hand/hand_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace plexus::hand {
namespace {

constexpr std::size_t kMiddleUpper = 7;
constexpr std::size_t kIndexLower = 4;
const DofArray kNoTorque{};

DofArray Uniform(double value) {
  DofArray a;
  a.fill(value);
  return a;
}

void Settle(HandModel& hand, const DofArray& setpoints, double seconds) {
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k)
    hand.Advance(setpoints, kNoTorque, 1e-3);
}

// Without hysteresis the equilibrium is exactly a p + tau_g(th) = k(p) (th - th0).
TEST(HandModel, SteadyStateIsTheBellowsEquationWithGravity) {
  HandParameters parameters;
  for (DofParameters& dof : parameters.dofs) dof.hysteresis_torque = 0.0;
  HandModel hand(parameters);
  Settle(hand, Uniform(6e4), 3.0);
  const DofArray gravity = hand.GravityTorques();
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const DofParameters& d = parameters.dofs[dof];
    const double p = hand.pressures()[dof];
    EXPECT_NEAR(p, 6e4, 1e-6);
    const double expected =
        d.rest_angle + (d.gain * p + gravity[dof]) / (d.stiffness + d.stiffening * p);
    EXPECT_NEAR(hand.angles()[dof], expected, 1e-6) << kDofs[dof].name;
    EXPECT_NEAR(hand.rates()[dof], 0.0, 1e-6);
  }
}

// The play element shifts the equilibrium by at most its slip torque over k(p).
TEST(HandModel, HysteresisSeparatesTheUpAndDownSweepsWithinItsBound) {
  HandParameters parameters;
  HandModel hand(parameters);
  const DofParameters& d = parameters.dofs[kMiddleUpper];
  Settle(hand, Uniform(5e4), 3.0);
  const double up = hand.angles()[kMiddleUpper];
  Settle(hand, Uniform(1.5e5), 3.0);
  Settle(hand, Uniform(5e4), 3.0);
  const double down = hand.angles()[kMiddleUpper];
  const double k = d.stiffness + d.stiffening * 5e4;
  EXPECT_GT(down - up, 0.5 * d.hysteresis_torque / k);
  EXPECT_LT(down - up, 2.0 * d.hysteresis_torque / k * 1.01);
}

// Two bar would bend the upper phalanx to 2.1 rad; the flexion stop holds it near 1.75.
TEST(HandModel, FlexionStopHoldsTheAngle) {
  HandModel hand;
  Settle(hand, Uniform(2e5), 3.0);
  const DofParameters d = DefaultDofParameters()[kMiddleUpper];
  EXPECT_GT(hand.angles()[kMiddleUpper], d.max_angle);
  EXPECT_LT(hand.angles()[kMiddleUpper], d.max_angle + 0.05);
}

// Palm down the unpressurised fingers sag into flexion; upright, with gravity along the finger,
// hardly at all.
TEST(HandModel, GravitySagDependsOnThePlacement) {
  HandModel down({.placement = Placement::kPalmDown});
  HandModel upright({.placement = Placement::kUpright});
  Settle(down, Uniform(0.0), 2.0);
  Settle(upright, Uniform(0.0), 2.0);
  EXPECT_GT(down.angles()[kIndexLower], 0.1);
  EXPECT_LT(down.angles()[kIndexLower], 0.4);
  EXPECT_NEAR(upright.angles()[kIndexLower], 0.0, 0.01);
  // On its edge, gravity pulls the index sideways, away from the thumb: a negative swivel.
  HandModel edge({.placement = Placement::kOnEdge});
  Settle(edge, Uniform(0.0), 2.0);
  EXPECT_LT(edge.angles()[3], -0.005);
  EXPECT_NEAR(edge.angles()[kIndexLower], 0.0, 0.01);
}

// The layout's parent and child sensors see each bend as a rotation about the parent's y by the
// joint's angle (the boards mounted as the README says: the palm's turned 90 deg about z).
TEST(HandModel, ParentAndChildSensorsDifferByTheJointRotation) {
  HandModel hand({.placement = Placement::kOnEdge});
  DofArray setpoints;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) setpoints[dof] = 2e4 + 1e4 * dof;
  Settle(hand, setpoints, 3.0);
  const Eigen::Matrix3d palm_board =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  int checked = 0;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const Dof& layout = kDofs[dof];
    if (!layout.parent_sensor || layout.axis != JointAxis::kY || dof == kIndexLower) continue;
    Eigen::Matrix3d parent = hand.Sensor(*layout.parent_sensor).orientation;
    if (*layout.parent_sensor == 0) parent = parent * palm_board.transpose();
    const Eigen::Matrix3d relative =
        parent.transpose() * hand.Sensor(*layout.child_sensor).orientation;
    const Eigen::Matrix3d expected =
        Eigen::AngleAxisd(hand.angles()[dof], Eigen::Vector3d::UnitY()).toRotationMatrix();
    EXPECT_LT((relative - expected).norm(), 1e-12) << layout.name;
    ++checked;
  }
  EXPECT_EQ(checked, 8);
  // The index: swivel about the palm's z, then the bend about the turned y.
  const Eigen::Matrix3d relative =
      (hand.Sensor(0).orientation * palm_board.transpose()).transpose() *
      hand.Sensor(3).orientation;
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(hand.angles()[3], Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(hand.angles()[kIndexLower], Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((relative - expected).norm(), 1e-12);
}

// The chain's rotations are Eigen's AngleAxis products bit for bit (the model builds them from the
// joint's sine and cosine directly): the thumb's base (palm, its 60 deg mounting, the swivel about
// z), the index's lower phalanx (swivel about z, bend about y), the middle's upper (two bends).
TEST(HandModel, SensorOrientationsAreTheAngleAxisChainExactly) {
  HandModel hand({.placement = Placement::kUpright});
  DofArray setpoints;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) setpoints[dof] = 3e4 + 7e3 * dof;
  Settle(hand, setpoints, 0.2);
  const auto rotation = [&](std::size_t dof, const Eigen::Vector3d& axis) {
    return Eigen::AngleAxisd(hand.angles()[dof], axis).toRotationMatrix();
  };
  const Eigen::Matrix3d palm = PalmOrientation(Placement::kUpright);
  const Eigen::Matrix3d thumb_mounting =
      Eigen::AngleAxisd(60.0 * (M_PI / 180.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d thumb_base = palm * thumb_mounting * rotation(0, Eigen::Vector3d::UnitZ());
  const Eigen::Matrix3d index_lower = palm * rotation(3, Eigen::Vector3d::UnitZ()) *
                                      rotation(kIndexLower, Eigen::Vector3d::UnitY());
  const Eigen::Matrix3d middle_upper = palm * rotation(6, Eigen::Vector3d::UnitY()) *
                                       rotation(kMiddleUpper, Eigen::Vector3d::UnitY());
  EXPECT_GT(std::abs(hand.angles()[0]), 0.05);
  EXPECT_GT(hand.angles()[kIndexLower], 0.1);
  EXPECT_TRUE(hand.Sensor(1).orientation == thumb_base) << hand.Sensor(1).orientation;
  EXPECT_TRUE(hand.Sensor(3).orientation == index_lower) << hand.Sensor(3).orientation;
  EXPECT_TRUE(hand.Sensor(6).orientation == middle_upper) << hand.Sensor(6).orientation;
}

// At rest every sensor measures R^{sn} (0, 0, g) and no rotation.
TEST(HandModel, StaticSpecificForceIsGravityInTheSensorFrame) {
  for (Placement placement : {Placement::kPalmDown, Placement::kUpright, Placement::kOnEdge}) {
    HandModel hand({.placement = placement});
    Settle(hand, Uniform(8e4), 4.0);
    for (std::size_t id = 0; id < kSensorCount; ++id) {
      const SensorMotion motion = hand.Sensor(id);
      const Eigen::Vector3d expected =
          motion.orientation.transpose() * Eigen::Vector3d(0, 0, kGravity);
      EXPECT_LT((motion.specific_force - expected).norm(), 1e-4) << kSensorNames[id];
      EXPECT_LT(motion.angular_velocity.norm(), 1e-4) << kSensorNames[id];
    }
  }
  // The palm's own sensor (board turned 90 deg about z): z up when the palm lies flat.
  HandModel flat({.placement = Placement::kPalmDown});
  EXPECT_LT((flat.Sensor(0).specific_force - Eigen::Vector3d(0, 0, kGravity)).norm(), 1e-9);
  // Upright the palm's x points up; the board's x is the palm's y, its y the palm's -x.
  HandModel upright({.placement = Placement::kUpright});
  EXPECT_LT((upright.Sensor(0).specific_force - Eigen::Vector3d(0, -kGravity, 0)).norm(), 1e-9);
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) {
  return {0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1))};
}

// The chain's angular velocity and specific force against central differences of the sensors'
// orientations and positions along a fast motion (every DOF driven by a different sine).
TEST(HandModel, MotionMatchesFiniteDifferencesOfThePose) {
  HandParameters parameters;
  parameters.max_substep = 1e-5;
  HandModel hand(parameters);
  constexpr double h = 1e-5;
  const auto setpoints = [](double t) {
    DofArray p;
    for (std::size_t dof = 0; dof < kDofCount; ++dof) {
      p[dof] = 8e4 + 6e4 * std::sin(2.0 * M_PI * (2.0 + 0.3 * dof) * t + dof);
    }
    return p;
  };
  double t = 0;
  for (; t < 0.3; t += h) hand.Advance(setpoints(t), kNoTorque, h);
  std::array<SensorMotion, 3> motion[kSensorCount];
  for (int k = 0; k < 3; ++k) {
    for (std::size_t id = 0; id < kSensorCount; ++id) motion[id][k] = hand.Sensor(id);
    hand.Advance(setpoints(t), kNoTorque, h);
    t += h;
  }
  double largest_rate = 0, largest_force = 0;
  for (std::size_t id = 1; id < kSensorCount; ++id) {
    const auto& m = motion[id];
    const Eigen::Vector3d rate =
        Vee(m[1].orientation.transpose() * (m[2].orientation - m[0].orientation) / (2 * h));
    const Eigen::Vector3d accel = (m[2].position - 2 * m[1].position + m[0].position) / (h * h);
    const Eigen::Vector3d force =
        m[1].orientation.transpose() * (accel + Eigen::Vector3d(0, 0, kGravity));
    largest_rate = std::max(largest_rate, m[1].angular_velocity.norm());
    largest_force = std::max(largest_force, (m[1].specific_force).norm());
    EXPECT_LT((rate - m[1].angular_velocity).norm(), 1e-3 * (1 + m[1].angular_velocity.norm()))
        << kSensorNames[id];
    EXPECT_LT(
        (force - m[1].specific_force).norm(),
        2e-2 *
            (1 + (force - m[1].orientation.transpose() * Eigen::Vector3d(0, 0, kGravity)).norm()))
        << kSensorNames[id];
  }
  // The motion is fast enough for the test to mean something.
  EXPECT_GT(largest_rate, 1.0);
}

TEST(HandModel, SameInputsGiveTheSameStates) {
  HandModel a, b;
  DofArray torque{};
  torque[kMiddleUpper] = -0.01;
  for (int k = 0; k < 500; ++k) {
    a.Advance(Uniform(1e5), torque, 1e-3);
    b.Advance(Uniform(1e5), torque, 1e-3);
  }
  EXPECT_EQ(a.angles(), b.angles());
  EXPECT_EQ(a.rates(), b.rates());
}

// An external torque against flexion holds the finger back by about torque / k(p).
TEST(HandModel, ExternalTorqueOpposesTheBend) {
  HandModel free, blocked;
  DofArray torque{};
  torque[kMiddleUpper] = -0.01;
  for (int k = 0; k < 3000; ++k) {
    free.Advance(Uniform(1e5), kNoTorque, 1e-3);
    blocked.Advance(Uniform(1e5), torque, 1e-3);
  }
  const DofParameters d = DefaultDofParameters()[kMiddleUpper];
  const double k = d.stiffness + d.stiffening * 1e5;
  EXPECT_NEAR(free.angles()[kMiddleUpper] - blocked.angles()[kMiddleUpper], 0.01 / k,
              0.3 * 0.01 / k);
}

}  // namespace
}  // namespace plexus::hand
