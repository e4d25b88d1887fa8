#include "neck/kinematics/spine_kinematics.h"

#include <Eigen/Dense>
#include <array>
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

// v(a) = (1 - cos a) / a^2 and its slope over the angle, v'(a) / a, from the half angle t = a/2:
// v = sinc(t)^2 / 2 has no cancellation, v'(a) / a = sinc(t) (t cos t - sin t) / (4 t^3) (its
// series -1/12 + t^2 / 120 near 0, where the difference loses digits).
struct Versine {
  double value;
  double slope;
};
Versine VersineOf(double angle) {
  const double t = 0.5 * angle, t2 = t * t;
  if (t < 5e-3) {
    const double sinc = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    return {0.5 * sinc * sinc, sinc * (-1.0 / 12.0 + t2 / 120.0)};
  }
  const double sin_t = std::sin(t), cos_t = std::cos(t);
  const double sinc = sin_t / t;
  return {0.5 * sinc * sinc, sinc * (t * cos_t - sin_t) / (4.0 * t2 * t)};
}

// Eq. 1 on the arc in closed form. With e_i the cable's direction, d_i = q . e_i, the platform
// radius r_p, delta = r_p - r_b and m_i = L - r_p d_i, the vector P + R B_i - A_i of PoseOf is
// (v m_i q + delta e_i, m_i sin(a) / a), and since (v a)^2 + (sin(a) / a)^2 = 2 v:
//   L_i^2 = 2 v m_i (m_i + delta d_i) + delta^2
// (for equal radii the chord 2 m_i sin(a/2) / a of an arc of radius m_i / a). One sine and cosine
// for all three cables and, analytically, their Jacobian.
class Cables {
 public:
  explicit Cables(const SpineGeometry& geometry)
      : length_(geometry.spine_length),
        platform_radius_(geometry.platform_radius),
        delta_(geometry.platform_radius - geometry.base_radius) {
    // Cable 1's direction, then turned by 120 and 240 deg: one sine and cosine (a solve at 1 kHz
    // builds this every time).
    directions_[0] = {std::cos(geometry.first_cable_angle), std::sin(geometry.first_cable_angle)};
    const double c = -0.5, s = std::sqrt(3.0) / 2.0;  // cos and sin of 120 deg
    for (int i = 1; i < 3; ++i) {
      const Eigen::Vector2d& e = directions_[i - 1];
      directions_[i] = {c * e.x() - s * e.y(), s * e.x() + c * e.y()};
    }
  }

  const Eigen::Vector2d& direction(int i) const { return directions_[i]; }

  // The lengths at bend q and, unless null, their derivatives by q.
  Eigen::Vector3d LengthsAt(const Eigen::Vector2d& q,
                            Eigen::Matrix<double, 3, 2>* jacobian = nullptr) const {
    const Versine v = VersineOf(q.norm());
    Eigen::Vector3d lengths;
    for (int i = 0; i < 3; ++i) {
      const double d = q.dot(directions_[i]);
      const double m = length_ - platform_radius_ * d;
      const double moment = m * (m + delta_ * d);
      lengths[i] = std::sqrt(2.0 * v.value * moment + delta_ * delta_);
      if (jacobian != nullptr) {
        // d(L^2)/dq / (2 L): v' q / a from the angle, v d(moment)/dd e_i from the projection.
        const double along = delta_ * m - platform_radius_ * (2.0 * m + delta_ * d);
        jacobian->row(i) =
            ((v.slope * moment) * q + (v.value * along) * directions_[i]).transpose() / lengths[i];
      }
    }
    return lengths;
  }

 private:
  std::array<Eigen::Vector2d, 3> directions_;
  double length_;
  double platform_radius_;
  double delta_;
};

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
  const Eigen::Vector3d lengths = Cables(geometry).LengthsAt({bend.x, bend.y});
  return {lengths[0], lengths[1], lengths[2]};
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
  const Cables cables(geometry);
  const double radius = 0.5 * (geometry.base_radius + geometry.platform_radius);
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  for (int i = 0; i < 3; ++i) q -= lengths[i] * cables.direction(i);
  q *= 2.0 / (3.0 * radius);
  return SolveForward(geometry, lengths, {q.x(), q.y()});
}

namespace {

// Gauss-Newton on the three lengths from `start`, at most `max_iterations` steps. The residual
// of a solve that did not converge costs one more evaluation of the lengths: only if asked.
ForwardSolution GaussNewton(const SpineGeometry& geometry, const CableTriple& lengths, Bend start,
                            int max_iterations, bool with_residual) {
  const Cables cables(geometry);
  const Eigen::Vector3d measured(lengths[0], lengths[1], lengths[2]);
  Eigen::Vector2d q(start.x, start.y);
  ForwardSolution solution;
  constexpr double kConverged = 1e-13;  // rad
  for (int k = 0; k < max_iterations; ++k) {
    Eigen::Matrix<double, 3, 2> jacobian;
    const Eigen::Vector3d residuals = cables.LengthsAt(q, &jacobian) - measured;
    // The 2x2 normal equations by Cramer's rule; a singular Jacobian gives a non-finite step.
    const Eigen::Matrix2d normal = jacobian.transpose() * jacobian;
    const Eigen::Vector2d gradient = -jacobian.transpose() * residuals;
    const double determinant = normal(0, 0) * normal(1, 1) - normal(0, 1) * normal(1, 0);
    const Eigen::Vector2d delta(
        (normal(1, 1) * gradient[0] - normal(0, 1) * gradient[1]) / determinant,
        (normal(0, 0) * gradient[1] - normal(1, 0) * gradient[0]) / determinant);
    q += delta;
    solution.iterations = k + 1;
    if (!delta.allFinite()) break;
    if (delta.norm() < kConverged) {
      solution.converged = true;
      solution.bend = {q.x(), q.y()};
      // At the new q to first order, exact for a step this small.
      solution.residual = std::sqrt((residuals + jacobian * delta).squaredNorm() / 3.0);
      return solution;
    }
  }
  solution.bend = {q.x(), q.y()};
  if (with_residual) {
    solution.residual = std::sqrt((cables.LengthsAt(q) - measured).squaredNorm() / 3.0);
  }
  return solution;
}

}  // namespace

ForwardSolution SolveForward(const SpineGeometry& geometry, const CableTriple& lengths,
                             Bend start) {
  return GaussNewton(geometry, lengths, start, kMaxForwardIterations, true);
}

Bend FollowForward(const SpineGeometry& geometry, const CableTriple& lengths, Bend previous) {
  return GaussNewton(geometry, lengths, previous, 1, false).bend;
}

}  // namespace plexus::neck
