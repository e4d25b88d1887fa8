// File: hand/bno055/bno055_model.cpp
#include "hand/bno055/bno055_model.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace plexus::hand::bno055 {
namespace {

// Page-1 sensor configurations at power-on and as fusion modes force them (datasheet Table
// 4-2): accelerometer 4 g, 62.5 Hz; magnetometer 20 Hz; gyroscope 2000 dps, 32 Hz.
constexpr std::uint8_t kAccConfigDefault = 0x0D;
constexpr std::uint8_t kMagConfigDefault = 0x6D;
constexpr std::uint8_t kGyrConfig0Default = 0x38;
// At rest: the gyroscope below 3 dps and the accelerometer's norm within 0.5 m/s^2 of g.
constexpr double kRestRate = 0.05;
constexpr double kRestForce = 0.5;
constexpr double kGyrRestSeconds = 2.0;
constexpr double kFaceRestSeconds = 0.5;
constexpr double kDt = 0.01;

Eigen::Vector3d Vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

std::uint8_t Level(unsigned seen_bits) {
  return static_cast<std::uint8_t>(std::min(3, std::popcount(seen_bits) / 2));
}

}  // namespace

Bno055Model::Bno055Model(const ModelOptions& options)
    : options_(options),
      random_(options.seed),
      filter_({.kp = options.fusion_kp, .ki = options.fusion_ki, .use_magnetometer = true}) {
  if (std::all_of(options_.unique_id.begin(), options_.unique_id.end(),
                  [](std::uint8_t b) { return b == 0; })) {
    for (std::uint8_t& byte : options_.unique_id) byte = static_cast<std::uint8_t>(random_());
  }
  PowerOn(Time{0});
}

void Bno055Model::PowerOn(Time now) {
  for (auto& page : registers_) page.fill(0);
  auto& p0 = registers_[0];
  p0[kChipId] = options_.chip_id;
  p0[kAccId] = kAccIdValue;
  p0[kMagId] = kMagIdValue;
  p0[kGyrId] = kGyrIdValue;
  p0[kSwRevIdLsb] = static_cast<std::uint8_t>(options_.sw_rev & 0xFF);
  p0[kSwRevIdLsb + 1] = static_cast<std::uint8_t>(options_.sw_rev >> 8);
  p0[kBlRevId] = 0x15;
  p0[kStResult] = options_.self_test;
  const bool failed = options_.self_test != kSelfTestAllPassed;
  p0[kSysStatus] =
      static_cast<std::uint8_t>(failed ? SystemStatus::kSystemError : SystemStatus::kIdle);
  p0[kSysErr] =
      static_cast<std::uint8_t>(failed ? SystemError::kSelfTestFailed : SystemError::kNone);
  p0[kUnitSel] = 0x80;  // the datasheet's default: Android orientation, m/s^2, dps, degrees
  p0[kTempSource] = 0x02;
  p0[kAxisMapConfig] = kPlacements[1].config;
  p0[kAxisMapSign] = kPlacements[1].sign;
  auto& p1 = registers_[1];
  p1[kPageId] = 1;
  p1[kAccConfig] = kAccConfigDefault;
  p1[kMagConfig] = kMagConfigDefault;
  p1[kGyrConfig0] = kGyrConfig0Default;
  std::copy(options_.unique_id.begin(), options_.unique_id.end(), p1.begin() + kUniqueId);
  page_ = 0;
  mode_ = pending_mode_ = OperatingMode::kConfig;
  switch_done_ = now;
  boot_done_ = now + kBootTime;
  next_tick_ = boot_done_;
  calibration_ = {};
  active_ = {};
  rest_s_ = 0.0;
  gyr_rest_sum_ = {};
  faces_ = octants_ = 0;
  filter_started_ = false;
}

