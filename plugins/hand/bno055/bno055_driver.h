// File: hand/bno055/bno055_driver.h
//
// The host's BNO055 driver on the UART engine (bno055_uart.h; README.md, "Driver"): Start()
// probes CHIP_ID, checks the power-on self-test and SYS_ERR, reads UNIQUE_ID, sets the units,
// the axis remap and the mode, and restores the calibration offsets saved for this UNIQUE_ID
// (CONFIG -> write -> mode); ReadSample() reads the 0x08..0x35 burst (data, quaternion,
// CALIB_STAT) in one transaction; CheckHealth() reads SYS_STATUS, SYS_ERR and OPR_MODE and starts
// a chip that reset over again; SaveCalibration() writes the offsets to
// <calibration_dir>/bno055-caldata-<UNIQUE_ID hex>.dat (the Linux driver's name, 22 raw bytes).
// Every call blocks its caller (a driver thread) for the transactions and waits it needs.
//
// Example:
//   FdTransport transport(port.fd());
//   Bno055Driver driver(transport, {.mode = OperatingMode::kNdof, .calibration_dir = "/var/bno"});
//   if (Status started = driver.Start(); !started.ok()) ...
//   Result<Reading> sample = driver.ReadSample();
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "hand/bno055/bno055_registers.h"
#include "hand/bno055/bno055_uart.h"
#include "plexus/result.h"

namespace plexus::hand::bno055 {

struct DriverOptions {
  OperatingMode mode = OperatingMode::kNdof;
  AxisRemap remap = kPlacements[1];
  // Where calibration offsets are kept per UNIQUE_ID; empty: neither restored nor saved.
  std::string calibration_dir;
  std::chrono::milliseconds switch_wait = kDriverSwitchWait;
};

struct DriverCounts {
  std::uint64_t starts = 0, samples = 0, health_checks = 0, device_resets = 0;
  std::uint64_t calibrations_restored = 0, calibrations_saved = 0;
};

class Bno055Driver {
 public:
  Bno055Driver(ByteTransport& transport, const DriverOptions& options,
               const UartTiming& timing = {});

  // An error names the step and what the chip said: "CHIP_ID reads 0x00; a BNO055's is 0xA0",
  // "power-on self-test failed: magnetometer", "SYS_ERR 0x03 (self-test failed)", or the
  // transaction's failure with its byte offset.
  Status Start();
  // One sample; the data in SI units in the remapped frame (Reading).
  Result<Reading> ReadSample();
  // kFailedPrecondition naming SYS_ERR when the chip reports a system error; a chip found out of
  // its mode (it reset: CONFIG after boot) is counted in device_resets and started again.
  Status CheckHealth();
  // The offsets the chip has learnt, read in CONFIG in one transaction, written to the file (when
  // calibration_dir is set), the mode restored.
  Result<CalibrationOffsets> SaveCalibration();

  // After Start().
  const std::array<std::uint8_t, kUniqueIdSize>& unique_id() const { return unique_id_; }
  std::uint16_t sw_rev() const { return sw_rev_; }
  const Scales& scales() const { return scales_; }
  // <calibration_dir>/bno055-caldata-<32 hex digits>.dat
  std::string CalibrationPath() const;

  const DriverCounts& counts() const { return counts_; }
  const UartCounts& uart_counts() const { return bus_.counts(); }

 private:
  Status SetMode(OperatingMode mode);
  Status WriteByte(std::uint8_t reg, std::uint8_t value);
  Status RestoreCalibration();

  ByteTransport& transport_;
  UartBus bus_;
  DriverOptions options_;
  std::array<std::uint8_t, kUniqueIdSize> unique_id_{};
  std::uint16_t sw_rev_ = 0;
  Scales scales_;
  DriverCounts counts_;
};

}  // namespace plexus::hand::bno055
