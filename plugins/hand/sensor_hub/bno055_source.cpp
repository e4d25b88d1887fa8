// File: hand/sensor_hub/bno055_source.cpp
#include "hand/sensor_hub/bno055_source.h"

#include <cmath>
#include <numbers>

#include "hand/layout/hand_layout.h"

namespace plexus::hand::hub {
namespace {

using bno055::Bno055Model;
using Time = Bno055Model::Time;

// The model's default field (Truth), East-North-Up, uT.
const Eigen::Vector3d kField(0.0, 20.0, -44.0);

std::array<std::int16_t, 3> Triple(const std::array<std::uint8_t, bno055::kBurstSize>& burst,
                                   std::uint8_t reg) {
  const std::size_t at = reg - bno055::kBurstFirst;
  return {bno055::ReadInt16(burst, at), bno055::ReadInt16(burst, at + 2),
          bno055::ReadInt16(burst, at + 4)};
}

}  // namespace

double BendStimulus::Rate(double t) const {
  if (period_s <= 0.0) return 0.0;
  const double phase = std::fmod(t, period_s);
  if (phase < move_s) return rate_rad_s;
  if (phase >= period_s / 2 && phase < period_s / 2 + move_s) return -rate_rad_s;
  return 0.0;
}

double BendStimulus::Angle(double t) const {
  if (period_s <= 0.0) return low_rad;
  const double phase = std::fmod(t, period_s);
  const double high = rate_rad_s * move_s;
  if (phase < move_s) return low_rad + rate_rad_s * phase;
  if (phase < period_s / 2) return low_rad + high;
  if (phase < period_s / 2 + move_s) return low_rad + high - rate_rad_s * (phase - period_s / 2);
  return low_rad;
}

BendStimulusDetector::BendStimulusDetector(std::size_t sensor_id, const BendStimulus& stimulus)
    : sensor_id_(sensor_id),
      threshold_lsb_(0.5 * stimulus.rate_rad_s * bno055::kGyrLsbPerDps * 180.0 / std::numbers::pi) {
}

int BendStimulusDetector::MoveStart(const ImuFrame& frame) {
  for (std::size_t i = 0; i < frame.count; ++i) {
    const SensorEntry& entry = frame.entries[i];
    // A stale or missing reading says nothing: the next fresh one decides.
    if (entry.sensor_id != sensor_id_ || (entry.status & kStatusStale) != 0) continue;
    const int now = entry.gyr[1] > threshold_lsb_ ? 1 : entry.gyr[1] < -threshold_lsb_ ? -1 : 0;
    const int start = now != previous_ ? now : 0;
    previous_ = now;
    return start;
  }
  return 0;
}

Bno055Source::Bno055Source(std::size_t sensor_id, double turn_rate_rad_s, std::uint64_t seed)
    : chip_({.seed = seed * kSensorCount + sensor_id}), turn_rate_(turn_rate_rad_s) {}

Eigen::Quaterniond Bno055Source::Truth(double t) const {
  return Eigen::Quaterniond(Eigen::AngleAxisd(turn_rate_ * t, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(stimulus_.Angle(t), Eigen::Vector3d::UnitY()));
}

// The firmware's start-up (firmware/hand_hub): the chip has booted with the hub; UNIT_SEL 0 and
// the offsets (the chip's true biases, as a host restores a saved profile) in CONFIG, then NDOF,
// which takes 7 ms: the first reads fail.
void Bno055Source::Boot(Time now) {
  chip_.PowerOn(now - bno055::kBootTime);
  bno055::WriteHostConfiguration(chip_, now, /*restore=*/true);
  const auto ndof = static_cast<std::uint8_t>(bno055::OperatingMode::kNdof);
  chip_.Write(now, bno055::kOprMode, {&ndof, 1});
  last_entry_ = {};
  booted_ = true;
}

void Bno055Source::Read(double t, SensorEntry& entry) {
  const Time now{static_cast<std::int64_t>(t * 1e9)};
  if (!booted_ || now < last_) Boot(now);  // the hub's clock went back: it was reset
  last_ = now;
  const Eigen::Matrix3d r = Truth(t).toRotationMatrix();
  const Eigen::Vector3d field = r.transpose() * kField;
  // In the sensor's frame: the turn about up seen through the bend, plus the bend's own rate.
  const Eigen::Vector3d rate = Eigen::AngleAxisd(-stimulus_.Angle(t), Eigen::Vector3d::UnitY()) *
                                   Eigen::Vector3d(0.0, 0.0, turn_rate_) +
                               Eigen::Vector3d(0.0, stimulus_.Rate(t), 0.0);
  const Eigen::Vector3d force = r.transpose() * Eigen::Vector3d(0.0, 0.0, bno055::kStandardGravity);
  chip_.Step(now, {.angular_velocity_rad_s = {rate.x(), rate.y(), rate.z()},
                   .specific_force_m_s2 = {force.x(), force.y(), force.z()},
                   .magnetic_field_ut = {field.x(), field.y(), field.z()}});
  std::array<std::uint8_t, bno055::kBurstSize> burst{};
  std::uint8_t sys_status = 0;
  if (chip_.Read(now, bno055::kBurstFirst, burst) != bno055::UartStatus::kWriteSuccess ||
      chip_.Read(now, bno055::kSysStatus, {&sys_status, 1}) != bno055::UartStatus::kWriteSuccess) {
    entry = last_entry_;  // busy switching modes: nothing new
    entry.status = kStatusStale;
    return;
  }
  entry.acc = Triple(burst, bno055::kAccData);
  entry.gyr = Triple(burst, bno055::kGyrData);
  entry.mag = Triple(burst, bno055::kMagData);
  for (std::size_t i = 0; i < 4; ++i) {
    entry.quat[i] = bno055::ReadInt16(burst, bno055::kQuaData - bno055::kBurstFirst + 2 * i);
  }
  entry.calib_stat = burst[bno055::kCalibStat - bno055::kBurstFirst];
  entry.sys_status = sys_status;
  entry.status = entry.mag != last_entry_.mag ? kStatusMagNew : 0;
  last_entry_ = entry;
}

}  // namespace plexus::hand::hub
