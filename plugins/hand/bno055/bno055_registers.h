// File: hand/bno055/bno055_registers.h
//
// The Bosch BNO055's register map as a driver and a simulated chip need it (datasheet
// BST-BNO055-DS000-14, §4.2-4.3; README.md lists every table with its source): addresses of
// page 0 and page 1, the values of the mode, unit and status registers with their names, the axis
// remap and the datasheet's placements P0-P7, the 22-byte calibration offset block, the mode-switch
// and reset delays, the LSB scale of every data register, and the decoding of the 0x08..0x35
// burst (all data and CALIB_STAT) into SI units. No I/O.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace plexus::hand::bno055 {

// ---- Page 0 (PAGE_ID = 0). ----
inline constexpr std::uint8_t kChipId = 0x00;  // reads kChipIdValue
inline constexpr std::uint8_t kAccId = 0x01;
inline constexpr std::uint8_t kMagId = 0x02;
inline constexpr std::uint8_t kGyrId = 0x03;
inline constexpr std::uint8_t kSwRevIdLsb = 0x04;  // SW_REV_ID LSB, MSB at 0x05
inline constexpr std::uint8_t kBlRevId = 0x06;
inline constexpr std::uint8_t kPageId = 0x07;   // both pages, writable in any mode
inline constexpr std::uint8_t kAccData = 0x08;  // X, Y, Z, int16 little-endian each
inline constexpr std::uint8_t kMagData = 0x0E;
inline constexpr std::uint8_t kGyrData = 0x14;
inline constexpr std::uint8_t kEulData = 0x1A;    // heading, roll, pitch (fusion modes)
inline constexpr std::uint8_t kQuaData = 0x20;    // w, x, y, z (fusion modes)
inline constexpr std::uint8_t kLiaData = 0x28;    // linear acceleration (fusion modes)
inline constexpr std::uint8_t kGrvData = 0x2E;    // gravity (fusion modes)
inline constexpr std::uint8_t kTemp = 0x34;       // int8
inline constexpr std::uint8_t kCalibStat = 0x35;  // SYS 7:6, GYR 5:4, ACC 3:2, MAG 1:0
inline constexpr std::uint8_t kStResult = 0x36;
inline constexpr std::uint8_t kIntSta = 0x37;
inline constexpr std::uint8_t kSysClkStatus = 0x38;
inline constexpr std::uint8_t kSysStatus = 0x39;
inline constexpr std::uint8_t kSysErr = 0x3A;
inline constexpr std::uint8_t kUnitSel = 0x3B;
inline constexpr std::uint8_t kOprMode = 0x3D;  // writable in any mode
inline constexpr std::uint8_t kPwrMode = 0x3E;
inline constexpr std::uint8_t kSysTrigger = 0x3F;
inline constexpr std::uint8_t kTempSource = 0x40;
inline constexpr std::uint8_t kAxisMapConfig = 0x41;
inline constexpr std::uint8_t kAxisMapSign = 0x42;
inline constexpr std::uint8_t kSicMatrix = 0x43;  // 9 int16, to 0x54
inline constexpr std::uint8_t kAccOffset = 0x55;  // the calibration block's first byte
inline constexpr std::uint8_t kMagOffset = 0x5B;
inline constexpr std::uint8_t kGyrOffset = 0x61;
inline constexpr std::uint8_t kAccRadius = 0x67;
inline constexpr std::uint8_t kMagRadius = 0x69;  // its MSB, 0x6A, is the block's last byte
inline constexpr std::uint8_t kPage0End = 0x6B;   // one past the last register of page 0

// ---- Page 1 (PAGE_ID = 1). ----
inline constexpr std::uint8_t kAccConfig = 0x08;   // range 1:0 (2/4/8/16 g), bandwidth 4:2
inline constexpr std::uint8_t kMagConfig = 0x09;   // output rate 2:0
inline constexpr std::uint8_t kGyrConfig0 = 0x0A;  // range 2:0 (kGyrRangesDps), bandwidth 5:3
inline constexpr std::uint8_t kGyrConfig1 = 0x0B;  // power mode
inline constexpr std::uint8_t kUniqueId = 0x50;    // 16 bytes, read-only
inline constexpr std::size_t kUniqueIdSize = 16;

// Identification values (datasheet Table 4-2 defaults).
inline constexpr std::uint8_t kChipIdValue = 0xA0;
inline constexpr std::uint8_t kAccIdValue = 0xFB;
inline constexpr std::uint8_t kMagIdValue = 0x32;
inline constexpr std::uint8_t kGyrIdValue = 0x0F;
// The firmware the Linux driver was tested with, and whose AMG gyroscope scale follows the range.
inline constexpr std::uint16_t kSwRevQuirky = 0x0311;

