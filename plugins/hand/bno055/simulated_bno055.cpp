// File: hand/bno055/simulated_bno055.cpp
#include "hand/bno055/simulated_bno055.h"

#include <cmath>
#include <string>

#include "hand/layout/hand_layout.h"
#include "orientation/estimator_component/message_conversion.h"

namespace plexus::hand {
namespace {

using bno055::Bno055Model;
using Time = Bno055Model::Time;

std::vector<EnumChoice<int>> SensorChoices() {
  std::vector<EnumChoice<int>> choices;
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    choices.push_back({std::string(kSensorNames[id]), static_cast<int>(id)});
  }
  return choices;
}

RealArrayParameter Bias(const std::array<double, 3>& value, const char* unit, const char* doc) {
  return {.default_value = std::vector<double>(value.begin(), value.end()),
          .min_size = 3,
          .max_size = 3,
          .unit = unit,
          .doc = doc};
}

std::array<double, 3> Array3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// The message conversions are the orientation plugin's; these adapt them to the model's arrays.
std::array<double, 3> Array3(const msg::Axes3& axes) {
  const Eigen::Vector3d v = orientation::FromMessage(axes);
  return {v.x(), v.y(), v.z()};
}

msg::Axes3 ToAxes(const std::array<double, 3>& v) {
  return orientation::ToMessage(Eigen::Vector3d(v[0], v[1], v[2]));
}

const bno055::ModelOptions kDefaults{};

}  // namespace

SimulatedBno055::SimulatedBno055()
    : sensor_(DeclareEnum<int>(
          "sensor", {.choices = SensorChoices(),
                     .default_value = 0,
                     .doc = "which of the hand's eleven sensors this chip is (its seed and "
                            "unique id)"})),
      calibration_(DeclareEnum<Calibration>(
          "calibration",
          {.choices = {{"restored", Calibration::kRestored}, {"none", Calibration::kNone}},
           .default_value = Calibration::kRestored,
           .doc = "restored: the host wrote the chip's true offsets before NDOF, as the driver "
                  "restores a saved profile (the paper ran calibrated sensors); none: the chip "
                  "starts uncalibrated and learns them from the motion"})),
      start_delay_(DeclareReal(
          "start_delay",
          {.default_value = 0.0,
           .min = 0.0,
           .max = 3600.0,
           .unit = "s",
           .doc = "the host writes OPR_MODE NDOF this long after the first sample (the fusion "
                  "starts from the sample after it): a graph lets a simulated plant settle "
                  "before the chip's filter takes its first orientation"})),
      acc_noise_(DeclareReal("acc_noise", {.default_value = kDefaults.acc_noise_m_s2,
                                           .min = 0.0,
                                           .unit = "m/s^2",
                                           .doc = "white noise per axis and 100 Hz sample"})),
      gyr_noise_(DeclareReal("gyr_noise", {.default_value = kDefaults.gyr_noise_rad_s,
                                           .min = 0.0,
                                           .unit = "rad/s",
                                           .doc = "the same for the gyroscope"})),
      mag_noise_(DeclareReal("mag_noise", {.default_value = kDefaults.mag_noise_ut,
                                           .min = 0.0,
                                           .unit = "uT",
                                           .doc = "the same for the magnetometer"})),
      acc_bias_(DeclareRealArray("acc_bias", Bias(kDefaults.acc_bias_m_s2, "m/s^2",
                                                  "constant accelerometer bias, chip axes"))),
      gyr_bias_(DeclareRealArray(
          "gyr_bias", Bias(kDefaults.gyr_bias_rad_s, "rad/s", "constant gyroscope bias"))),
      mag_bias_(DeclareRealArray("mag_bias",
                                 Bias(kDefaults.mag_bias_ut, "uT", "constant hard-iron field"))),
      noise_seed_(DeclareInteger(
          "noise_seed",
          {.default_value = 0, .min = 0, .doc = "added to the run's seed for the noise"})),
      motion_(DeclareInput<msg::ImuSample>(
          "motion", {.doc = "the true motion in the chip's axes (angular velocity, specific force, "
                            "field), at 100 Hz: hand/SimulatedHand's imu_<sensor> without noise "
                            "or bias"})),
      imu_(DeclareOutput<msg::ImuSample>(
          "imu", {.doc = "the data registers in SI units: offset-compensated, quantised, the "
                         "field held at 20 Hz, CALIB_STAT; stamped as `motion`"})),
      fusion_(DeclareOutput<msg::OrientationEstimate>(
          "fusion", {.doc = "the chip's fusion quaternion (sensor to East-North-Up), quantised, "
                            "covariance NaN; stamped as `motion`"})) {
  SetInputTrigger(motion_);
}