void Bno055Model::Settle(Time now) {
  if (mode_ == pending_mode_ || now < switch_done_) return;
  mode_ = pending_mode_;
  ticks_ = 0;  // the magnetometer's first sample comes with the mode's first tick
  registers_[0][kOprMode] = static_cast<std::uint8_t>(mode_);
  const bool failed = options_.self_test != kSelfTestAllPassed;
  registers_[0][kSysStatus] =
      static_cast<std::uint8_t>(failed                            ? SystemStatus::kSystemError
                                : mode_ == OperatingMode::kConfig ? SystemStatus::kIdle
                                : IsFusion(mode_)                 ? SystemStatus::kFusionRunning
                                                  : SystemStatus::kRunningWithoutFusion);
  if (mode_ == OperatingMode::kConfig) {
    std::fill(registers_[0].begin() + kBurstFirst, registers_[0].begin() + kBurstFirst + kBurstSize,
              0);
  }
  if (IsFusion(mode_)) {
    registers_[1][kAccConfig] = kAccConfigDefault;
    registers_[1][kMagConfig] = kMagConfigDefault;
    registers_[1][kGyrConfig0] = kGyrConfig0Default;
    filter_started_ = false;
  }
}

void Bno055Model::Step(Time now, const Truth& truth) {
  // Not stepped for a second (or never since a PowerOn at another time base): the samples missed
  // are skipped, not made up.
  if (now - next_tick_ > std::chrono::seconds(1)) next_tick_ = now;
  while (next_tick_ <= now) {
    Settle(next_tick_);
    Tick(truth);
    next_tick_ += kSamplePeriod;
  }
  Settle(now);
}

std::array<double, 3> Bno055Model::Noisy(const std::array<double, 3>& truth,
                                         const std::array<double, 3>& bias, double sigma) {
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) out[i] = truth[i] + bias[i] + sigma * normal_(random_);
  return out;
}

void Bno055Model::Tick(const Truth& truth) {
  // Drawn in every mode, so that a seed gives the same noise whatever the host does.
  const std::array<double, 3> acc =
      Noisy(truth.specific_force_m_s2, options_.acc_bias_m_s2, options_.acc_noise_m_s2);
  const std::array<double, 3> gyr =
      Noisy(truth.angular_velocity_rad_s, options_.gyr_bias_rad_s, options_.gyr_noise_rad_s);
  const std::array<double, 3> mag =
      Noisy(truth.magnetic_field_ut, options_.mag_bias_ut, options_.mag_noise_ut);
  const bool mag_new = ticks_ % kMagDecimation == 0;
  ++ticks_;
  if (mode_ == OperatingMode::kConfig ||
      registers_[0][kPwrMode] == static_cast<std::uint8_t>(PowerMode::kSuspend)) {
    return;
  }
  const AxisRemap remap{registers_[0][kAxisMapConfig], registers_[0][kAxisMapSign]};
  if (mag_new) mag_held_ = ApplyRemap(remap, mag);
  const std::array<double, 3> acc_out = ApplyRemap(remap, acc);
  const std::array<double, 3> gyr_out = ApplyRemap(remap, gyr);
  if (IsFusion(mode_)) Learn(acc_out, gyr_out, mag_held_, mag_new);
  WriteOutputs(acc_out, gyr_out, mag_held_);
}

