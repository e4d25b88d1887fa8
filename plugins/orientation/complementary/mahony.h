// File: orientation/complementary/mahony.h
//
// Mahony's explicit complementary filter (R. Mahony, T. Hamel, J.-M. Pflimlin, "Nonlinear
// complementary filters on the special orthogonal group", IEEE TAC 53(5), 2008, eqs. 32-33, in
// quaternion form): the correction w_mes = sum of v_i x v_hat_i over the measured (v_i) and
// predicted (v_hat_i) directions of gravity (6D) and of the magnetic field (9D) drives the
// gyroscope's rate through a proportional gain kp and an integral gain ki, whose integral is
// the negated estimate of the gyroscope's bias. The field's earth direction is taken from the
// measurement as in Madgwick's compensation, b = [sqrt(hx^2 + hy^2), 0, hz]. One Euler step and
// normalisation per sample. Derived in North-West-Up, reported in East-North-Up.
//
// MahonyVariant::kSparkFun* reproduce SparkFun's MPU-9250 library (MahonyQuaternionUpdate), the
// soft-neck paper's filter, for comparison with the paper's results; README.md ("Madgwick and
// Mahony") says what differs.
#pragma once

#include <Eigen/Geometry>

#include "orientation/estimation/estimator.h"

namespace plexus::orientation {

enum class MahonyVariant {
  // The Euler step of dq/dt = 1/2 q (0, w) as published.
  kStandard,
  // SparkFun's step: the scalar part first, then the vector part with the new scalar.
  kSparkFun,
  // The soft-neck lab's sketch: kSparkFun with the gyroscope read as zero, so the filter only
  // pulls towards the accelerometer's and magnetometer's pose, at rate kp.
  kSparkFunZeroGyro,
};

// SparkFun's library gains (compile-time macros there): Kp = 2 * 5, Ki = 0.
inline constexpr double kSparkFunKp = 10.0;
inline constexpr double kSparkFunKi = 0.0;

struct MahonyOptions {
  // Proportional gain, rad/s per unit of direction error. BROAD's best common value: 0.74.
  double kp = 0.74;
  // Integral gain, rad/s^2 per unit of direction error; 0 turns the bias estimate off (and
  // clears it). BROAD's best common value: 0.0012.
  double ki = 0.0012;
  // 9D: the magnetometer corrects the heading. 6D: the heading comes from the gyroscope alone.
  bool use_magnetometer = true;
  MahonyVariant variant = MahonyVariant::kStandard;
};

class MahonyFilter final : public OrientationEstimator {
 public:
  explicit MahonyFilter(const MahonyOptions& options = {});

  // Also clears the bias estimate.
  void Initialize(const ImuSample& sample) override;
  // A sample without a finite gyroscope leaves the estimate as it is (kSparkFunZeroGyro never
  // reads it); without a usable
  // accelerometer (zero or not finite) the gyroscope alone, less the bias estimate, advances it;
  // without a usable magnetometer (or has_mag false) gravity alone corrects it.
  void Update(const ImuSample& sample, double dt_s) override;
  Eigen::Quaterniond Orientation() const override;

  // The gyroscope bias the integral term has learnt, rad/s in the sensor frame (-ki * integral
  // of w_mes).
  Eigen::Vector3d GyroscopeBias() const { return -integral_rad_s_; }
  const MahonyOptions& options() const { return options_; }

 private:
  MahonyOptions options_;
  Eigen::Quaterniond sensor_to_nwu_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d integral_rad_s_ = Eigen::Vector3d::Zero();  // ki * integral of w_mes
};

}  // namespace plexus::orientation
