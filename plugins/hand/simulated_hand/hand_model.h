// File: hand/simulated_hand/hand_model.h
//
// The simulated hand's physics, free of Plexus types: twelve bellows DOF (layout/hand_layout.h),
// each J th'' + d th' + k(p) (th - th0) = a p + tau_g(th, placement) + tau_stop + tau_hyst +
// tau_ext with k(p) = k0 + k1 p, driven by the chamber pressures of twelve PressureLoops; and the
// kinematic chain from the palm to each sensor: its orientation, angular velocity and specific
// force (centripetal and tangential terms included). README.md has the model, the geometry and
// every default with its reason. Deterministic; Advance() and Sensor() allocate nothing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "hand/layout/hand_layout.h"
#include "hand/simulated_hand/pressure_loop.h"

namespace plexus::hand {

inline constexpr double kGravity = 9.80665;  // m/s^2, standard gravity

// The paper's three placements of the hand (its Fig. 2), as the palm's orientation in the
// East-North-Up frame (README.md, "Placements"): gravity along palm -z, -x and -y.
enum class Placement { kPalmDown, kUpright, kOnEdge };
Eigen::Matrix3d PalmOrientation(Placement placement);

struct DofParameters {
  double stiffness = 0.02;          // k0, N m/rad
  double stiffening = 2e-7;         // k1, N m/(rad Pa)
  double gain = 6.3e-7;             // a, N m/Pa
  double rest_angle = 0.0;          // th0, rad
  double damping_ratio = 0.5;       // zeta at p = 0: d = 2 zeta sqrt(k0 J)
  double min_angle = -0.2;          // rad, extension stop
  double max_angle = 1.75;          // rad, flexion stop
  double hysteresis_torque = 5e-4;  // N m, the play element's slip torque
};

// Defaults per DOF: swivels, lower phalanges (carrying the upper), upper phalanges.
std::array<DofParameters, kDofCount> DefaultDofParameters();

struct HandParameters {
  std::array<DofParameters, kDofCount> dofs = DefaultDofParameters();
  double segment_mass = 0.015;  // kg, each phalanx
  double stop_stiffness = 2.0;  // N m/rad, the hard stops' spring
  double stop_damping = 5e-3;   // N m s/rad, their damper, acting only in contact
  double max_substep = 5e-4;    // s, the longest integration step
  PressureLoopParameters pressure;
  Placement placement = Placement::kPalmDown;
};

// A sensor's true motion, from the state of the hand.
struct SensorMotion {
  Eigen::Matrix3d orientation;       // R^{ns}: sensor axes to East-North-Up
  Eigen::Vector3d position;          // m, East-North-Up from the palm's origin
  Eigen::Vector3d angular_velocity;  // rad/s, sensor frame
  Eigen::Vector3d specific_force;    // m/s^2, sensor frame: R^{sn} (a - g), +g up at rest
};

using DofArray = std::array<double, kDofCount>;

class HandModel {
 public:
  explicit HandModel(const HandParameters& parameters = {});

  // At rest: zero pressures, every angle at its rest angle, hysteresis relaxed there.
  void Reset();
  // Integrates `seconds` (semi-implicit Euler, equal substeps of at most max_substep) with the
  // setpoints (Pa gauge) and external torques (N m about each DOF's axis) held.
  void Advance(const DofArray& setpoints_pa, const DofArray& external_torque, double seconds);
  // With the angular accelerations of the last substep.
  SensorMotion Sensor(std::size_t sensor_id) const;

  const DofArray& angles() const { return angle_; }
  const DofArray& rates() const { return rate_; }
  const DofArray& accelerations() const { return acceleration_; }
  DofArray pressures() const;
  double inertia(std::size_t dof) const { return inertia_[dof]; }
  // Gravity's torque about each DOF's axis at the current angles, N m.
  DofArray GravityTorques() const;

 private:
  struct Frame {
    Eigen::Matrix3d rotation;  // frame to East-North-Up
    Eigen::Vector3d origin;    // m
    Eigen::Vector3d axis;      // the joint's axis, East-North-Up
  };
  using Frames = std::array<Frame, kDofCount>;
  void ComputeFrames(const DofArray& angles, Frames& frames) const;
  DofArray GravityTorques(const Frames& frames) const;

  HandParameters parameters_;
  Eigen::Matrix3d palm_;
  DofArray inertia_{};  // kg m^2, of everything distal of the DOF about its axis, at rest
  DofArray damping_{};  // N m s/rad
  std::array<PressureLoop, kDofCount> loops_;
  DofArray angle_{}, rate_{}, acceleration_{}, anchor_{};
  Frames frames_;  // of the current angles, kept for GravityTorques and the sensors
};

}  // namespace plexus::hand
