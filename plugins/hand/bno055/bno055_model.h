// File: hand/bno055/bno055_model.h
//
// A simulated BNO055 as a register model (README.md, "Simulated chip"): what a bus (the UART
// device, a hub) reads and writes takes effect as on the chip — mode switches take the
// datasheet's 7 ms / 19 ms, during which accesses fail; registers other than PAGE_ID, OPR_MODE
// and SYS_TRIGGER are refused outside CONFIG; PAGE_ID selects page 0 or 1; a reset makes the chip
// deaf for 650 ms and restores the defaults. The caller steps it with the true angular velocity,
// specific force and magnetic field in the chip's own frame (SI units; it knows nothing of what
// carries it). It samples at 100 Hz, the magnetometer at 20 Hz; adds a constant bias and white
// noise to each sensor; applies the axis remap; in a fusion mode learns the offsets from the
// motion (CALIB_STAT rising as research says the chip's does) and reports offset-compensated
// data and a quaternion from Mahony's filter, the stand-in for Bosch's closed algorithm. In
// CONFIG the data registers read zero; CALIB_STAT reads zero outside fusion modes.
//
// Deterministic from ModelOptions::seed; no allocation after construction.
//
// Example (a hub stepping eleven chips):
//   Bno055Model chip({.seed = 7});
//   chip.PowerOn(t);                       // deaf until t + 650 ms
//   chip.Step(t, truth);                   // every simulation step, truth in the chip's frame
//   std::array<std::uint8_t, 1> id{};
//   UartStatus s = chip.Read(t, kChipId, id);   // kWriteSuccess: id[0] == 0xA0
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cstdint>
#include <random>
#include <span>

#include "hand/bno055/bno055_registers.h"
#include "hand/bno055/bno055_uart.h"
#include "orientation/complementary/mahony.h"

namespace plexus::hand::bno055 {

// What the chip's sensors feel, in its own (unremapped) frame.
struct Truth {
  std::array<double, 3> angular_velocity_rad_s{};
  std::array<double, 3> specific_force_m_s2{0.0, 0.0, kStandardGravity};  // at rest, z up
  std::array<double, 3> magnetic_field_ut{0.0, 20.0, -44.0};              // Stuttgart-like
};

struct ModelOptions {
  std::uint64_t seed = 1;
  // UNIQUE_ID; all zero: drawn from the seed.
  std::array<std::uint8_t, kUniqueIdSize> unique_id{};
  std::uint16_t sw_rev = kSwRevQuirky;
  std::uint8_t chip_id = kChipIdValue;  // another value plays a different chip on the bus
  // ST_RESULT after power-on and after a triggered self-test; below 0x0F the chip also reports
  // SYS_STATUS "system error", SYS_ERR "self-test failed".
  std::uint8_t self_test = kSelfTestAllPassed;
  // White noise per 100 Hz sample (README.md: datasheet densities over the fusion bandwidths).
  double acc_noise_m_s2 = 0.0116;
  double gyr_noise_rad_s = 0.0014;
  double mag_noise_ut = 0.3;
  // Constant biases, chip frame (the magnetometer's: hard iron).
  std::array<double, 3> acc_bias_m_s2{0.05, -0.03, 0.08};
  std::array<double, 3> gyr_bias_rad_s{0.004, -0.006, 0.002};
  std::array<double, 3> mag_bias_ut{12.0, -8.0, 5.0};
  // Mahony's gains for the fusion quaternion (BROAD's best common values).
  double fusion_kp = 0.74;
  double fusion_ki = 0.0012;
};

class Bno055Model {
 public:
  using Time = std::chrono::nanoseconds;  // any fixed origin; never decreasing across calls
  static constexpr Time kSamplePeriod = std::chrono::milliseconds(10);
  static constexpr int kMagDecimation = 5;  // 20 Hz in fusion and (the default ODR) outside

  explicit Bno055Model(const ModelOptions& options = {});

  // Power-on (or reset) at `now`: every register to its default, CONFIG, calibration forgotten,
  // deaf (Responsive() false) until now + kBootTime.
  void PowerOn(Time now);
  // Advances to `now` with `truth` held since the last call: one sample per 10 ms tick.
  void Step(Time now, const Truth& truth);

  // Register access at `now` on the selected page. Reads of len bytes from reg: WRITE_SUCCESS
  // with `out` filled, or the failure status. A write that resets the chip returns WRITE_SUCCESS
  // but leaves it deaf (the UART device then sends no reply).
  UartStatus Read(Time now, std::uint8_t reg, std::span<std::uint8_t> out);
  UartStatus Write(Time now, std::uint8_t reg, std::span<const std::uint8_t> data);
  // False while booting: the bus gets no answer at all.
  bool Responsive(Time now) const { return now >= boot_done_; }

  // For tests and the hub: the state behind the registers.
  OperatingMode mode() const { return mode_; }
  CalibrationStat calibration() const { return calibration_; }
  const CalibrationOffsets& active_offsets() const { return active_; }
  // The fusion estimate, remapped-sensor-to-ENU.
  Eigen::Quaterniond fusion() const { return filter_.Orientation(); }
  const ModelOptions& options() const { return options_; }
  // The offsets that cancel the chip's own biases, in the axes and units its AXIS_MAP and UNIT_SEL
  // now select (the gyroscope's at 16 LSB/dps): what a complete calibration ends with, and what a
  // host restores from a saved profile.
  CalibrationOffsets TrueOffsets() const;

 private:
  void Settle(Time now);  // completes a mode switch due by now
  void Tick(const Truth& truth);
  void Learn(const std::array<double, 3>& acc, const std::array<double, 3>& gyr,
             const std::array<double, 3>& mag, bool mag_new);
  void WriteOutputs(const std::array<double, 3>& acc, const std::array<double, 3>& gyr,
                    const std::array<double, 3>& mag);
  void SetOffsetRegisters();
  UartStatus WriteByte(std::uint8_t page, std::uint8_t reg, std::uint8_t value, Time now);
  static UartStatus Writable(std::uint8_t page, std::uint8_t reg, bool config);
  std::array<double, 3> Noisy(const std::array<double, 3>& truth, const std::array<double, 3>& bias,
                              double sigma);

  ModelOptions options_;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<std::array<std::uint8_t, 128>, 2> registers_{};
  std::uint8_t page_ = 0;
  OperatingMode mode_ = OperatingMode::kConfig;
  OperatingMode pending_mode_ = OperatingMode::kConfig;
  Time switch_done_{0};
  Time boot_done_{0};
  Time next_tick_{0};
  std::uint64_t ticks_ = 0;
  std::array<double, 3> mag_held_{};  // the magnetometer between its updates
  // Calibration (fusion modes only).
  CalibrationStat calibration_;
  CalibrationOffsets active_;  // the offsets in force (applied on their MSB's write)
  double rest_s_ = 0.0;
  std::array<double, 3> gyr_rest_sum_{};
  unsigned faces_ = 0;    // the six accelerometer faces held at rest
  unsigned octants_ = 0;  // the eight field directions seen
  orientation::MahonyFilter filter_;
  bool filter_started_ = false;
};

// For simulations that drive the model without a bus: what a host writes to a booted chip in
// CONFIG before it selects a fusion mode, as Bno055Driver does: UNIT_SEL 0 (m/s^2, dps) and, with
// `restore`, the chip's TrueOffsets() as a restored profile. WRITE_SUCCESS or the first failure.
UartStatus WriteHostConfiguration(Bno055Model& chip, Bno055Model::Time now, bool restore);

}  // namespace plexus::hand::bno055
