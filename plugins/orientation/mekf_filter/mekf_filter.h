// File: orientation/mekf_filter/mekf_filter.h
//
// orientation/Mekf: the hand paper's MEKF with its plausibility checks (mekf/mekf.h) on the
// estimators' component shape (estimator_component.h). Besides the orientation it publishes the
// filter's covariance with each estimate and, on its diagnostics output, every plausibility
// verdict of the last update with its count. README.md ("Components") lists its parameters and
// how the verdicts map to OrientationDiagnostics.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include "orientation/estimator_component/estimator_component.h"
#include "orientation/mekf/mekf.h"
#include "orientation/mekf_filter/mekf_parameters.h"

namespace plexus::orientation {

// The verdicts of a MEKF's last update and their counts as the diagnostics message has them
// (README.md, "Components"), everything but the header; allocates nothing. orientation/FingerMekf
// reports each segment's alike.
void FillMekfDiagnostics(const MekfDiagnostics& mekf, msg::OrientationDiagnostics& diagnostics);

class MekfComponent final : public EstimatorComponent {
 public:
  MekfComponent() : EstimatorComponent({.diagnostics = true}) {}

 private:
  Result<std::unique_ptr<OrientationEstimator>> MakeEstimator(const ConfigureContext&) override;
  std::optional<Eigen::Matrix3d> Covariance() const override;
  void FillDiagnostics(msg::OrientationDiagnostics& diagnostics) const override;

  // The estimator MakeEstimator() made, owned by the base class.
  const Mekf* mekf_ = nullptr;

  // Noise (MekfOptions; README.md, "MEKF", gives the reasons for the defaults).
  const std::vector<double>& gyr_noise_rad_s_ =
      DeclareRealArray("gyr_noise_rad_s", mekf_parameters::GyrNoise());
  const double& acc_noise_m_s2_ = DeclareReal("acc_noise_m_s2", mekf_parameters::AccNoise());
  const double& mag_noise_ = DeclareReal("mag_noise", mekf_parameters::MagNoise());
  const double& initial_std_rad_ = DeclareReal(
      "initial_std_rad", {.default_value = 10.0 * std::numbers::pi / 180.0,
                          .min = 1e-6,
                          .unit = "rad",
                          .doc = "standard deviation of the initial orientation per axis; also "
                                 "what a gap adds"});
  const double& rejected_gyr_std_rad_s_ = DeclareReal(
      "rejected_gyr_std_rad_s",
      {.default_value = 5.0,
       .min = 0.0,
       .unit = "rad/s",
       .doc = "standard deviation per axis of the rate taken as zero when the gyroscope is "
              "rejected"});
  const double& max_interval_s_ = DeclareReal(
      "max_interval_s", {.default_value = 0.5,
                         .min = 1e-6,
                         .unit = "s",
                         .doc = "longer intervals are gaps: no gyroscope integration, and the "
                                "covariance grows by the initial one"});
  const bool& use_magnetometer_ =
      DeclareBool("use_magnetometer", mekf_parameters::UseMagnetometer());
  const bool& magnetometer_heading_only_ =
      DeclareBool("magnetometer_heading_only", mekf_parameters::MagnetometerHeadingOnly());
  // Initialisation.
  const AttitudeMethod& initialization_ = DeclareEnum<AttitudeMethod>(
      "initialization",
      {.choices = {{"quest", AttitudeMethod::kQuest}, {"triad", AttitudeMethod::kTriad}},
       .default_value = AttitudeMethod::kQuest,
       .doc = "the attitude solver of the start: QUEST (weighted) or TRIAD (gravity exact)"});
  const std::int64_t& initialization_samples_ =
      DeclareInteger("initialization_samples", mekf_parameters::InitializationSamples());
  const double& quest_acc_weight_ = DeclareReal(
      "quest_acc_weight",
      {.default_value = 0.9, .min = 1e-6, .doc = "QUEST's weight of the accelerometer direction"});
  const double& quest_mag_weight_ = DeclareReal(
      "quest_mag_weight",
      {.default_value = 0.1, .min = 1e-6, .doc = "QUEST's weight of the magnetometer direction"});
  const bool& measure_dip_ = DeclareBool(
      "measure_dip", {.default_value = true,
                      .doc = "take the field's dip from the first sample (true) or from "
                             "magnetic_dip_rad (false)"});
  const double& magnetic_dip_rad_ = DeclareReal(
      "magnetic_dip_rad",
      {.default_value = 0.0,
       .min = -std::numbers::pi / 2,
       .max = std::numbers::pi / 2,
       .unit = "rad",
       .doc = "the field's dip, positive below the horizon; used only with measure_dip false"});
  // Plausibility checks (PlausibilityOptions; proposed thresholds, see plausibility.h).
  const std::int64_t& min_calibration_ =
      DeclareInteger("min_calibration", mekf_parameters::MinCalibration());
  const double& max_field_norm_deviation_ =
      DeclareReal("max_field_norm_deviation", mekf_parameters::MaxFieldNormDeviation());
  const double& max_field_dip_deviation_rad_ =
      DeclareReal("max_field_dip_deviation_rad", mekf_parameters::MaxFieldDipDeviation());
  const double& max_gyr_jump_rad_s_ =
      DeclareReal("max_gyr_jump_rad_s", mekf_parameters::MaxGyrJump());
  const double& gyr_range_rad_s_ = DeclareReal(
      "gyr_range_rad_s", {.default_value = 2000.0 * std::numbers::pi / 180.0,
                          .min = 1e-6,
                          .allow_infinite = true,
                          .unit = "rad/s",
                          .doc = "(3) the gyroscope's measuring range (2000 deg/s: the BNO055's "
                                 "and MPU-9250's largest)"});
  const double& saturation_fraction_ =
      DeclareReal("saturation_fraction",
                  {.default_value = 0.95,
                   .min = 1e-6,
                   .max = 1.0,
                   .doc = "(3) an axis beyond this fraction of gyr_range_rad_s is saturated"});
  const double& max_rate_for_acc_rad_s_ =
      DeclareReal("max_rate_for_acc_rad_s", mekf_parameters::MaxRateForAcc());
  const double& max_acc_norm_deviation_m_s2_ = DeclareReal(
      "max_acc_norm_deviation_m_s2", mekf_parameters::MaxAccNormDeviation("gravity_m_s2"));
  const double& gravity_m_s2_ = DeclareReal(
      "gravity_m_s2", {.default_value = 9.81,
                       .min = 1e-6,
                       .unit = "m/s^2",
                       .doc = "gravity where the sensor is, the accelerometer's reference"});
};

}  // namespace plexus::orientation
