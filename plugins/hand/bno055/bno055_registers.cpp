// File: hand/bno055/bno055_registers.cpp
#include "hand/bno055/bno055_registers.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace plexus::hand::bno055 {
namespace {

std::string Hex(std::uint8_t value) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", value);
  return text;
}

}  // namespace

std::optional<OperatingMode> ModeFromRegister(std::uint8_t value) {
  if ((value & 0x0F) > static_cast<std::uint8_t>(OperatingMode::kNdof)) return std::nullopt;
  return static_cast<OperatingMode>(value & 0x0F);
}

std::string ModeName(std::uint8_t value) {
  static constexpr std::array<std::string_view, 13> kNames = {
      "CONFIG", "ACCONLY", "MAGONLY", "GYROONLY", "ACCMAG",       "ACCGYRO", "MAGGYRO",
      "AMG",    "IMU",     "COMPASS", "M4G",      "NDOF_FMC_OFF", "NDOF"};
  if (!ModeFromRegister(value)) return Hex(value) + " (not a mode)";
  return std::string(kNames[value & 0x0F]);
}

SensorsOn SensorsOf(OperatingMode mode) {
  switch (mode) {
    case OperatingMode::kConfig:
      return {};
    case OperatingMode::kAccOnly:
      return {.acc = true};
    case OperatingMode::kMagOnly:
      return {.mag = true};
    case OperatingMode::kGyroOnly:
      return {.gyr = true};
    case OperatingMode::kAccMag:
    case OperatingMode::kCompass:
    case OperatingMode::kM4g:
      return {.acc = true, .mag = true};
    case OperatingMode::kAccGyro:
    case OperatingMode::kImu:
      return {.acc = true, .gyr = true};
    case OperatingMode::kMagGyro:
      return {.mag = true, .gyr = true};
    case OperatingMode::kAmg:
    case OperatingMode::kNdofFmcOff:
    case OperatingMode::kNdof:
      return {.acc = true, .mag = true, .gyr = true};
  }
  return {};
}

std::string FailedSelfTests(std::uint8_t st_result) {
  static constexpr std::array<std::string_view, 4> kParts = {"accelerometer", "magnetometer",
                                                             "gyroscope", "MCU"};
  std::string failed;
  for (std::size_t bit = 0; bit < kParts.size(); ++bit) {
    if ((st_result & (1u << bit)) != 0) continue;
    if (!failed.empty()) failed += ", ";
    failed += kParts[bit];
  }
  return failed;
}

std::string SystemStatusName(std::uint8_t value) {
  static constexpr std::array<std::string_view, 7> kNames = {"idle",
                                                             "system error",
                                                             "initializing peripherals",
                                                             "system initialization",
                                                             "executing self-test",
                                                             "fusion running",
                                                             "running without fusion"};
  if (value >= kNames.size()) return "unknown status " + Hex(value);
  return std::string(kNames[value]);
}

std::string SystemErrorName(std::uint8_t value) {
  static constexpr std::array<std::string_view, 11> kNames = {
      "no error",
      "peripheral initialization error",
      "system initialization error",
      "self-test failed",
      "register map value out of range",
      "register map address out of range",
      "register map write error",
      "low-power mode not available for the selected operating mode",
      "accelerometer power mode not available",
      "fusion algorithm configuration error",
      "sensor configuration error"};
  if (value >= kNames.size()) return "unknown error " + Hex(value);
  return std::string(kNames[value]);
}

CalibrationStat DecodeCalibStat(std::uint8_t value) {
  return {.system = static_cast<std::uint8_t>((value >> 6) & 3),
          .gyroscope = static_cast<std::uint8_t>((value >> 4) & 3),
          .accelerometer = static_cast<std::uint8_t>((value >> 2) & 3),
          .magnetometer = static_cast<std::uint8_t>(value & 3)};
}

std::uint8_t EncodeCalibStat(const CalibrationStat& stat) {
  return static_cast<std::uint8_t>(((stat.system & 3) << 6) | ((stat.gyroscope & 3) << 4) |
                                   ((stat.accelerometer & 3) << 2) | (stat.magnetometer & 3));
}

bool IsValidAxisMapConfig(std::uint8_t config) {
  unsigned used = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const unsigned source = (config >> (2 * axis)) & 3u;
    if (source == 3 || (used & (1u << source)) != 0) return false;
    used |= 1u << source;
  }
  return (config & 0xC0) == 0;
}

std::array<double, 3> ApplyRemap(const AxisRemap& remap, const std::array<double, 3>& chip) {
  std::array<double, 3> out{};
  for (int axis = 0; axis < 3; ++axis) {
    const double value = chip[(remap.config >> (2 * axis)) & 3u];
    const bool negate = (remap.sign & (4u >> axis)) != 0;
    out[axis] = negate ? -value : value;
  }
  return out;
}

std::int16_t ReadInt16(std::span<const std::uint8_t> bytes, std::size_t at) {
  return static_cast<std::int16_t>(bytes[at] | (bytes[at + 1] << 8));
}

