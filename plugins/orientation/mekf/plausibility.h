// File: orientation/mekf/plausibility.h
//
// The hand paper's plausibility checks (after Kortier et al. 2014): each measurement of a sample
// is judged before the MEKF uses it, and the verdict says which criterion rejected it. Criteria
// (paper numbering): (1) the sensor's calibration status; (2) the magnetic field's norm, and its
// dip (VQF's addition), against the values at initialisation; (3) gyroscope spikes and
// saturation; (4) linear acceleration, judged by the angular rate and by the accelerometer's
// norm against g. Criterion (5) compares two sensors of one finger and belongs to whatever
// combines them (finger_mekf/finger_mekf.h), which records it here as kNeighbourNorm, and so is
// the stuck-sensor check that filter adds to the paper's (kStuck). Thresholds
// are options; the defaults are proposals (the paper gives no numbers), VQF's for the field.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "orientation/estimation/imu_sample.h"

namespace plexus::orientation {

// What became of one measurement of one sample: used, or why not.
enum class Verdict : std::uint8_t {
  kUsed,
  kNoValue,           // no value in this sample (ImuSample::has_mag false)
  kRepeated,          // the same magnetometer value as before: not a new measurement
  kNotFinite,         // NaN or infinite
  kNoDirection,       // zero: a direction is needed
  kUncalibrated,      // (1) calibration status below the minimum
  kFieldNorm,         // (2) field norm too far from the reference
  kFieldDip,          // (2) field dip too far from the reference
  kSaturated,         // (3) an axis at the end of the gyroscope's range
  kSpike,             // (3) a jump from the previous gyroscope sample
  kRotating,          // (4) turning too fast for the accelerometer to show gravity alone
  kAccelerationNorm,  // (4) accelerometer norm too far from g
  kNeighbourNorm,     // (5) accelerometer norm too far from the adjacent phalanx's
  kStuck,  // not the paper's: the sensor repeats its readings bit for bit (finger_mekf.h)
};
inline constexpr std::size_t kVerdictCount = 14;

struct PlausibilityOptions {
  // (1) the least CALIB_STAT value a measurement may have; an unknown status
  // (kCalibrationUnknown, imu_sample.h) passes.
  std::uint8_t min_calibration = 2;
  // (2) |(|m| - |m_0|)| / |m_0| and |dip - dip_0| above these reject the magnetometer (VQF's
  // magNormTh and magDipTh).
  double max_field_norm_deviation = 0.10;
  double max_field_dip_deviation_rad = 10.0 * std::numbers::pi / 180.0;
  // (3) |w_t - w_{t-1}| above this is a spike (5 rad/s per sample at 100 Hz); an axis beyond
  // saturation_fraction of the range is saturated (2000 deg/s: the BNO055's and MPU-9250's
  // largest range).
  double max_gyr_jump_rad_s = 5.0;
  double gyr_range_rad_s = 2000.0 * std::numbers::pi / 180.0;
  double saturation_fraction = 0.95;
  // (4) the accelerometer is rejected while |w| exceeds max_rate_for_acc_rad_s, or while its norm
  // differs from gravity_m_s2 by more than max_acc_norm_deviation_m_s2.
  double max_rate_for_acc_rad_s = 1.0;
  double max_acc_norm_deviation_m_s2 = 0.5;
  double gravity_m_s2 = 9.81;
};

class PlausibilityCheck {
 public:
  explicit PlausibilityCheck(const PlausibilityOptions& options) : options_(options) {}

  // Forgets the field reference and starts over from `first`, the sample an estimator was
  // initialised with: the next gyroscope rate is compared with its rate, and a magnetometer that
  // repeats its field is not new.
  void Reset(const Eigen::Vector3d& first_gyr_rad_s, const Eigen::Vector3d& first_mag,
             bool first_has_mag);
  // The field's norm (any unit) and dip (rad, positive when the field points below the horizon)
  // that criterion (2) compares with; until set, the field is checked for (1) only.
  void SetFieldReference(double norm, double dip_rad);
  bool HasFieldReference() const { return has_field_reference_; }

  // Each remembers what the next sample is compared with (previous rate, previous field).
  Verdict CheckGyroscope(const Eigen::Vector3d& gyr_rad_s, std::uint8_t calibration);
  // rate_rad_s: the sample's gyroscope reading; a reading that is not finite says nothing of the
  // rate and does not reject the accelerometer.
  Verdict CheckAccelerometer(const Eigen::Vector3d& acc_m_s2, const Eigen::Vector3d& rate_rad_s,
                             std::uint8_t calibration) const;
  // up_sensor: the estimated up direction in the sensor frame (unit), for the dip.
  Verdict CheckMagnetometer(const Eigen::Vector3d& mag, bool has_mag,
                            const Eigen::Vector3d& up_sensor, std::uint8_t calibration);

  const PlausibilityOptions& options() const { return options_; }

 private:
  PlausibilityOptions options_;
  bool has_previous_gyr_ = false;
  Eigen::Vector3d previous_gyr_ = Eigen::Vector3d::Zero();
  bool has_previous_mag_ = false;
  Eigen::Vector3d previous_mag_ = Eigen::Vector3d::Zero();
  bool has_field_reference_ = false;
  double reference_norm_ = 0.0;
  double reference_dip_rad_ = 0.0;
};

// The dip of a field (rad, positive below the horizon) given the up direction (unit) in the
// same frame.
double FieldDip(const Eigen::Vector3d& field, const Eigen::Vector3d& up);

}  // namespace plexus::orientation