void Bno055Model::Learn(const std::array<double, 3>& acc, const std::array<double, 3>& gyr,
                        const std::array<double, 3>& mag, bool mag_new) {
  const SensorsOn on = SensorsOf(mode_);
  const bool rest =
      Vec(gyr).norm() < kRestRate && std::abs(Vec(acc).norm() - kStandardGravity) < kRestForce;
  if (!rest) {
    rest_s_ = 0.0;
    gyr_rest_sum_ = {};
  } else {
    rest_s_ += kDt;
    for (int i = 0; i < 3; ++i) gyr_rest_sum_[i] += gyr[i];
  }
  // Gyroscope: 2 s at rest, its offset the mean rate over them.
  if (on.gyr && rest) {
    const auto level = static_cast<std::uint8_t>(
        std::min(3.0, std::floor(3.0 * rest_s_ / kGyrRestSeconds + 1e-9)));
    if (level == 3 && calibration_.gyroscope < 3) {
      const double lsb_per_rad_s = kGyrLsbPerDps * 180.0 / std::numbers::pi;
      for (int i = 0; i < 3; ++i) {
        active_.gyr[i] = Quantize(gyr_rest_sum_[i] / (rest_s_ / kDt) * lsb_per_rad_s);
      }
    }
    calibration_.gyroscope = std::max(calibration_.gyroscope, level);
  }
  // Accelerometer: each of the six faces up at rest for 0.5 s; at three, its bias (the stand-in
  // for Bosch's fit).
  if (on.acc && rest && rest_s_ >= kFaceRestSeconds) {
    int axis = 0;
    for (int i = 1; i < 3; ++i) {
      if (std::abs(acc[i]) > std::abs(acc[axis])) axis = i;
    }
    faces_ |= 1u << (2 * axis + (acc[axis] < 0 ? 1 : 0));
    const std::uint8_t level = Level(faces_);
    if (level == 3 && calibration_.accelerometer < 3) active_.acc = TrueOffsets().acc;
    calibration_.accelerometer = level;
  }
  // Magnetometer: the field seen in six of the eight octants; at three, its hard iron.
  if (on.mag && mag_new) {
    octants_ |= 1u << ((mag[0] < 0 ? 1 : 0) | (mag[1] < 0 ? 2 : 0) | (mag[2] < 0 ? 4 : 0));
    const std::uint8_t level = Level(octants_);
    if (level == 3 && calibration_.magnetometer < 3) active_.mag = TrueOffsets().mag;
    calibration_.magnetometer = std::max(calibration_.magnetometer, level);
  }
  calibration_.system =
      on.mag ? std::min(calibration_.gyroscope, calibration_.magnetometer) : calibration_.gyroscope;
  SetOffsetRegisters();
}

CalibrationOffsets Bno055Model::TrueOffsets() const {
  const AxisRemap remap{registers_[0][kAxisMapConfig], registers_[0][kAxisMapSign]};
  const std::array<double, 3> acc = ApplyRemap(remap, options_.acc_bias_m_s2);
  const std::array<double, 3> mag = ApplyRemap(remap, options_.mag_bias_ut);
  const std::array<double, 3> gyr = ApplyRemap(remap, options_.gyr_bias_rad_s);
  const double acc_lsb =
      (registers_[0][kUnitSel] & kUnitAccMg) != 0 ? 1000.0 / kStandardGravity : kAccLsbPerMs2;
  const double gyr_lsb_per_rad_s = kGyrLsbPerDps * 180.0 / std::numbers::pi;
  CalibrationOffsets offsets = active_;  // the radii as they are
  for (std::size_t i = 0; i < 3; ++i) {
    offsets.acc[i] = Quantize(acc[i] * acc_lsb);
    offsets.mag[i] = Quantize(mag[i] * kMagLsbPerUt);
    offsets.gyr[i] = Quantize(gyr[i] * gyr_lsb_per_rad_s);
  }
  return offsets;
}

UartStatus WriteHostConfiguration(Bno055Model& chip, Bno055Model::Time now, bool restore) {
  const std::uint8_t unit_sel = kUnitSelDriver;
  const UartStatus status = chip.Write(now, kUnitSel, {&unit_sel, 1});
  if (status != UartStatus::kWriteSuccess || !restore) return status;
  return chip.Write(now, kAccOffset, EncodeOffsets(chip.TrueOffsets()));
}

void Bno055Model::SetOffsetRegisters() {
  const auto block = EncodeOffsets(active_);
  std::copy(block.begin(), block.end(), registers_[0].begin() + kAccOffset);
}

