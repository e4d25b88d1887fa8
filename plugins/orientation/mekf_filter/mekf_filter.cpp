#include "orientation/mekf_filter/mekf_filter.h"

#include <limits>

#include "orientation/estimator_component/message_conversion.h"

namespace plexus::orientation {

namespace {

msg::PlausibilityCheck Check(bool rejected, std::uint64_t rejections) {
  msg::PlausibilityCheck check;
  check.rejected(rejected);
  check.rejections(rejections);
  return check;
}

}  // namespace

Result<std::unique_ptr<OrientationEstimator>> MekfComponent::MakeEstimator(
    const ConfigureContext&) {
  const MekfOptions options{
      .gyr_noise_rad_s = {gyr_noise_rad_s_[0], gyr_noise_rad_s_[1], gyr_noise_rad_s_[2]},
      .acc_noise_m_s2 = acc_noise_m_s2_,
      .mag_noise = mag_noise_,
      .initial_std_rad = initial_std_rad_,
      .rejected_gyr_std_rad_s = rejected_gyr_std_rad_s_,
      .max_interval_s = max_interval_s_,
      .use_magnetometer = use_magnetometer_,
      .magnetometer_heading_only = magnetometer_heading_only_,
      .initialization = initialization_,
      .initialization_samples = static_cast<int>(initialization_samples_),
      .quest_acc_weight = quest_acc_weight_,
      .quest_mag_weight = quest_mag_weight_,
      .magnetic_dip_rad =
          measure_dip_ ? std::numeric_limits<double>::quiet_NaN() : magnetic_dip_rad_,
      .plausibility = {
          .min_calibration = static_cast<std::uint8_t>(min_calibration_),
          .max_field_norm_deviation = max_field_norm_deviation_,
          .max_field_dip_deviation_rad = max_field_dip_deviation_rad_,
          .max_gyr_jump_rad_s = max_gyr_jump_rad_s_,
          .gyr_range_rad_s = gyr_range_rad_s_,
          .saturation_fraction = saturation_fraction_,
          .max_rate_for_acc_rad_s = max_rate_for_acc_rad_s_,
          .max_acc_norm_deviation_m_s2 = max_acc_norm_deviation_m_s2_,
          .gravity_m_s2 = gravity_m_s2_,
      }};
  auto made = std::make_unique<Mekf>(options);
  mekf_ = made.get();
  return std::unique_ptr<OrientationEstimator>(std::move(made));
}

std::optional<Eigen::Matrix3d> MekfComponent::Covariance() const {
  return mekf_->OrientationCovariance();
}

void MekfComponent::FillDiagnostics(msg::OrientationDiagnostics& diagnostics) const {
  FillMekfDiagnostics(mekf_->Diagnostics(), diagnostics);
}

void FillMekfDiagnostics(const MekfDiagnostics& mekf, msg::OrientationDiagnostics& diagnostics) {
  const Verdict gyr = mekf.VerdictOf(Sensor::kGyroscope);
  const Verdict acc = mekf.VerdictOf(Sensor::kAccelerometer);
  const Verdict mag = mekf.VerdictOf(Sensor::kMagnetometer);
  // Used: the rate was integrated (a gap or an invalid interval integrates none).
  diagnostics.gyroscope_used(gyr == Verdict::kUsed && mekf.interval == Interval::kIntegrated);
  diagnostics.accelerometer_used(acc == Verdict::kUsed);
  diagnostics.magnetometer_used(mag == Verdict::kUsed);
  diagnostics.calibration(Check(gyr == Verdict::kUncalibrated || acc == Verdict::kUncalibrated ||
                                    mag == Verdict::kUncalibrated,
                                mekf.uncalibrated_updates));
  auto check = [&mekf](Sensor sensor, Verdict verdict) {
    return Check(mekf.VerdictOf(sensor) == verdict, mekf.Count(sensor, verdict));
  };
  diagnostics.magnetic_norm(check(Sensor::kMagnetometer, Verdict::kFieldNorm));
  diagnostics.magnetic_dip(check(Sensor::kMagnetometer, Verdict::kFieldDip));
  diagnostics.gyroscope_spike(check(Sensor::kGyroscope, Verdict::kSpike));
  diagnostics.gyroscope_saturation(check(Sensor::kGyroscope, Verdict::kSaturated));
  diagnostics.acceleration_norm(check(Sensor::kAccelerometer, Verdict::kAccelerationNorm));
  diagnostics.rotation_rate(check(Sensor::kAccelerometer, Verdict::kRotating));
  // The filter judges no rest and estimates no bias.
  diagnostics.at_rest(false);
  diagnostics.gyroscope_bias(ToMessage(Eigen::Vector3d::Zero()));
}

}  // namespace plexus::orientation
