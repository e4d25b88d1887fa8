#include "orientation/complementary/mahony.h"

#include <cmath>

#include "orientation/complementary/initial_orientation.h"
#include "orientation/complementary/quaternion_integration.h"
#include "orientation/estimation/rotation.h"

namespace plexus::orientation {

namespace {

// SparkFun's MahonyQuaternionUpdate overwrites the scalar part before it steps the vector part,
// which then uses the new scalar: the vector part's rate gains 1/2 (w' - w) rate, an O(dt^2)
// difference from the Euler step (Madgwick's reference code keeps the old scalar).
Eigen::Quaterniond AdvanceInSparkFunsOrder(const Eigen::Quaterniond& q,
                                           const Eigen::Vector3d& rate_rad_s, double dt_s) {
  Eigen::Vector4d rate = QuaternionRate(q, rate_rad_s);
  rate.head<3>() += 0.5 * rate.w() * dt_s * rate_rad_s;
  return AdvanceByRate(q, rate, dt_s);
}

}  // namespace

MahonyFilter::MahonyFilter(const MahonyOptions& options) : options_(options) {}

void MahonyFilter::Initialize(const ImuSample& sample) {
  sensor_to_nwu_ = EastNorthUpFrom(EarthFrame::kNorthWestUp).conjugate() *
                   InitialOrientation(sample, options_.use_magnetometer);
  integral_rad_s_.setZero();
}

void MahonyFilter::Update(const ImuSample& sample, double dt_s) {
  const bool zero_gyro = options_.variant == MahonyVariant::kSparkFunZeroGyro;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  if (!zero_gyro && !sample.gyr_rad_s.allFinite()) return;
  const Eigen::Quaterniond& q = sensor_to_nwu_;
  Eigen::Vector3d corrected_rate = zero_gyro ? Eigen::Vector3d::Zero() : sample.gyr_rad_s;
  if (HasDirection(sample.acc_m_s2)) {
    // NWU's up seen in the sensor frame; the accelerometer reads +up at rest.
    const Eigen::Vector3d predicted_up = q.conjugate() * Eigen::Vector3d::UnitZ();
    Eigen::Vector3d correction = sample.acc_m_s2.normalized().cross(predicted_up);
    if (options_.use_magnetometer && sample.has_mag && HasDirection(sample.mag)) {
      const Eigen::Vector3d mag = sample.mag.normalized();
      const Eigen::Vector3d field = q * mag;
      const Eigen::Vector3d reference(std::hypot(field.x(), field.y()), 0.0, field.z());
      correction += mag.cross(q.conjugate() * reference);
    }
    if (options_.ki > 0.0) {
      integral_rad_s_ += options_.ki * correction * dt_s;
    } else {
      integral_rad_s_.setZero();
    }
    corrected_rate += options_.kp * correction;
  }
  // The bias estimate applies whether or not this sample could correct it (Mahony's Omega - b).
  corrected_rate += integral_rad_s_;
  sensor_to_nwu_ = options_.variant == MahonyVariant::kStandard
                       ? AdvanceByRate(q, QuaternionRate(q, corrected_rate), dt_s)
                       : AdvanceInSparkFunsOrder(q, corrected_rate, dt_s);
}

Eigen::Quaterniond MahonyFilter::Orientation() const {
  return ToEastNorthUp(EarthFrame::kNorthWestUp, sensor_to_nwu_);
}

}  // namespace plexus::orientation
