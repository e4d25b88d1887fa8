// File: hand/bno055/bno055_driver.cpp
#include "hand/bno055/bno055_driver.h"

#include <cstdio>
#include <fstream>
#include <iterator>

namespace plexus::hand::bno055 {
namespace {

std::string Hex(std::uint8_t value) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%02X", value);
  return text;
}

Status Within(std::string_view step, Status status) {
  if (status.ok()) return status;
  return Status(status.code(), std::string(step) + ": " + status.message());
}

}  // namespace

Bno055Driver::Bno055Driver(ByteTransport& transport, const DriverOptions& options,
                           const UartTiming& timing)
    : transport_(transport), bus_(transport, timing), options_(options) {}

Status Bno055Driver::WriteByte(std::uint8_t reg, std::uint8_t value) {
  const std::uint8_t data[1] = {value};
  return bus_.Write(reg, data);
}

Status Bno055Driver::SetMode(OperatingMode mode) {
  PLEXUS_RETURN_IF_ERROR(Within("OPR_MODE " + ModeName(static_cast<std::uint8_t>(mode)),
                                WriteByte(kOprMode, static_cast<std::uint8_t>(mode))));
  transport_.Pause(options_.switch_wait);
  return Status::Ok();
}

std::string Bno055Driver::CalibrationPath() const {
  std::string path = options_.calibration_dir + "/bno055-caldata-";
  for (const std::uint8_t byte : unique_id_) {
    char text[3];
    std::snprintf(text, sizeof text, "%02x", byte);
    path += text;
  }
  return path + ".dat";
}

Status Bno055Driver::Start() {
  ++counts_.starts;
  // PAGE_ID is writable in any mode and on both pages: page 0 whatever state the chip is in.
  PLEXUS_RETURN_IF_ERROR(Within("PAGE_ID 0", WriteByte(kPageId, 0)));
  std::array<std::uint8_t, 7> ids{};  // CHIP_ID ... BL_REV_ID
  PLEXUS_RETURN_IF_ERROR(Within("probe", bus_.Read(kChipId, ids)));
  if (ids[0] != kChipIdValue) {
    return Status::FailedPrecondition("CHIP_ID reads " + Hex(ids[0]) + "; a BNO055's is " +
                                      Hex(kChipIdValue));
  }
  sw_rev_ = static_cast<std::uint16_t>(ids[kSwRevIdLsb] | (ids[kSwRevIdLsb + 1] << 8));
  PLEXUS_RETURN_IF_ERROR(SetMode(OperatingMode::kConfig));
  std::array<std::uint8_t, 1> st{};
  PLEXUS_RETURN_IF_ERROR(Within("ST_RESULT", bus_.Read(kStResult, st)));
  if (st[0] != kSelfTestAllPassed) {
    return Status::FailedPrecondition("power-on self-test failed: " + FailedSelfTests(st[0]) +
                                      " (ST_RESULT " + Hex(st[0]) + ")");
  }
  std::array<std::uint8_t, 2> sys{};  // SYS_STATUS, SYS_ERR
  PLEXUS_RETURN_IF_ERROR(Within("SYS_STATUS", bus_.Read(kSysStatus, sys)));
  if (sys[1] != static_cast<std::uint8_t>(SystemError::kNone)) {
    return Status::FailedPrecondition("SYS_ERR " + Hex(sys[1]) + " (" + SystemErrorName(sys[1]) +
                                      "), SYS_STATUS " + SystemStatusName(sys[0]));
  }
  PLEXUS_RETURN_IF_ERROR(Within("PAGE_ID 1", WriteByte(kPageId, 1)));
  PLEXUS_RETURN_IF_ERROR(Within("UNIQUE_ID", bus_.Read(kUniqueId, unique_id_)));
  std::array<std::uint8_t, 1> gyr_config{};
  PLEXUS_RETURN_IF_ERROR(Within("GYR_Config_0", bus_.Read(kGyrConfig0, gyr_config)));
  PLEXUS_RETURN_IF_ERROR(Within("PAGE_ID 0", WriteByte(kPageId, 0)));
  PLEXUS_RETURN_IF_ERROR(
      Within("PWR_MODE", WriteByte(kPwrMode, static_cast<std::uint8_t>(PowerMode::kNormal))));
  PLEXUS_RETURN_IF_ERROR(Within("UNIT_SEL", WriteByte(kUnitSel, kUnitSelDriver)));
  const std::uint8_t remap[2] = {options_.remap.config, options_.remap.sign};
  PLEXUS_RETURN_IF_ERROR(Within("AXIS_MAP", bus_.Write(kAxisMapConfig, remap)));
  std::array<std::uint8_t, 2> remap_read{};
  PLEXUS_RETURN_IF_ERROR(Within("AXIS_MAP", bus_.Read(kAxisMapConfig, remap_read)));
  if (remap_read[0] != remap[0] || remap_read[1] != remap[1]) {
    return Status::InvalidArgument("AXIS_MAP_CONFIG " + Hex(remap[0]) + " / AXIS_MAP_SIGN " +
                                   Hex(remap[1]) + " refused (reads " + Hex(remap_read[0]) + " / " +
                                   Hex(remap_read[1]) + "): each chip axis must be used once");
  }
  PLEXUS_RETURN_IF_ERROR(RestoreCalibration());
  PLEXUS_RETURN_IF_ERROR(SetMode(options_.mode));
  std::array<std::uint8_t, 1> mode{};
  PLEXUS_RETURN_IF_ERROR(Within("OPR_MODE", bus_.Read(kOprMode, mode)));
  if (mode[0] != static_cast<std::uint8_t>(options_.mode)) {
    return Status::FailedPrecondition("OPR_MODE reads " + ModeName(mode[0]) + " after writing " +
                                      ModeName(static_cast<std::uint8_t>(options_.mode)));
  }
  scales_ = ScalesFor(kUnitSelDriver, GyrLsbPerDps(sw_rev_, options_.mode, gyr_config[0]));
  return Status::Ok();
}

