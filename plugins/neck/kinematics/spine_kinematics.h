// File: neck/kinematics/spine_kinematics.h
//
// The soft neck's kinematics (soft-neck paper, sec. 3, eq. 1): three cables from base anchors A_i
// to platform anchors B_i, L_i = |P + R B_i - A_i|, around a spring spine bent into a circular
// arc (constant curvature) of arc length `spine_length`, the platform turned by the Euler ZYZ
// rotation Rz(beta) Ry(alpha) Rz(-beta) (a bend without twist). Cable lengths map to the winches'
// output-shaft angles through theta = (rest_length - L) 180 / (pi winch_radius).
//
// The bend is handled as the vector q = alpha (cos beta, sin beta), smooth through zero tilt
// where beta is undefined: inclination alpha = |q|, orientation beta = atan2(q_y, q_x),
// counter-clockwise seen from above from the base x axis (cable 1's direction).
// README.md has the equations, the choices and the workspace. Allocates nothing.
#pragma once

#include <Eigen/Core>
#include <array>

namespace plexus::neck {

using CableTriple = std::array<double, 3>;

struct SpineGeometry {
  double base_radius = 0.04;       // m, radius of the base anchors A_i
  double platform_radius = 0.04;   // m, radius of the platform anchors B_i
  double spine_length = 0.1;       // m, arc length of the spine's centre line
  double rest_length = 0.1;        // m, cable length at motor angle 0
  double winch_radius = 0.01;      // m
  double first_cable_angle = 0.0;  // rad, cable 1 from the base x axis; 2 and 3 at +120, +240
};

// A bend vector q = alpha (cos beta, sin beta), rad.
struct Bend {
  double x = 0.0;
  double y = 0.0;
  double inclination() const;  // rad, >= 0
  double orientation() const;  // rad, [0, 2 pi); 0 at zero tilt
  static Bend FromAngles(double inclination, double orientation);
};

struct SpinePose {
  Eigen::Vector3d position;  // of the platform centre o in the base frame, m
  Eigen::Matrix3d rotation;  // platform to base
};

// The platform's pose for a spine of arc length `length` bent by `bend`.
SpinePose PoseOf(Bend bend, double length);

// Eq. 1.
CableTriple CableLengths(const SpineGeometry& geometry, Bend bend);
// The winch formula, both ways (deg at the output shaft; positive winds the cable in).
CableTriple MotorAnglesOf(const SpineGeometry& geometry, const CableTriple& lengths);
CableTriple CableLengthsOf(const SpineGeometry& geometry, const CableTriple& motor_angles);

struct ForwardSolution {
  Bend bend;
  double residual = 0.0;  // m, root mean square of the three length residuals
  int iterations = 0;
  bool converged = false;
};

// The bend whose cable lengths fit `lengths` best (least squares: three lengths, two unknowns),
// by Gauss-Newton (eq. 1's analytic Jacobian) from the closed form of the arc's small-angle
// approximation. At most kMaxForwardIterations iterations.
inline constexpr int kMaxForwardIterations = 20;
ForwardSolution SolveForward(const SpineGeometry& geometry, const CableTriple& lengths);
// The same from `start`: the previous solution, when the lengths moved little since, is a start
// one or two iterations from the fit.
ForwardSolution SolveForward(const SpineGeometry& geometry, const CableTriple& lengths, Bend start);
// One Gauss-Newton iteration from `previous`, the bend of the lengths a step ago: for a plant
// that follows the lengths every step. Its error is about the square of the bend's change per
// step, times 0.016 (spine_kinematics_test.cpp: 2.9e-7 rad for 4.2e-3 rad per step), and
// shrinks the same way at every following step; a third of the converged solve's cost.
Bend FollowForward(const SpineGeometry& geometry, const CableTriple& lengths, Bend previous);

}  // namespace plexus::neck