// ---- OPR_MODE (low nibble). ----
enum class OperatingMode : std::uint8_t {
  kConfig = 0x0,
  kAccOnly = 0x1,
  kMagOnly = 0x2,
  kGyroOnly = 0x3,
  kAccMag = 0x4,
  kAccGyro = 0x5,
  kMagGyro = 0x6,
  kAmg = 0x7,
  kImu = 0x8,
  kCompass = 0x9,
  kM4g = 0xA,
  kNdofFmcOff = 0xB,
  kNdof = 0xC,
};
// Fusion modes run Bosch's algorithm: the quaternion, Euler, LIA and GRV registers and
// CALIB_STAT carry data, and the page-1 sensor configurations are the chip's, not the host's.
constexpr bool IsFusion(OperatingMode mode) { return mode >= OperatingMode::kImu; }
// The mode of an OPR_MODE value, or none for 0x0D..0x0F.
std::optional<OperatingMode> ModeFromRegister(std::uint8_t value);
// "NDOF", "AMG", ...; "0x0D (not a mode)" for values that are not.
std::string ModeName(std::uint8_t value);
// Which sensors a mode samples.
struct SensorsOn {
  bool acc = false;
  bool mag = false;
  bool gyr = false;
};
SensorsOn SensorsOf(OperatingMode mode);

// ---- PWR_MODE. ----
enum class PowerMode : std::uint8_t { kNormal = 0, kLowPower = 1, kSuspend = 2 };

// ---- UNIT_SEL bits (0: the first unit). ----
inline constexpr std::uint8_t kUnitAccMg = 0x01;    // 0: m/s^2
inline constexpr std::uint8_t kUnitGyrRps = 0x02;   // 0: dps
inline constexpr std::uint8_t kUnitEulRad = 0x04;   // 0: degrees
inline constexpr std::uint8_t kUnitTempF = 0x10;    // 0: Celsius
inline constexpr std::uint8_t kUnitAndroid = 0x80;  // 0: Windows orientation format
// What the driver writes: m/s^2, dps, degrees, Celsius, Windows (README.md, "Choices").
inline constexpr std::uint8_t kUnitSelDriver = 0x00;

// ---- SYS_TRIGGER bits. ----
inline constexpr std::uint8_t kTriggerSelfTest = 0x01;
inline constexpr std::uint8_t kTriggerResetSystem = 0x20;
inline constexpr std::uint8_t kTriggerExternalClock = 0x80;

// ---- ST_RESULT bits (1: passed). ----
inline constexpr std::uint8_t kSelfTestAcc = 0x01;
inline constexpr std::uint8_t kSelfTestMag = 0x02;
inline constexpr std::uint8_t kSelfTestGyr = 0x04;
inline constexpr std::uint8_t kSelfTestMcu = 0x08;
inline constexpr std::uint8_t kSelfTestAllPassed = 0x0F;
// "accelerometer, MCU" for the tests failed in a ST_RESULT value; "" when all passed.
std::string FailedSelfTests(std::uint8_t st_result);

// ---- SYS_STATUS and SYS_ERR. ----
enum class SystemStatus : std::uint8_t {
  kIdle = 0,
  kSystemError = 1,
  kInitializingPeripherals = 2,
  kSystemInitialization = 3,
  kExecutingSelfTest = 4,
  kFusionRunning = 5,
  kRunningWithoutFusion = 6,
};
enum class SystemError : std::uint8_t {
  kNone = 0,
  kPeripheralInit = 1,
  kSystemInit = 2,
  kSelfTestFailed = 3,
  kRegisterValueOutOfRange = 4,
  kRegisterAddressOutOfRange = 5,
  kRegisterWrite = 6,
  kLowPowerNotAvailable = 7,
  kAccPowerModeNotAvailable = 8,
  kFusionConfiguration = 9,
  kSensorConfiguration = 10,
};
// "fusion running", ...; "unknown status 0x07" for others.
std::string SystemStatusName(std::uint8_t value);
// "self-test failed", ...; "unknown error 0x0B" for others.
std::string SystemErrorName(std::uint8_t value);

// ---- CALIB_STAT. ----
struct CalibrationStat {
  std::uint8_t system = 0, gyroscope = 0, accelerometer = 0, magnetometer = 0;  // 0 ... 3
  bool operator==(const CalibrationStat&) const = default;
};
CalibrationStat DecodeCalibStat(std::uint8_t value);
std::uint8_t EncodeCalibStat(const CalibrationStat& stat);

// ---- Axis remap (datasheet §3.4). ----
// AXIS_MAP_CONFIG: bits 1:0 the chip axis that becomes X, 3:2 Y, 5:4 Z (0 X, 1 Y, 2 Z);
// AXIS_MAP_SIGN: bit 2 negates X, bit 1 Y, bit 0 Z.
struct AxisRemap {
  std::uint8_t config = 0x24;
  std::uint8_t sign = 0x00;
  bool operator==(const AxisRemap&) const = default;
};
// The datasheet's placements P0 ... P7 (§3.4, as Bosch's and Adafruit's headers list them; P1 is
// the default).
inline constexpr std::array<AxisRemap, 8> kPlacements = {{
    {0x21, 0x04},
    {0x24, 0x00},
    {0x24, 0x06},
    {0x21, 0x02},
    {0x24, 0x03},
    {0x21, 0x01},
    {0x21, 0x07},
    {0x24, 0x05},
}};
// True when each chip axis is used once (the chip keeps its previous value otherwise).
bool IsValidAxisMapConfig(std::uint8_t config);
// A chip-frame vector in the remapped frame; `remap.config` must be valid.
std::array<double, 3> ApplyRemap(const AxisRemap& remap, const std::array<double, 3>& chip);