Status Bno055Driver::RestoreCalibration() {
  if (options_.calibration_dir.empty()) return Status::Ok();
  std::ifstream file(CalibrationPath(), std::ios::binary);
  if (!file) return Status::Ok();  // none saved for this chip yet
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.size() != kOffsetBlockSize) {
    return Status::DataLoss(CalibrationPath() + ": " + std::to_string(bytes.size()) +
                            " bytes; a calibration block has 22");
  }
  std::array<std::uint8_t, kOffsetBlockSize> block{};
  for (std::size_t i = 0; i < block.size(); ++i) block[i] = static_cast<std::uint8_t>(bytes[i]);
  // One burst, in CONFIG (Start() is there): each offset takes effect with its MSB.
  PLEXUS_RETURN_IF_ERROR(Within("calibration restore", bus_.Write(kAccOffset, block)));
  ++counts_.calibrations_restored;
  return Status::Ok();
}

Result<CalibrationOffsets> Bno055Driver::SaveCalibration() {
  PLEXUS_RETURN_IF_ERROR(SetMode(OperatingMode::kConfig));
  std::array<std::uint8_t, kOffsetBlockSize> block{};
  // One transaction: the block is volatile (the chip updates it while it runs).
  const Status read = Within("calibration save", bus_.Read(kAccOffset, block));
  PLEXUS_RETURN_IF_ERROR(SetMode(options_.mode));
  PLEXUS_RETURN_IF_ERROR(read);
  if (!options_.calibration_dir.empty()) {
    std::ofstream file(CalibrationPath(), std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(block.data()), block.size());
    if (!file) return Status::Unavailable("cannot write " + CalibrationPath());
  }
  ++counts_.calibrations_saved;
  return DecodeOffsets(block);
}

Result<Reading> Bno055Driver::ReadSample() {
  std::array<std::uint8_t, kBurstSize> burst{};
  PLEXUS_RETURN_IF_ERROR(Within("sample", bus_.Read(kBurstFirst, burst)));
  ++counts_.samples;
  return DecodeBurst(burst, scales_);
}

Status Bno055Driver::CheckHealth() {
  ++counts_.health_checks;
  std::array<std::uint8_t, kOprMode + 1 - kSysStatus> regs{};  // SYS_STATUS ... OPR_MODE
  PLEXUS_RETURN_IF_ERROR(Within("health", bus_.Read(kSysStatus, regs)));
  const std::uint8_t status = regs[0], error = regs[1], mode = regs[kOprMode - kSysStatus];
  if (status == static_cast<std::uint8_t>(SystemStatus::kSystemError)) {
    return Status::FailedPrecondition("SYS_STATUS system error, SYS_ERR " + Hex(error) + " (" +
                                      SystemErrorName(error) + ")");
  }
  if (mode != static_cast<std::uint8_t>(options_.mode)) {
    ++counts_.device_resets;
    return Within("restart after the chip was found in " + ModeName(mode), Start());
  }
  return Status::Ok();
}

}  // namespace plexus::hand::bno055