void WriteInt16(std::span<std::uint8_t> bytes, std::size_t at, std::int16_t value) {
  const auto bits = static_cast<std::uint16_t>(value);
  bytes[at] = static_cast<std::uint8_t>(bits & 0xFF);
  bytes[at + 1] = static_cast<std::uint8_t>(bits >> 8);
}

std::int16_t Quantize(double lsb) {
  if (!std::isfinite(lsb)) return 0;
  const double rounded = std::round(lsb);
  if (rounded >= std::numeric_limits<std::int16_t>::max()) {
    return std::numeric_limits<std::int16_t>::max();
  }
  if (rounded <= std::numeric_limits<std::int16_t>::min()) {
    return std::numeric_limits<std::int16_t>::min();
  }
  return static_cast<std::int16_t>(rounded);
}

std::array<std::uint8_t, kOffsetBlockSize> EncodeOffsets(const CalibrationOffsets& offsets) {
  std::array<std::uint8_t, kOffsetBlockSize> bytes{};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    WriteInt16(bytes, 2 * axis, offsets.acc[axis]);
    WriteInt16(bytes, 6 + 2 * axis, offsets.mag[axis]);
    WriteInt16(bytes, 12 + 2 * axis, offsets.gyr[axis]);
  }
  WriteInt16(bytes, 18, offsets.acc_radius);
  WriteInt16(bytes, 20, offsets.mag_radius);
  return bytes;
}

CalibrationOffsets DecodeOffsets(std::span<const std::uint8_t, kOffsetBlockSize> bytes) {
  CalibrationOffsets offsets;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    offsets.acc[axis] = ReadInt16(bytes, 2 * axis);
    offsets.mag[axis] = ReadInt16(bytes, 6 + 2 * axis);
    offsets.gyr[axis] = ReadInt16(bytes, 12 + 2 * axis);
  }
  offsets.acc_radius = ReadInt16(bytes, 18);
  offsets.mag_radius = ReadInt16(bytes, 20);
  return offsets;
}

double GyrLsbPerDps(std::uint16_t sw_rev, OperatingMode mode, std::uint8_t gyr_config0) {
  const std::size_t range = gyr_config0 & 7u;
  if (IsFusion(mode) || sw_rev != kSwRevQuirky || range >= kGyrRangesDps.size()) {
    return kGyrLsbPerDps;
  }
  return 32768.0 / kGyrRangesDps[range];
}

Scales ScalesFor(std::uint8_t unit_sel, double gyr_lsb_per_dps) {
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  Scales scales;
  scales.acc_lsb_per_m_s2 =
      (unit_sel & kUnitAccMg) != 0 ? kAccLsbPerMg * 1000.0 / kStandardGravity : kAccLsbPerMs2;
  // In rps the datasheet's 900 LSB per rad/s stands for 16 LSB/dps (16 * 57.3 = 916.7); a
  // range-scaled gyroscope scales both alike.
  scales.gyr_lsb_per_rad_s = (unit_sel & kUnitGyrRps) != 0
                                 ? kGyrLsbPerRps * gyr_lsb_per_dps / kGyrLsbPerDps
                                 : gyr_lsb_per_dps * kDegPerRad;
  scales.eul_lsb_per_rad =
      (unit_sel & kUnitEulRad) != 0 ? kEulLsbPerRad : kEulLsbPerDeg * kDegPerRad;
  scales.fahrenheit = (unit_sel & kUnitTempF) != 0;
  return scales;
}

Reading DecodeBurst(std::span<const std::uint8_t, kBurstSize> bytes, const Scales& scales) {
  const auto at = [&](std::uint8_t reg, std::size_t axis) {
    return static_cast<double>(ReadInt16(bytes, reg - kBurstFirst + 2 * axis));
  };
  Reading reading;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    reading.specific_force_m_s2[axis] = at(kAccData, axis) / scales.acc_lsb_per_m_s2;
    reading.magnetic_field_ut[axis] = at(kMagData, axis) / kMagLsbPerUt;
    reading.angular_velocity_rad_s[axis] = at(kGyrData, axis) / scales.gyr_lsb_per_rad_s;
    reading.euler_rad[axis] = at(kEulData, axis) / scales.eul_lsb_per_rad;
    reading.linear_acceleration_m_s2[axis] = at(kLiaData, axis) / scales.acc_lsb_per_m_s2;
    reading.gravity_m_s2[axis] = at(kGrvData, axis) / scales.acc_lsb_per_m_s2;
  }
  for (std::size_t i = 0; i < 4; ++i) reading.quaternion[i] = at(kQuaData, i) / kQuaLsb;
  const double temp = static_cast<std::int8_t>(bytes[kTemp - kBurstFirst]);
  // 1 degree F = 2 LSB, so a Fahrenheit reading is converted back to Celsius.
  reading.temperature_c = scales.fahrenheit ? (temp / 2.0 - 32.0) / 1.8 : temp;
  reading.calibration = DecodeCalibStat(bytes[kCalibStat - kBurstFirst]);
  return reading;
}

}  // namespace plexus::hand::bno055