void Bno055Model::WriteOutputs(const std::array<double, 3>& acc, const std::array<double, 3>& gyr,
                               const std::array<double, 3>& mag) {
  auto& p0 = registers_[0];
  const SensorsOn on = SensorsOf(mode_);
  const bool fusion = IsFusion(mode_);
  const std::uint8_t unit_sel = p0[kUnitSel];
  const Scales scales =
      ScalesFor(unit_sel, GyrLsbPerDps(options_.sw_rev, mode_, registers_[1][kGyrConfig0]));
  const double gyr_offset_lsb_per_rad_s = kGyrLsbPerDps * 180.0 / std::numbers::pi;
  std::array<double, 3> acc_c = acc, gyr_c = gyr, mag_c = mag;
  if (fusion) {  // offset-compensated data
    for (int i = 0; i < 3; ++i) {
      acc_c[i] -= active_.acc[i] / scales.acc_lsb_per_m_s2;
      gyr_c[i] -= active_.gyr[i] / gyr_offset_lsb_per_rad_s;
      mag_c[i] -= active_.mag[i] / kMagLsbPerUt;
    }
  }
  const std::span<std::uint8_t> regs(p0);
  for (std::size_t i = 0; i < 3; ++i) {
    WriteInt16(regs, kAccData + 2 * i, on.acc ? Quantize(acc_c[i] * scales.acc_lsb_per_m_s2) : 0);
    WriteInt16(regs, kMagData + 2 * i, on.mag ? Quantize(mag_c[i] * kMagLsbPerUt) : 0);
    WriteInt16(regs, kGyrData + 2 * i, on.gyr ? Quantize(gyr_c[i] * scales.gyr_lsb_per_rad_s) : 0);
  }
  p0[kTemp] = 25;
  if (!fusion) {
    std::fill(p0.begin() + kEulData, p0.begin() + kTemp, 0);
    p0[kCalibStat] = 0;
    return;
  }
  orientation::ImuSample sample;
  sample.acc_m_s2 = Vec(acc_c);
  sample.gyr_rad_s = on.gyr ? Vec(gyr_c) : Eigen::Vector3d::Zero();
  sample.mag = Vec(mag_c);
  sample.has_mag = on.mag;
  if (!filter_started_) {
    filter_.Initialize(sample);
    filter_started_ = true;
  } else {
    filter_.Update(sample, kDt);
  }
  const Eigen::Quaterniond q = filter_.Orientation();
  const double quat[4] = {q.w(), q.x(), q.y(), q.z()};
  for (std::size_t i = 0; i < 4; ++i)
    WriteInt16(regs, kQuaData + 2 * i, Quantize(quat[i] * kQuaLsb));
  // Heading (yaw about up, 0 ... 2 pi), roll (about x), pitch (about y): Z-Y-X angles.
  const Eigen::Matrix3d r = q.toRotationMatrix();
  double heading = std::atan2(r(1, 0), r(0, 0));
  if (heading < 0) heading += 2.0 * std::numbers::pi;
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double euler[3] = {heading, roll, pitch};
  for (std::size_t i = 0; i < 3; ++i) {
    WriteInt16(regs, kEulData + 2 * i, Quantize(euler[i] * scales.eul_lsb_per_rad));
  }
  // Gravity in the sensor frame (up as the accelerometer reads it), and what remains.
  const Eigen::Vector3d gravity = q.conjugate() * Eigen::Vector3d(0.0, 0.0, kStandardGravity);
  for (std::size_t i = 0; i < 3; ++i) {
    WriteInt16(regs, kGrvData + 2 * i, Quantize(gravity[i] * scales.acc_lsb_per_m_s2));
    WriteInt16(regs, kLiaData + 2 * i, Quantize((acc_c[i] - gravity[i]) * scales.acc_lsb_per_m_s2));
  }
  p0[kCalibStat] = EncodeCalibStat(calibration_);
}

UartStatus Bno055Model::Read(Time now, std::uint8_t reg, std::span<std::uint8_t> out) {
  Settle(now);
  if (out.empty()) return UartStatus::kMinLengthError;
  if (out.size() > kMaxTransfer) return UartStatus::kMaxLengthError;
  if (reg + out.size() > registers_[page_].size()) return UartStatus::kRegmapInvalidAddress;
  if (now < switch_done_) return UartStatus::kReadFail;  // busy switching modes
  std::copy_n(registers_[page_].begin() + reg, out.size(), out.begin());
  // PAGE_ID reads the page on both pages.
  if (reg <= kPageId && reg + out.size() > kPageId) out[kPageId - reg] = page_;
  return UartStatus::kWriteSuccess;
}

UartStatus Bno055Model::Writable(std::uint8_t page, std::uint8_t reg, bool config) {
  if (reg == kPageId) return UartStatus::kWriteSuccess;
  if (page == 0) {
    if (reg == kOprMode || reg == kSysTrigger) return UartStatus::kWriteSuccess;
    if (reg < kUnitSel || reg == 0x3C || reg >= kPage0End) {
      return reg >= kPage0End || reg == 0x3C ? UartStatus::kRegmapInvalidAddress
                                             : UartStatus::kRegmapWriteDisabled;
    }
  } else {
    if (reg >= kUniqueId) {
      return reg < kUniqueId + kUniqueIdSize ? UartStatus::kRegmapWriteDisabled
                                             : UartStatus::kRegmapInvalidAddress;
    }
    if (reg < kAccConfig || reg > 0x1F) return UartStatus::kRegmapInvalidAddress;
  }
  return config ? UartStatus::kWriteSuccess : UartStatus::kRegmapWriteDisabled;
}