// ---- The calibration offset block, 22 bytes from ACC_OFFSET_X_LSB (0x55 ... 0x6A). ----
inline constexpr std::size_t kOffsetBlockSize = 22;
struct CalibrationOffsets {
  std::array<std::int16_t, 3> acc{};  // the data's LSB under UNIT_SEL: 100 per m/s^2, or 1 per mg
  std::array<std::int16_t, 3> mag{};  // 16 LSB/uT
  std::array<std::int16_t, 3> gyr{};  // 16 LSB/dps at 2000 dps
  std::int16_t acc_radius = 0;
  std::int16_t mag_radius = 0;
  bool operator==(const CalibrationOffsets&) const = default;
};
std::array<std::uint8_t, kOffsetBlockSize> EncodeOffsets(const CalibrationOffsets& offsets);
CalibrationOffsets DecodeOffsets(std::span<const std::uint8_t, kOffsetBlockSize> bytes);

// ---- Timing (README.md, "Choices", says which source each comes from). ----
// The chip: datasheet Table 3-6.
inline constexpr std::chrono::milliseconds kSwitchFromConfig{7};
inline constexpr std::chrono::milliseconds kSwitchToConfig{19};
// Power-on or reset to the first register access (datasheet: 650 ms).
inline constexpr std::chrono::milliseconds kBootTime{650};
// The host: Linux's waits, which cover the datasheet's with a margin.
inline constexpr std::chrono::milliseconds kDriverSwitchWait{20};
inline constexpr std::chrono::milliseconds kDriverBootWait{700};

// ---- Scales (datasheet §3.6.4-3.6.5). ----
inline constexpr double kAccLsbPerMs2 = 100.0;
inline constexpr double kAccLsbPerMg = 1.0;
inline constexpr double kMagLsbPerUt = 16.0;
inline constexpr double kGyrLsbPerDps = 16.0;
inline constexpr double kGyrLsbPerRps = 900.0;
inline constexpr double kEulLsbPerDeg = 16.0;
inline constexpr double kEulLsbPerRad = 900.0;
inline constexpr double kQuaLsb = 16384.0;  // 2^14 per unit
inline constexpr double kStandardGravity = 9.80665;
// GYR_Config_0 range codes 0 ... 4.
inline constexpr std::array<double, 5> kGyrRangesDps = {2000, 1000, 500, 250, 125};

// The gyroscope data's LSB per dps. The datasheet's 16 holds in fusion modes (range fixed at
// 2000 dps) and on firmware other than 0x0311; in a non-fusion mode firmware 0x0311 scales by
// the range, 2^15 LSB per full range (as the Linux driver found). `gyr_config0` is page 1's
// GYR_Config_0.
double GyrLsbPerDps(std::uint16_t sw_rev, OperatingMode mode, std::uint8_t gyr_config0);

// The scales a burst is decoded with.
struct Scales {
  double acc_lsb_per_m_s2 = kAccLsbPerMs2;
  double gyr_lsb_per_rad_s = kGyrLsbPerDps * 180.0 / 3.14159265358979323846;
  double eul_lsb_per_rad = kEulLsbPerDeg * 180.0 / 3.14159265358979323846;
  bool fahrenheit = false;  // TEMP in 2 LSB per degree F, else 1 LSB per degree C
};
// From UNIT_SEL and the gyroscope's LSB per dps (GyrLsbPerDps).
Scales ScalesFor(std::uint8_t unit_sel, double gyr_lsb_per_dps);

// ---- The data burst: 0x08 ... 0x35, 46 bytes. ----
inline constexpr std::uint8_t kBurstFirst = kAccData;
inline constexpr std::size_t kBurstSize = kCalibStat + 1 - kAccData;

// One burst in SI units, in the chip's (remapped) frame.
struct Reading {
  std::array<double, 3> specific_force_m_s2{};  // at rest +9.81 along the axis pointing up
  std::array<double, 3> magnetic_field_ut{};
  std::array<double, 3> angular_velocity_rad_s{};
  std::array<double, 3> euler_rad{};   // heading, roll, pitch
  std::array<double, 4> quaternion{};  // w, x, y, z as the chip gives it
  std::array<double, 3> linear_acceleration_m_s2{};
  std::array<double, 3> gravity_m_s2{};
  double temperature_c = 0.0;
  CalibrationStat calibration;
};
Reading DecodeBurst(std::span<const std::uint8_t, kBurstSize> bytes, const Scales& scales);

// Little-endian int16 at `bytes[at]`; the inverse writes two bytes.
std::int16_t ReadInt16(std::span<const std::uint8_t> bytes, std::size_t at);
void WriteInt16(std::span<std::uint8_t> bytes, std::size_t at, std::int16_t value);
// A value in LSB, rounded and saturated to int16 (the model's quantisation).
std::int16_t Quantize(double lsb);

}  // namespace plexus::hand::bno055
