#include "neck/tilt/tilt_sensor.h"

#include <numbers>

#include "orientation/estimator_component/message_conversion.h"

namespace plexus::neck {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace

TiltSensor::TiltSensor()
    : calibration_samples_(DeclareInteger(
          "calibration_samples",
          {.default_value = 500,
           .min = 1,
           .max = 1'000'000,
           .doc = "estimates whose pitch and roll are averaged into the offsets (eqs. 6-7), the "
                  "neck at rest and straight; the paper's 500"})),
      formula_(DeclareEnum<Formula>(
          "formula",
          {.choices = {{"tip_axis", Formula::kTipAxis}, {"paper", Formula::kPaper}},
           .default_value = Formula::kTipAxis,
           .doc = "tip_axis: atan2 on the platform's up axis, the mounting removed as a rotation "
                  "(exact); paper: eqs. 8-15 with the lab's mirroring, for reproduction"})),
      sensor_x_azimuth_deg_(DeclareReal(
          "sensor_x_azimuth_deg",
          {.default_value = 0.0,
           .min = -360.0,
           .max = 360.0,
           .unit = "deg",
           .doc = "azimuth of the sensor's x axis from cable 1, counter-clockwise seen from "
                  "above; added to the orientation"})),
      orientation_min_inclination_deg_(DeclareReal(
          "orientation_min_inclination_deg",
          {.default_value = 0.5,
           .min = 0.0,
           .max = 90.0,
           .unit = "deg",
           .doc = "below this inclination the orientation holds its last value (0 before any): "
                  "the direction of a lean this small is noise"})),
      while_calibrating_(DeclareEnum<WhileCalibrating>(
          "while_calibrating",
          {.choices = {{"zero", WhileCalibrating::kZero}, {"silent", WhileCalibrating::kSilent}},
           .default_value = WhileCalibrating::kZero,
           .doc = "before the offsets are known: write inclination and orientation 0, the pose "
                  "the calibration defines (zero), or write only calibrated (silent)"})),
      estimate_(DeclareInput<msg::OrientationEstimate>(
          "estimate", {.doc = "orientation of the IMU on the mobile platform (sensor-to-earth, "
                              "earth z up); each steps"})),
      recalibrate_(DeclareInput<msg::Flag>(
          "recalibrate", {.doc = "a true sample starts the calibration over from the next "
                                 "estimate (the neck at rest, straight)",
                          .required = false})),
      inclination_(DeclareOutput<msg::Scalar>(
          "inclination", {.doc = "tilt alpha of the mobile platform from the vertical, deg in "
                                 "[0, 180], stamped with the estimate's stamp"})),
      orientation_(DeclareOutput<msg::Scalar>(
          "orientation", {.doc = "orientation beta, the azimuth the platform leans to, deg in "
                                 "[0, 360): 0 towards cable 1, counter-clockwise seen from "
                                 "above"})),
      calibrated_(DeclareOutput<msg::Flag>(
          "calibrated", {.doc = "the offsets are known and the angles are measured; false during "
                                "the calibration (and the safe value)",
                         .safe_value = msg::Flag{}})) {
  SetInputTrigger(estimate_);
}

Status TiltSensor::Activate() {
  invalid_ = 0;
  StartCalibration();
  return Status::Ok();
}

void TiltSensor::StartCalibration() {
  mean_.Reset();
  tip_axis_.reset();
  orientation_rad_ = 0.0;
}

StepResult TiltSensor::Step(const StepContext&) {
  bool restart = false;
  recalibrate_.ForEachNew([&](const msg::Flag& flag) { restart = restart || flag.value(); });
  if (restart) {
    log().Info("recalibrating: the next %lld estimates give the offsets",
               static_cast<long long>(calibration_samples_));
    StartCalibration();
  }
  estimate_.ForEachNew([&](const msg::OrientationEstimate& estimate) { Process(estimate); });
  return StepResult::kOk;
}

void TiltSensor::Process(const msg::OrientationEstimate& estimate) {
  const std::uint64_t stamp_ns = estimate.header().stamp_ns();
  const std::optional<Eigen::Quaterniond> q =
      orientation::UnitOrNothing(orientation::FromMessage(estimate.orientation()));
  if (!q) {
    if (invalid_++ == 0) {
      log().Warn(
          "an estimate is not a unit quaternion: ignored (later ones are counted, not logged)");
    }
    return;
  }
  const Eigen::Vector3d up = UpInSensor(*q);
  const PitchRoll measured = PitchRollOf(up);
  if (mean_.count() < calibration_samples_) {
    mean_.Add(measured);
    if (mean_.count() < calibration_samples_) {
      if (while_calibrating_ == WhileCalibrating::kZero) WriteAngles(stamp_ns, 0.0, 0.0);
      WriteCalibrated(stamp_ns, false);
      return;
    }
    const double azimuth_rad = sensor_x_azimuth_deg_ / kDegPerRad;
    tip_axis_.emplace(mean_.mean(), azimuth_rad);
    log().Info("calibrated: pitch offset %.3f deg, roll offset %.3f deg",
               mean_.mean().pitch_rad * kDegPerRad, mean_.mean().roll_rad * kDegPerRad);
  }
  const NeckAngles angles =
      formula_ == Formula::kTipAxis
          ? (*tip_axis_)(up)
          : PaperConversion(measured, mean_.mean(), sensor_x_azimuth_deg_ / kDegPerRad);
  const double inclination_deg = angles.inclination_rad * kDegPerRad;
  if (angles.orientation_rad && inclination_deg >= orientation_min_inclination_deg_) {
    orientation_rad_ = *angles.orientation_rad;
  }
  WriteAngles(stamp_ns, inclination_deg, orientation_rad_ * kDegPerRad);
  WriteCalibrated(stamp_ns, true);
}

void TiltSensor::WriteAngles(std::uint64_t stamp_ns, double inclination_deg,
                             double orientation_deg) {
  msg::Scalar scalar;
  scalar.header().stamp_ns(stamp_ns);
  scalar.value(inclination_deg);
  inclination_.Write(scalar);
  scalar.value(orientation_deg);
  orientation_.Write(scalar);
}

void TiltSensor::WriteCalibrated(std::uint64_t stamp_ns, bool calibrated) {
  msg::Flag flag;
  flag.header().stamp_ns(stamp_ns);
  flag.value(calibrated);
  calibrated_.Write(flag);
}

}  // namespace plexus::neck