UartStatus Bno055Model::Write(Time now, std::uint8_t reg, std::span<const std::uint8_t> data) {
  Settle(now);
  if (data.empty()) return UartStatus::kMinLengthError;
  if (data.size() > kMaxTransfer) return UartStatus::kMaxLengthError;
  if (reg + data.size() > registers_[page_].size()) return UartStatus::kRegmapInvalidAddress;
  if (now < switch_done_) return UartStatus::kWriteFail;  // busy switching modes
  const bool config = mode_ == OperatingMode::kConfig;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const UartStatus status = Writable(page_, static_cast<std::uint8_t>(reg + i), config);
    if (status != UartStatus::kWriteSuccess) return status;  // nothing written
  }
  const std::uint8_t page = page_;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const UartStatus status = WriteByte(page, static_cast<std::uint8_t>(reg + i), data[i], now);
    if (status != UartStatus::kWriteSuccess || !Responsive(now)) return status;
  }
  return UartStatus::kWriteSuccess;
}

UartStatus Bno055Model::WriteByte(std::uint8_t page, std::uint8_t reg, std::uint8_t value,
                                  Time now) {
  if (reg == kPageId) {
    if (value > 1) return UartStatus::kWriteFail;
    page_ = value;
    return UartStatus::kWriteSuccess;
  }
  if (page == 1) {
    registers_[1][reg] = value;
    return UartStatus::kWriteSuccess;
  }
  auto& p0 = registers_[0];
  switch (reg) {
    case kOprMode: {
      const std::optional<OperatingMode> mode = ModeFromRegister(value);
      if (!mode || (value & 0xF0) != 0) {
        p0[kSysErr] = static_cast<std::uint8_t>(SystemError::kRegisterValueOutOfRange);
        return UartStatus::kWriteFail;
      }
      if (*mode == mode_) return UartStatus::kWriteSuccess;
      pending_mode_ = *mode;
      switch_done_ = now + (mode_ == OperatingMode::kConfig ? kSwitchFromConfig : kSwitchToConfig);
      return UartStatus::kWriteSuccess;
    }
    case kSysTrigger:
      if ((value & kTriggerResetSystem) != 0) {
        PowerOn(now);
        return UartStatus::kWriteSuccess;
      }
      if ((value & kTriggerSelfTest) != 0 && mode_ == OperatingMode::kConfig) {
        p0[kStResult] = options_.self_test;
      }
      p0[kSysTrigger] = value & kTriggerExternalClock;
      return UartStatus::kWriteSuccess;
    case kAxisMapConfig:
      // The chip keeps its previous map when an axis would be used twice.
      if (IsValidAxisMapConfig(value)) p0[reg] = value;
      return UartStatus::kWriteSuccess;
    case kAxisMapSign:
      p0[reg] = value & 0x07;
      return UartStatus::kWriteSuccess;
    default:
      break;
  }
  p0[reg] = value;
  // An offset or radius takes effect when its MSB is written.
  if (reg >= kAccOffset && reg < kAccOffset + kOffsetBlockSize && (reg - kAccOffset) % 2 == 1) {
    const std::int16_t written = ReadInt16(p0, reg - 1u);
    const std::size_t field = (reg - kAccOffset) / 2;  // 0-2 acc, 3-5 mag, 6-8 gyr, 9-10 radii
    if (field < 3) {
      active_.acc[field] = written;
    } else if (field < 6) {
      active_.mag[field - 3] = written;
    } else if (field < 9) {
      active_.gyr[field - 6] = written;
    } else if (field == 9) {
      active_.acc_radius = written;
    } else {
      active_.mag_radius = written;
    }
  }
  return UartStatus::kWriteSuccess;
}

}  // namespace plexus::hand::bno055
