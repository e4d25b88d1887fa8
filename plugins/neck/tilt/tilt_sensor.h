// File: neck/tilt/tilt_sensor.h
//
// neck/TiltSensor: the soft neck's inclination and orientation (deg) from the orientation
// estimate of the IMU on its mobile platform (tilt.h). The first calibration_samples estimates
// after activation, or after a true on `recalibrate`, are the calibration of eqs. 6-7 (the neck
// at rest, straight); `calibrated` says when it is over. README.md gives the equations and every
// choice.
#pragma once

#include <cstdint>
#include <optional>

#include "neck/tilt/tilt.h"
#include "plexus/component.h"
#include "plexus/msg/orientation.h"
#include "plexus/msg/signals.h"

namespace plexus::neck {

class TiltSensor final : public Component {
 public:
  enum class Formula { kTipAxis, kPaper };
  enum class WhileCalibrating { kZero, kSilent };

  TiltSensor();

  Status Activate() override;
  StepResult Step(const StepContext& context) override;

  const Input<msg::OrientationEstimate>& estimate() const { return estimate_; }
  const Input<msg::Flag>& recalibrate() const { return recalibrate_; }
  const Output<msg::Scalar>& inclination() const { return inclination_; }
  const Output<msg::Scalar>& orientation() const { return orientation_; }
  const Output<msg::Flag>& calibrated() const { return calibrated_; }

  // The offsets of eqs. 6-7 so far (the mean of the calibration's estimates).
  const PitchRoll& offset() const { return mean_.mean(); }
  // Since activation: estimates that were not a rotation (ignored).
  std::uint64_t invalid() const { return invalid_; }

 private:
  void StartCalibration();
  void Process(const msg::OrientationEstimate& estimate);
  void WriteAngles(std::uint64_t stamp_ns, double inclination_deg, double orientation_deg);
  void WriteCalibrated(std::uint64_t stamp_ns, bool calibrated);

  const std::int64_t& calibration_samples_;
  const Formula& formula_;
  const double& sensor_x_azimuth_deg_;
  const double& orientation_min_inclination_deg_;
  const WhileCalibrating& while_calibrating_;
  Input<msg::OrientationEstimate>& estimate_;
  Input<msg::Flag>& recalibrate_;
  Output<msg::Scalar>& inclination_;
  Output<msg::Scalar>& orientation_;
  Output<msg::Flag>& calibrated_;

  PitchRollMean mean_;
  std::optional<TipAxisConversion> tip_axis_;  // made when the calibration ends
  double orientation_rad_ = 0.0;               // the last defined orientation, held below
  std::uint64_t invalid_ = 0;
};

}  // namespace plexus::neck