Status SimulatedBno055::Configure(const ConfigureContext& context) {
  options_ = bno055::ModelOptions{};
  // One seed per run, sensor and noise_seed; distinct for the eleven chips of a hand.
  options_.seed = (context.seed + static_cast<std::uint64_t>(noise_seed_)) * kSensorCount +
                  static_cast<std::uint64_t>(sensor_);
  options_.acc_noise_m_s2 = acc_noise_;
  options_.gyr_noise_rad_s = gyr_noise_;
  options_.mag_noise_ut = mag_noise_;
  options_.acc_bias_m_s2 = Array3(acc_bias_);
  options_.gyr_bias_rad_s = Array3(gyr_bias_);
  options_.mag_bias_ut = Array3(mag_bias_);
  // What the driver writes (UNIT_SEL m/s^2, dps); in NDOF the gyroscope's scale is the
  // datasheet's 16 LSB/dps whatever the firmware.
  scales_ =
      bno055::ScalesFor(bno055::kUnitSelDriver,
                        bno055::GyrLsbPerDps(options_.sw_rev, bno055::OperatingMode::kNdof, 0));
  return Status::Ok();
}

Status SimulatedBno055::Activate() {
  chip_.emplace(options_);
  started_ = false;
  last_field_ = {std::nan(""), 0.0, 0.0};
  return Status::Ok();
}

// The host's start-up: the chip has booted before the first sample; UNIT_SEL and the offsets
// (when restored) are written at it, OPR_MODE NDOF start_delay later (WriteNdof). The mode
// switch's 7 ms leaves the sample at which NDOF is written in CONFIG.
bool SimulatedBno055::Start(Time now) {
  chip_->PowerOn(now - bno055::kBootTime);
  const bno055::UartStatus status =
      bno055::WriteHostConfiguration(*chip_, now, calibration_ == Calibration::kRestored);
  if (status != bno055::UartStatus::kWriteSuccess) {
    log().Error("the simulated chip refused its configuration: %s",
                bno055::UartStatusName(static_cast<std::uint8_t>(status)).c_str());
    return false;
  }
  next_tick_ = now;
  ndof_at_ = now + std::chrono::duration_cast<Time>(std::chrono::duration<double>(start_delay_));
  ndof_written_ = false;
  return true;
}

bool SimulatedBno055::WriteNdof(Time now) {
  const auto ndof = static_cast<std::uint8_t>(bno055::OperatingMode::kNdof);
  const bno055::UartStatus status = chip_->Write(now, bno055::kOprMode, {&ndof, 1});
  if (status != bno055::UartStatus::kWriteSuccess) {
    log().Error("the simulated chip refused OPR_MODE NDOF: %s",
                bno055::UartStatusName(static_cast<std::uint8_t>(status)).c_str());
    return false;
  }
  ndof_written_ = true;
  return true;
}

bool SimulatedBno055::Process(const msg::ImuSample& motion) {
  const Time now{static_cast<std::int64_t>(motion.header().stamp_ns())};
  if (!started_) {
    if (!Start(now)) return false;
    started_ = true;
  } else if (now < last_now_) {
    log().Error(
        "motion stamp %lld ns is before the previous one (%lld ns): the chip's time "
        "cannot go back",
        static_cast<long long>(now.count()), static_cast<long long>(last_now_.count()));
    return false;
  }
  last_now_ = now;
  if (!ndof_written_ && now >= ndof_at_ && !WriteNdof(now)) return false;
  chip_->Step(now, {.angular_velocity_rad_s = Array3(motion.angular_velocity()),
                    .specific_force_m_s2 = Array3(motion.specific_force()),
                    .magnetic_field_ut = Array3(motion.magnetic_field())});
  // One output per 100 Hz sample of the model, once NDOF runs.
  if (now < next_tick_) return true;
  while (next_tick_ <= now) next_tick_ += Bno055Model::kSamplePeriod;
  if (chip_->mode() != bno055::OperatingMode::kNdof) return true;
  std::array<std::uint8_t, bno055::kBurstSize> burst{};
  const bno055::UartStatus status = chip_->Read(now, bno055::kBurstFirst, burst);
  if (status != bno055::UartStatus::kWriteSuccess) {
    log().Error("reading the simulated chip's data burst failed: %s",
                bno055::UartStatusName(static_cast<std::uint8_t>(status)).c_str());
    return false;
  }
  const bno055::Reading r = bno055::DecodeBurst(burst, scales_);
  msg::ImuSample imu;
  imu.header().stamp_ns(motion.header().stamp_ns());
  imu.specific_force(ToAxes(r.specific_force_m_s2));
  imu.angular_velocity(ToAxes(r.angular_velocity_rad_s));
  imu.magnetic_field(ToAxes(r.magnetic_field_ut));
  imu.magnetic_field_new(r.magnetic_field_ut != last_field_);
  last_field_ = r.magnetic_field_ut;
  imu.calibration().gyroscope(r.calibration.gyroscope);
  imu.calibration().accelerometer(r.calibration.accelerometer);
  imu.calibration().magnetometer(r.calibration.magnetometer);
  imu.calibration().system(r.calibration.system);
  imu_.Write(imu);
  // As the chip gives it: within one LSB (2^-14) of unit norm.
  const Eigen::Quaterniond q(r.quaternion[0], r.quaternion[1], r.quaternion[2], r.quaternion[3]);
  fusion_.Write(orientation::MakeEstimate(motion.header().stamp_ns(), q, std::nullopt));
  return true;
}

StepResult SimulatedBno055::Step(const StepContext&) {
  bool ok = true;
  motion_.ForEachNew([&](const msg::ImuSample& sample) { ok = ok && Process(sample); });
  return ok ? StepResult::kOk : StepResult::kError;
}

}  // namespace plexus::hand
