#include "neck/kinematics/spine_kinematics.h"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

namespace plexus::neck {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// sin(a)/a and (1 - cos(a))/a^2, by their series near 0 where the quotients lose digits.
struct ArcFactors {
  double sinc;
  double versine;
};
ArcFactors ArcFactorsOf(double angle) {
  const double a2 = angle * angle;
  if (angle < 1e-4) return {1.0 - a2 / 6.0 + a2 * a2 / 120.0, 0.5 - a2 / 24.0 + a2 * a2 / 720.0};
  return {std::sin(angle) / angle, (1.0 - std::cos(angle)) / a2};
}

double CableAngle(const SpineGeometry& geometry, int i) {
  return geometry.first_cable_angle + i * kTwoPi / 3.0;
}

}  // namespace

double Bend::inclination() const { return std::hypot(x, y); }

double Bend::orientation() const {
  if (x == 0.0 && y == 0.0) return 0.0;
  const double angle = std::atan2(y, x);
  return angle < 0.0 ? angle + kTwoPi : angle;
}

Bend Bend::FromAngles(double inclination, double orientation) {
  return {inclination * std::cos(orientation), inclination * std::sin(orientation)};
}

SpinePose PoseOf(Bend bend, double length) {
  // Rz(b) Ry(a) Rz(-b) is the rotation by a about (-sin b, cos b, 0): rotation vector (-y, x, 0).
  const ArcFactors f = ArcFactorsOf(bend.inclination());
  Eigen::Matrix3d w;
  w << 0.0, 0.0, bend.x, 0.0, 0.0, bend.y, -bend.x, -bend.y, 0.0;
  SpinePose pose;
  pose.rotation = Eigen::Matrix3d::Identity() + f.sinc * w + f.versine * w * w;
  // The arc's end: (L (1 - cos a) / a) (cos b, sin b) across, L sin(a) / a up.
  pose.position = length * Eigen::Vector3d(f.versine * bend.x, f.versine * bend.y, f.sinc);
  return pose;
}

CableTriple CableLengths(const SpineGeometry& geometry, Bend bend) {
  const SpinePose pose = PoseOf(bend, geometry.spine_length);
  CableTriple lengths;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d direction(std::cos(CableAngle(geometry, i)),
                                    std::sin(CableAngle(geometry, i)), 0.0);
    lengths[i] = (pose.position + pose.rotation * (geometry.platform_radius * direction) -
                  geometry.base_radius * direction)
                     .norm();
  }
  return lengths;
}

CableTriple MotorAnglesOf(const SpineGeometry& geometry, const CableTriple& lengths) {
  const double degrees_per_metre = 180.0 / (std::numbers::pi * geometry.winch_radius);
  CableTriple angles;
  for (int i = 0; i < 3; ++i) angles[i] = (geometry.rest_length - lengths[i]) * degrees_per_metre;
  return angles;
}

CableTriple CableLengthsOf(const SpineGeometry& geometry, const CableTriple& motor_angles) {
  const double metres_per_degree = std::numbers::pi * geometry.winch_radius / 180.0;
  CableTriple lengths;
  for (int i = 0; i < 3; ++i)
    lengths[i] = geometry.rest_length - motor_angles[i] * metres_per_degree;
  return lengths;
}

ForwardSolution SolveForward(const SpineGeometry& geometry, const CableTriple& lengths) {
  // Start: for a small bend a cable at angle phi_i and mean radius r shortens by
  // r alpha cos(beta - phi_i), so sum_i L_i (cos phi_i, sin phi_i) = -(3 r / 2) q.
  const double radius = 0.5 * (geometry.base_radius + geometry.platform_radius);
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  for (int i = 0; i < 3; ++i) {
    q -= lengths[i] *
         Eigen::Vector2d(std::cos(CableAngle(geometry, i)), std::sin(CableAngle(geometry, i)));
  }
  q *= 2.0 / (3.0 * radius);

  const auto residuals = [&](const Eigen::Vector2d& at) {
    const CableTriple model = CableLengths(geometry, {at.x(), at.y()});
    return Eigen::Vector3d(model[0] - lengths[0], model[1] - lengths[1], model[2] - lengths[2]);
  };
  ForwardSolution solution;
  constexpr double kDifference = 1e-7;  // rad; central differences, error ~1e-14 relative
  constexpr double kConverged = 1e-13;  // rad
  for (int k = 0; k < kMaxForwardIterations; ++k) {
    Eigen::Matrix<double, 3, 2> jacobian;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d step = Eigen::Vector2d::Zero();
      step[j] = kDifference;
      jacobian.col(j) = (residuals(q + step) - residuals(q - step)) / (2.0 * kDifference);
    }
    const Eigen::Vector2d delta =
        (jacobian.transpose() * jacobian).ldlt().solve(-jacobian.transpose() * residuals(q));
    q += delta;
    solution.iterations = k + 1;
    if (!delta.allFinite()) break;
    if (delta.norm() < kConverged) {
      solution.converged = true;
      break;
    }
  }
  solution.bend = {q.x(), q.y()};
  solution.residual = std::sqrt(residuals(q).squaredNorm() / 3.0);
  return solution;
}

}  // namespace plexus::neck
