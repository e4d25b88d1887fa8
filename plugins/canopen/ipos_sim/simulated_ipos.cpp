#include "canopen/ipos_sim/simulated_ipos.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "plexus/canopen/cob_id.h"
#include "plexus/canopen/emcy.h"
#include "plexus/canopen/sdo.h"

namespace plexus::ipos_sim {

namespace {

using canopen::Access;
using canopen::DataType;
using canopen::DriveState;
using canopen::kDegreesPerSecondPerRpm;
using canopen::NmtState;
using canopen::ObjectSpec;
using canopen::PdoDirection;
using canopen::Service;
namespace comm = canopen::pdo_communication;
namespace tt = canopen::transmission_type;

constexpr TimeNs kForever = std::numeric_limits<TimeNs>::max();
constexpr std::int64_t kUnsigned32Max = 0xFFFFFFFF;

// The CiA 402 predefined mapping (CiA 402-2 Annex), which Technosoft's defaults are taken to
// follow (README.md: not verified on a drive).
struct DefaultPdo {
  std::array<canopen::PdoMappingEntry, 2> entries;
  std::uint8_t count;
  bool valid;
};
constexpr std::array<DefaultPdo, 4> kDefaultRpdos = {{
    {{{{0x6040, 0, 16}, {}}}, 1, true},
    {{{{0x6040, 0, 16}, {0x6060, 0, 8}}}, 2, true},
    {{{{0x6040, 0, 16}, {0x607A, 0, 32}}}, 2, true},
    {{{{0x6040, 0, 16}, {0x60FF, 0, 32}}}, 2, true},
}};
// TPDO3 and TPDO4 (position, velocity) start invalid: event-driven, they would send every
// sample while the motor moves.
constexpr std::array<DefaultPdo, 4> kDefaultTpdos = {{
    {{{{0x6041, 0, 16}, {}}}, 1, true},
    {{{{0x6041, 0, 16}, {0x6061, 0, 8}}}, 2, true},
    {{{{0x6041, 0, 16}, {0x6064, 0, 32}}}, 2, false},
    {{{{0x6041, 0, 16}, {0x606C, 0, 32}}}, 2, false},
}};

bool IsSupportedMode(std::int64_t mode) { return mode == 1 || mode == 3 || mode == 8 || mode == 9; }

// The error register (0x1001) an error code sets: generic, and its class's bit (CiA 301 7.5.2.2).
std::uint8_t ErrorRegisterFor(std::uint16_t error_code) {
  namespace reg = canopen::error_register;
  std::uint8_t bits = reg::kGeneric;
  switch (error_code >> 12) {
    case 0x2:
      bits |= reg::kCurrent;
      break;
    case 0x3:
      bits |= reg::kVoltage;
      break;
    case 0x4:
      bits |= reg::kTemperature;
      break;
    case 0x8:
      // 0x81xx communication, 0x82xx protocol errors: the communication bit; 0x83xx.. the profile.
      bits |= (error_code >> 8) <= 0x82 ? reg::kCommunication : reg::kDeviceProfile;
      break;
    case 0xF:
      bits |= reg::kManufacturer;
      break;
    default:
      break;
  }
  return bits;
}

double Sign(double value) { return value > 0 ? 1.0 : value < 0 ? -1.0 : 0.0; }

}  // namespace

std::string_view FrameErrorName(FrameError error) {
  switch (error) {
    case FrameError::kWrongDlc:
      return "wrong DLC";
    case FrameError::kUnexpectedCobId:
      return "unexpected COB-ID";
    case FrameError::kRemoteFrame:
      return "remote frame";
    case FrameError::kBadNmtCommand:
      return "bad NMT command";
    case FrameError::kSdoProtocol:
      return "SDO protocol error";
    case FrameError::kSdoTimeout:
      return "SDO transfer cut short";
    case FrameError::kUnsupportedMode:
      return "unsupported mode";
  }
  return "unknown error";
}

std::string FrameErrorText(canopen::NodeId node, const FrameErrorRecord& record) {
  char text[256];
  const std::optional<canopen::CobIdParts> parts = canopen::SplitCobId(record.cob_id);
  const std::string_view service =
      parts ? canopen::ServiceName(parts->service) : std::string_view("not CANopen");
  int length = std::snprintf(
      text, sizeof text, "node %u: %.*s on COB-ID 0x%03" PRIX32 " (%.*s) at %.6f s, DLC %u", node,
      static_cast<int>(FrameErrorName(record.kind).size()), FrameErrorName(record.kind).data(),
      record.cob_id, static_cast<int>(service.size()), service.data(), NsToSeconds(record.at),
      record.dlc);
  std::string result(text, static_cast<std::size_t>(std::max(length, 0)));
  if (record.byte >= 0) result += ", byte " + std::to_string(record.byte);
  if (record.sdo_abort != 0 || record.kind == FrameError::kSdoProtocol) {
    std::snprintf(text, sizeof text, ", object 0x%04X:%u", record.index, record.subindex);
    result += text;
  }
  if (record.sdo_abort != 0) result += ", abort " + canopen::SdoAbortDescription(record.sdo_abort);
  return result;
}

std::uint64_t SimulatedIposCounters::FrameErrors() const {
  std::uint64_t total = 0;
  for (std::uint64_t count : frame_errors) total += count;
  return total;
}

SimulatedIpos::SimulatedIpos(const SimulatedIposConfig& config)
    : config_(config),
      units_({.encoder_lines = config.encoder_lines,
              .gear_ratio = config.gear_ratio,
              .slow_loop_s = NsToSeconds(config.slow_loop_period_ns)}),
      motor_({.pole_rad_s = config.motor_pole_rad_s,
              .period_s = NsToSeconds(config.slow_loop_period_ns)}),
      sdo_server_(config.node, &dictionary_, config.sdo_timeout_ns),
      heartbeat_(config.node, 0) {
  BuildDictionary();
  objects_ = {.target_position = EntryOf(kTargetPositionIndex),
              .target_velocity = EntryOf(kTargetVelocityIndex),
              .profile_velocity = EntryOf(kProfileVelocityIndex),
              .profile_acceleration = EntryOf(kProfileAccelerationIndex),
              .profile_deceleration = EntryOf(kProfileDecelerationIndex),
              .quick_stop_deceleration = EntryOf(kQuickStopDecelerationIndex),
              .following_error_window = EntryOf(kFollowingErrorWindowIndex),
              .following_error_timeout = EntryOf(kFollowingErrorTimeoutIndex),
              .position_window = EntryOf(kPositionWindowIndex)};
}

void SimulatedIpos::BuildDictionary() {
  const auto add = [this](ObjectSpec spec) {
    if (Status status = dictionary_.Add(std::move(spec)); !status.ok()) {
      throw std::logic_error("simulated iPOS dictionary: " + status.message());
    }
  };
  const auto number = [&](std::uint16_t index, std::uint8_t subindex, const char* name,
                          DataType type, Access access, bool mappable, std::int64_t value) {
    add({.index = index,
         .subindex = subindex,
         .name = name,
         .type = type,
         .access = access,
         .pdo_mappable = mappable,
         .value = value});
  };
  using DT = DataType;
  constexpr Access ro = Access::kReadOnly, rw = Access::kReadWrite, cst = Access::kConst;
  number(0x1000, 0, "device type", DT::kUnsigned32, cst, false, kDeviceType);
  number(0x1001, 0, "error register", DT::kUnsigned8, ro, true, 0);
  add({.index = 0x1008,
       .name = "manufacturer device name",
       .type = DT::kVisibleString,
       .access = cst,
       .text = "iPOS4808 MX-CAN (simulated by Plexus)"});
  add({.index = 0x100A,
       .name = "manufacturer software version",
       .type = DT::kVisibleString,
       .access = cst,
       .text = "plexus_ipos_sim 1"});
  number(0x1017, 0, "producer heartbeat time", DT::kUnsigned16, rw, false, config_.heartbeat_ms);
  number(0x1018, 0, "identity: highest subindex", DT::kUnsigned8, cst, false, 4);
  number(0x1018, 1, "vendor id", DT::kUnsigned32, ro, false, kTechnosoftVendorId);
  number(0x1018, 2, "product code", DT::kUnsigned32, ro, false, kSimulatedProductCode);
  number(0x1018, 3, "revision number", DT::kUnsigned32, ro, false, 1);
  number(0x1018, 4, "serial number", DT::kUnsigned32, ro, false, config_.serial_number);

  for (int n = 1; n <= 4; ++n) {
    const auto node = config_.node;
    const DefaultPdo& rpdo = kDefaultRpdos[n - 1];
    const std::uint16_t rpdo_comm = canopen::PdoCommunicationIndex(PdoDirection::kReceive, n);
    number(rpdo_comm, 0, "RPDO communication: highest subindex", DT::kUnsigned8, cst, false, 2);
    number(rpdo_comm, comm::kCobId, "RPDO COB-ID", DT::kUnsigned32, rw, false,
           canopen::DefaultPdoCobId(PdoDirection::kReceive, n, node) |
               (rpdo.valid ? 0 : comm::kInvalidBit));
    number(rpdo_comm, comm::kTransmissionType, "RPDO transmission type", DT::kUnsigned8, rw, false,
           tt::kEventProfile);
    const DefaultPdo& tpdo = kDefaultTpdos[n - 1];
    const std::uint16_t tpdo_comm = canopen::PdoCommunicationIndex(PdoDirection::kTransmit, n);
    number(tpdo_comm, 0, "TPDO communication: highest subindex", DT::kUnsigned8, cst, false, 5);
    number(tpdo_comm, comm::kCobId, "TPDO COB-ID", DT::kUnsigned32, rw, false,
           canopen::DefaultPdoCobId(PdoDirection::kTransmit, n, node) |
               (tpdo.valid ? 0 : comm::kInvalidBit));
    number(tpdo_comm, comm::kTransmissionType, "TPDO transmission type", DT::kUnsigned8, rw, false,
           tt::kEventProfile);
    number(tpdo_comm, comm::kInhibitTime, "TPDO inhibit time", DT::kUnsigned16, rw, false, 0);
    number(tpdo_comm, comm::kEventTimer, "TPDO event timer", DT::kUnsigned16, rw, false, 0);
    for (const auto& [direction, pdo] :
         {std::pair{PdoDirection::kReceive, rpdo}, std::pair{PdoDirection::kTransmit, tpdo}}) {
      const std::uint16_t mapping = canopen::PdoMappingIndex(direction, n);
      add({.index = mapping,
           .name = "PDO mapping: number of entries",
           .type = DT::kUnsigned8,
           .access = rw,
           .value = pdo.count,
           .minimum = 0,
           .maximum = 8});
      for (std::uint8_t sub = 1; sub <= 8; ++sub) {
        number(mapping, sub, "PDO mapping entry", DT::kUnsigned32, rw, false,
               sub <= pdo.count ? pdo.entries[sub - 1].Encode() : 0);
      }
    }
  }

  number(kErrorCodeIndex, 0, "error code", DT::kUnsigned16, ro, true, 0);
  number(canopen::kControlwordIndex, 0, "controlword", DT::kUnsigned16, rw, true, 0);
  number(canopen::kStatuswordIndex, 0, "statusword", DT::kUnsigned16, ro, true, 0);
  add({.index = canopen::kQuickStopOptionIndex,
       .name = "quick stop option code",
       .type = DT::kInteger16,
       .access = rw,
       .value = 2,
       .minimum = 0,
       .maximum = 8});
  number(canopen::kModesOfOperationIndex, 0, "modes of operation", DT::kInteger8, rw, true, 0);
  number(canopen::kModesOfOperationDisplayIndex, 0, "modes of operation display", DT::kInteger8, ro,
         true, 0);
  number(kPositionActualIndex, 0, "position actual value", DT::kInteger32, ro, true, 0);
  number(kFollowingErrorWindowIndex, 0, "following error window", DT::kUnsigned32, rw, true,
         kUnsigned32Max);
  number(kFollowingErrorTimeoutIndex, 0, "following error time out", DT::kUnsigned16, rw, true, 0);
  number(kPositionWindowIndex, 0, "position window", DT::kUnsigned32, rw, true, 10);
  number(kVelocityActualIndex, 0, "velocity actual value", DT::kInteger32, ro, true, 0);
  number(kTargetPositionIndex, 0, "target position", DT::kInteger32, rw, true, 0);
  number(kProfileVelocityIndex, 0, "profile velocity", DT::kUnsigned32, rw, true, 0);
  number(kProfileAccelerationIndex, 0, "profile acceleration", DT::kUnsigned32, rw, true, 0);
  number(kProfileDecelerationIndex, 0, "profile deceleration", DT::kUnsigned32, rw, true, 0);
  number(kQuickStopDecelerationIndex, 0, "quick stop deceleration", DT::kUnsigned32, rw, true, 0);
  number(kFollowingErrorActualIndex, 0, "following error actual value", DT::kInteger32, ro, true,
         0);
  number(kTargetVelocityIndex, 0, "target velocity", DT::kInteger32, rw, true, 0);
  // Bits of the modes supported (CiA 402-2 6.3.2): pp (0), pv (2), csp (7), csv (8).
  number(kSupportedModesIndex, 0, "supported drive modes", DT::kUnsigned32, ro, false, 0x185);
}

// ---- Time, NMT, outputs ----

void SimulatedIpos::PowerOn(TimeNs now) {
  powered_ = true;
  last_now_ = now;
  next_sample_ = now + config_.slow_loop_period_ns;
  ResetApplication();
  ResetCommunication(now);
}

void SimulatedIpos::ResetApplication() {
  // The manufacturer and profile area back to its defaults; the motor stays where it is (the
  // encoder count is kept, as an absolute one would be).
  for (const auto& [key, entry] : dictionary_.entries()) {
    if (entry.spec.index >= 0x2000 && DataTypeSize(entry.spec.type) != 0) {
      Set(entry.spec.index, entry.spec.subindex, entry.spec.value);
    }
  }
  state_machine_.set_option(
      static_cast<canopen::QuickStopOption>(Get(canopen::kQuickStopOptionIndex)));
  state_machine_.PowerOn();
  state_machine_.InitialisationDone();
  mode_ = 0;
  controlword_ = 0;
  setpoint_acknowledged_ = false;
  following_error_ = false;
  following_error_since_.reset();
  demand_deg_ = pp_target_deg_ = hold_deg_ = motor_.position_deg();
  demand_deg_s_ = pv_demand_rpm_ = 0;
  PublishActuals();
  UpdateStatusword();
}

void SimulatedIpos::ResetCommunication(TimeNs now) {
  for (const auto& [key, entry] : dictionary_.entries()) {
    if (entry.spec.index < 0x2000 && DataTypeSize(entry.spec.type) != 0 &&
        entry.spec.access != Access::kConst) {
      Set(entry.spec.index, entry.spec.subindex, entry.spec.value);
    }
  }
  ReloadPdos();
  heartbeat_.Restart(static_cast<TimeNs>(Get(canopen::kProducerHeartbeatTimeIndex)) * 1'000'000);
  Emit(canopen::EncodeHeartbeat(config_.node, NmtState::kBootUp));
  nmt_state_ = NmtState::kPreOperational;
  // The heartbeat's period counts from the boot-up.
  (void)heartbeat_.Poll(now, nmt_state_);
}

void SimulatedIpos::Emit(const can::Frame& frame) {
  if (Silent(last_now_)) return;
  if (output_count_ == outputs_.size()) {
    ++counters_.output_overflows;
    return;
  }
  outputs_[(output_head_ + output_count_) % outputs_.size()] = frame;
  ++output_count_;
}

std::optional<can::Frame> SimulatedIpos::NextOutput() {
  if (output_count_ == 0) return std::nullopt;
  const can::Frame frame = outputs_[output_head_];
  output_head_ = (output_head_ + 1) % outputs_.size();
  --output_count_;
  ++counters_.frames_out;
  return frame;
}

bool SimulatedIpos::Silent(TimeNs now) const { return now >= silent_from_ && now < silent_until_; }

void SimulatedIpos::RecordError(const FrameErrorRecord& record) {
  ++counters_.frame_errors[static_cast<std::size_t>(record.kind)];
  last_error_ = record;
}

std::int64_t SimulatedIpos::Get(std::uint16_t index, std::uint8_t subindex) const {
  const Result<std::int64_t> value = dictionary_.Get(index, subindex);
  return value.ok() ? *value : 0;
}

const canopen::ObjectEntry* SimulatedIpos::EntryOf(std::uint16_t index) const {
  const canopen::ObjectEntry* entry = dictionary_.Find(index, 0);
  if (entry == nullptr)
    throw std::logic_error("simulated iPOS dictionary lacks an object it reads");
  return entry;
}

void SimulatedIpos::Set(std::uint16_t index, std::uint8_t subindex, std::int64_t value) {
  (void)dictionary_.Set(index, subindex, value);  // every caller names an object it added
}

void SimulatedIpos::SendEmcy(std::uint16_t error_code, std::uint8_t error_register) {
  if (nmt_state_ == NmtState::kStopped) return;  // EMCY is not sent in Stopped (CiA 301 7.3.2)
  canopen::Emcy emcy{
      .node = config_.node, .error_code = error_code, .error_register = error_register};
  Emit(canopen::EncodeEmcy(emcy));
}

// ---- Fault injection ----

Status SimulatedIpos::AddInjection(const Injection& injection) {
  for (Injection& slot : injections_) {
    if (slot.kind == Injection::Kind::kNone) {
      slot = injection;
      next_injection_at_ = std::min(next_injection_at_, injection.at);
      return Status::Ok();
    }
  }
  return Status::OutOfRange("node " + std::to_string(config_.node) + ": at most " +
                            std::to_string(injections_.size()) + " faults may wait at once");
}

Status SimulatedIpos::InjectDriveFault(TimeNs at, std::uint16_t error_code, TimeNs cause_for) {
  return AddInjection({.kind = Injection::Kind::kDriveFault,
                       .at = at,
                       .duration = cause_for,
                       .error_code = error_code});
}
Status SimulatedIpos::InjectEmcy(TimeNs at, std::uint16_t error_code) {
  return AddInjection({.kind = Injection::Kind::kEmcy, .at = at, .error_code = error_code});
}
Status SimulatedIpos::InjectSilence(TimeNs at, TimeNs duration) {
  return AddInjection({.kind = Injection::Kind::kSilence, .at = at, .duration = duration});
}
Status SimulatedIpos::InjectDroppedSdoResponses(TimeNs at, int count) {
  return AddInjection({.kind = Injection::Kind::kDropSdo, .at = at, .count = count});
}

void SimulatedIpos::RunInjections(TimeNs now) {
  if (now < next_injection_at_) return;
  next_injection_at_ = kForever;
  for (Injection& injection : injections_) {
    if (injection.kind == Injection::Kind::kNone) continue;
    if (now < injection.at) {
      next_injection_at_ = std::min(next_injection_at_, injection.at);
      continue;
    }
    switch (injection.kind) {
      case Injection::Kind::kDriveFault:
        fault_cause_until_ = now + injection.duration;
        RaiseFault(injection.error_code);
        break;
      case Injection::Kind::kEmcy:
        SendEmcy(injection.error_code, ErrorRegisterFor(injection.error_code));
        break;
      case Injection::Kind::kSilence:
        silent_from_ = injection.at;
        silent_until_ = injection.duration >= kForever - injection.at
                            ? kForever
                            : injection.at + injection.duration;
        break;
      case Injection::Kind::kDropSdo:
        sdo_responses_to_drop_ += injection.count;
        break;
      case Injection::Kind::kNone:
        break;
    }
    injection.kind = Injection::Kind::kNone;
  }
}

// ---- Receiving ----

void SimulatedIpos::Handle(const can::Frame& frame, TimeNs now) {
  Advance(now);
  if (!powered_ || Silent(now) || frame.error) return;
  ++counters_.frames_in;
  const FrameErrorRecord at_frame{.cob_id = frame.id, .dlc = frame.dlc, .at = now};
  // An RPDO by the COB-ID its 0x1400 + n - 1 holds, which a master may have moved anywhere.
  for (int number = 1; number <= static_cast<int>(rpdos_.size()); ++number) {
    const Pdo& rpdo = rpdos_[number - 1];
    if (rpdo.valid && !frame.extended && !frame.remote && rpdo.cob_id == frame.id) {
      HandleRpdo(number, frame, now);
      return;
    }
  }
  const std::optional<canopen::CobIdParts> parts =
      frame.extended ? std::nullopt : canopen::SplitCobId(frame.id);
  if (!parts || (canopen::IsPerNode(parts->service) && parts->node != config_.node)) {
    ++counters_.ignored;  // another node's, or outside the predefined connection set
    return;
  }
  if (frame.remote) {
    FrameErrorRecord record = at_frame;
    record.kind = FrameError::kRemoteFrame;
    RecordError(record);
    return;
  }
  switch (parts->service) {
    case Service::kNmt:
      HandleNmt(frame, now);
      return;
    case Service::kSync:
      HandleSync(frame, now);
      return;
    case Service::kSdoRequest:
      HandleSdo(frame, now);
      return;
    case Service::kRpdo1:
    case Service::kRpdo2:
    case Service::kRpdo3:
    case Service::kRpdo4:
      ++counters_.ignored;  // not a valid RPDO's COB-ID (those were handled above)
      return;
    case Service::kTime:
      ++counters_.ignored;  // TIME is not consumed
      return;
    default: {
      // EMCY, TPDO, SDO response, heartbeat with this node's id: what this node sends itself.
      FrameErrorRecord record = at_frame;
      record.kind = FrameError::kUnexpectedCobId;
      RecordError(record);
      return;
    }
  }
}

void SimulatedIpos::HandleNmt(const can::Frame& frame, TimeNs now) {
  FrameErrorRecord record{.cob_id = frame.id, .dlc = frame.dlc, .at = now};
  if (frame.dlc != 2) {
    record.kind = FrameError::kWrongDlc;
    record.byte = std::min<int>(frame.dlc, 2);
    RecordError(record);
    return;
  }
  const std::uint8_t target = frame.data[1];
  if (target != canopen::kAllNodes && target != config_.node) {
    ++counters_.ignored;
    return;
  }
  const std::uint8_t command = frame.data[0];
  switch (static_cast<canopen::NmtCommand>(command)) {
    case canopen::NmtCommand::kStart:
    case canopen::NmtCommand::kStop:
    case canopen::NmtCommand::kEnterPreOperational:
      nmt_state_ = canopen::NmtStateAfter(nmt_state_, static_cast<canopen::NmtCommand>(command));
      return;
    case canopen::NmtCommand::kResetNode:
      ResetApplication();
      ResetCommunication(now);
      return;
    case canopen::NmtCommand::kResetCommunication:
      ResetCommunication(now);
      return;
  }
  record.kind = FrameError::kBadNmtCommand;
  record.byte = 0;
  RecordError(record);
}

void SimulatedIpos::HandleSync(const can::Frame& frame, TimeNs now) {
  if (frame.dlc > 1) {
    RecordError({.kind = FrameError::kWrongDlc,
                 .cob_id = frame.id,
                 .dlc = frame.dlc,
                 .byte = 1,
                 .at = now});
    SendEmcy(kSyncLengthEmcy, ErrorRegisterFor(kSyncLengthEmcy));
    return;
  }
  ++counters_.syncs;
  if (nmt_state_ != NmtState::kOperational) return;
  // Synchronous TPDOs sample what the drive shows at the SYNC, before the RPDOs it latches act.
  for (Pdo& pdo : tpdos_) {
    if (!pdo.valid) continue;
    if (pdo.transmission_type == tt::kSynchronousAcyclic) {
      if (pdo.changed_since_sync) SendTpdo(pdo, now);
      pdo.changed_since_sync = false;
    } else if (pdo.transmission_type <= tt::kMaxSyncCount) {
      if (++pdo.syncs_seen >= pdo.transmission_type) {
        pdo.syncs_seen = 0;
        SendTpdo(pdo, now);
      }
    }
  }
  for (Pdo& pdo : rpdos_) {
    if (pdo.valid && pdo.pending) {
      pdo.pending = false;
      ApplyRpdo(pdo, pdo.last_frame, now);
    }
  }
}

void SimulatedIpos::HandleSdo(const can::Frame& frame, TimeNs now) {
  if (nmt_state_ == NmtState::kStopped) return;  // SDO is not served in Stopped
  FrameErrorRecord record{.cob_id = frame.id, .dlc = frame.dlc, .at = now};
  if (frame.dlc != 8) {
    record.kind = FrameError::kWrongDlc;
    record.byte = frame.dlc;
    RecordError(record);
    (void)sdo_server_.Handle(frame, now);  // counted there too; no answer: it names no object
    return;
  }
  const std::uint8_t specifier = canopen::sdo_command::Specifier(frame.data[0]);
  const bool initiate_download = specifier == canopen::sdo_command::kInitiateDownload;
  const bool segment = specifier == canopen::sdo_command::kDownloadSegment ||
                       specifier == canopen::sdo_command::kUploadSegment;
  std::optional<can::Frame> reply;
  if (initiate_download && canopen::SdoIndex(frame) == canopen::kModesOfOperationIndex &&
      canopen::SdoSubindex(frame) == 0 && (frame.data[0] & canopen::sdo_command::kExpeditedBit) &&
      !IsSupportedMode(static_cast<std::int8_t>(frame.data[4]))) {
    // The dictionary's range cannot say "1, 3, 8 or 9": the drive refuses the value itself.
    reply = canopen::EncodeSdoAbort(CobId(Service::kSdoResponse, config_.node),
                                    canopen::kModesOfOperationIndex, 0,
                                    canopen::sdo_abort::kInvalidValue);
  } else {
    if (initiate_download) {
      download_index_ = canopen::SdoIndex(frame);
      download_subindex_ = canopen::SdoSubindex(frame);
    }
    const std::uint64_t malformed = sdo_server_.counters().malformed;
    const std::uint64_t downloads = sdo_server_.counters().downloads;
    WriteActuals();  // an upload reads them from the dictionary
    reply = sdo_server_.Handle(frame, now);
    const bool aborted =
        reply && canopen::sdo_command::Specifier(reply->data[0]) == canopen::sdo_command::kAbort;
    if (sdo_server_.counters().malformed != malformed || (segment && aborted)) {
      record.kind = FrameError::kSdoProtocol;
      record.byte = 0;
      if (aborted) {
        record.index = canopen::SdoIndex(*reply);
        record.subindex = canopen::SdoSubindex(*reply);
        record.sdo_abort = canopen::SdoPayload(*reply);
      }
      RecordError(record);
    }
    if (sdo_server_.counters().downloads != downloads) {
      OnWritten(download_index_, download_subindex_, now);
    }
  }
  if (!reply) return;
  if (sdo_responses_to_drop_ > 0) {
    --sdo_responses_to_drop_;
    ++counters_.sdo_responses_dropped;
    return;
  }
  Emit(*reply);
}

void SimulatedIpos::HandleRpdo(int number, const can::Frame& frame, TimeNs now) {
  Pdo& pdo = rpdos_[number - 1];
  if (nmt_state_ != NmtState::kOperational || !pdo.valid) {
    ++counters_.ignored;  // PDOs are for operational nodes, and for valid PDOs
    return;
  }
  if (frame.dlc < pdo.map.bytes()) {
    RecordError({.kind = FrameError::kWrongDlc,
                 .cob_id = frame.id,
                 .dlc = frame.dlc,
                 .byte = frame.dlc,
                 .at = now});
    SendEmcy(kPdoLengthErrorEmcy, ErrorRegisterFor(kPdoLengthErrorEmcy));
    return;
  }
  if (frame.dlc > pdo.map.bytes()) {
    // CiA 301 lets a device use the first bytes; it says so with 0x8220 (CANopenNode does too).
    SendEmcy(kPdoLengthExceededEmcy, ErrorRegisterFor(kPdoLengthExceededEmcy));
  }
  if (pdo.transmission_type <= tt::kMaxSyncCount) {
    pdo.last_frame = frame;  // the newest before the SYNC wins
    pdo.pending = true;
    return;
  }
  ApplyRpdo(pdo, frame, now);
}

void SimulatedIpos::ApplyRpdo(const Pdo& pdo, const can::Frame& frame, TimeNs now) {
  std::array<std::uint64_t, canopen::kMaxPdoMappingEntries> values{};
  const std::span<const canopen::PdoMappingEntry> entries = pdo.map.entries();
  if (!pdo.map.Unpack(frame, std::span(values.data(), entries.size()))) return;
  // The whole PDO is stored before any write acts: a controlword's new set-point (bit 4) takes
  // the target position of its own frame, whichever comes first in the map.
  std::array<bool, canopen::kMaxPdoMappingEntries> stored{};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const canopen::ObjectEntry* object = dictionary_.Find(entries[i].index, entries[i].subindex);
    if (object == nullptr) continue;
    const std::int64_t value = canopen::IsSignedType(object->spec.type)
                                   ? canopen::SignExtend(values[i], entries[i].bits)
                                   : static_cast<std::int64_t>(values[i]);
    if (entries[i].index == canopen::kModesOfOperationIndex && !IsSupportedMode(value)) {
      RecordError({.kind = FrameError::kUnsupportedMode,
                   .cob_id = frame.id,
                   .dlc = frame.dlc,
                   .index = entries[i].index,
                   .at = now});
      SendEmcy(kWrongModeEmcy, ErrorRegisterFor(kWrongModeEmcy));
      continue;
    }
    Set(entries[i].index, entries[i].subindex, value);
    stored[i] = true;
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (stored[i]) OnWritten(entries[i].index, entries[i].subindex, now);
  }
}

// ---- PDO configuration and transmission ----

void SimulatedIpos::ReloadPdos() {
  for (int n = 1; n <= 4; ++n) {
    LoadPdo(PdoDirection::kReceive, n, rpdos_[n - 1]);
    LoadPdo(PdoDirection::kTransmit, n, tpdos_[n - 1]);
  }
}

void SimulatedIpos::LoadPdo(PdoDirection direction, int number, Pdo& pdo) {
  const std::uint16_t communication = canopen::PdoCommunicationIndex(direction, number);
  const std::uint16_t mapping = canopen::PdoMappingIndex(direction, number);
  const auto cob_id = static_cast<std::uint32_t>(Get(communication, comm::kCobId));
  pdo = Pdo{};
  pdo.cob_id = cob_id & 0x1FFFFFFF;
  pdo.transmission_type = static_cast<std::uint8_t>(Get(communication, comm::kTransmissionType));
  if (direction == PdoDirection::kTransmit) {
    pdo.inhibit_ns = Get(communication, comm::kInhibitTime) * 100'000;
    pdo.event_timer_ns = Get(communication, comm::kEventTimer) * 1'000'000;
  }
  std::array<canopen::PdoMappingEntry, 8> entries{};
  const auto count = static_cast<std::size_t>(std::min<std::int64_t>(Get(mapping, 0), 8));
  for (std::size_t i = 0; i < count; ++i) {
    entries[i] = canopen::PdoMappingEntry::Decode(
        static_cast<std::uint32_t>(Get(mapping, static_cast<std::uint8_t>(i + 1))));
  }
  Result<canopen::PdoMap> map = canopen::PdoMap::Create(std::span(entries.data(), count));
  // The server's rules keep a valid PDO's map within 64 bits; a PDO without a map stays off.
  pdo.valid = (cob_id & comm::kInvalidBit) == 0 && (cob_id & comm::kExtendedBit) == 0 && map.ok();
  if (map.ok()) pdo.map = *map;
}

bool SimulatedIpos::PackTpdo(const Pdo& pdo, can::Frame& frame) const {
  std::array<std::uint64_t, canopen::kMaxPdoMappingEntries> values{};
  const std::span<const canopen::PdoMappingEntry> entries = pdo.map.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::int64_t* actual = Actual(entries[i].index, entries[i].subindex);
    values[i] = static_cast<std::uint64_t>(
        actual != nullptr ? *actual : Get(entries[i].index, entries[i].subindex));
  }
  frame = can::Frame{};
  frame.id = pdo.cob_id;
  return pdo.map.Pack(std::span(values.data(), entries.size()), frame);
}

void SimulatedIpos::SendTpdo(Pdo& pdo, TimeNs now) {
  can::Frame frame;
  if (!PackTpdo(pdo, frame)) return;
  Emit(frame);
  pdo.last_frame = frame;
  pdo.last_sent = now;
}

void SimulatedIpos::PollEventTpdos(TimeNs now) {
  if (nmt_state_ != NmtState::kOperational) return;
  for (Pdo& pdo : tpdos_) {
    const bool acyclic = pdo.transmission_type == tt::kSynchronousAcyclic;
    // The cyclic SYNC and the RTR types do not look for changes.
    if (!pdo.valid || (!acyclic && pdo.transmission_type < tt::kEventManufacturer)) continue;
    can::Frame frame;
    if (!PackTpdo(pdo, frame)) continue;
    const bool changed = !pdo.last_sent || !(frame == pdo.last_frame);
    if (acyclic) {
      if (changed) pdo.changed_since_sync = true;
      continue;
    }
    const bool inhibited = pdo.last_sent && now - *pdo.last_sent < pdo.inhibit_ns;
    const bool timer_due =
        pdo.event_timer_ns > 0 && (!pdo.last_sent || now - *pdo.last_sent >= pdo.event_timer_ns);
    if ((changed || timer_due) && !inhibited) {
      Emit(frame);
      pdo.last_frame = frame;
      pdo.last_sent = now;
    }
  }
}

// ---- What writes do ----

void SimulatedIpos::OnWritten(std::uint16_t index, std::uint8_t subindex, TimeNs now) {
  (void)subindex;
  if (index == canopen::kControlwordIndex) {
    OnControlword(static_cast<std::uint16_t>(Get(index)), now);
  } else if (index == canopen::kModesOfOperationIndex) {
    ChangeMode(static_cast<std::int8_t>(Get(index)), now);
  } else if (index == canopen::kQuickStopOptionIndex) {
    state_machine_.set_option(static_cast<canopen::QuickStopOption>(Get(index)));
  } else if (index == canopen::kProducerHeartbeatTimeIndex) {
    heartbeat_.Restart(Get(index) * 1'000'000);
    (void)heartbeat_.Poll(now, nmt_state_);  // the new period counts from now
  } else if ((index >= 0x1400 && index <= 0x1403) || (index >= 0x1600 && index <= 0x1603) ||
             (index >= 0x1800 && index <= 0x1803) || (index >= 0x1A00 && index <= 0x1A03)) {
    ReloadPdos();
  }
}

void SimulatedIpos::ChangeMode(std::int8_t mode, TimeNs /*now*/) {
  if (mode == mode_) return;
  mode_ = mode;
  Set(canopen::kModesOfOperationDisplayIndex, 0, mode);
  // A new mode starts from where the motor is, so that switching never jumps.
  demand_deg_ = pp_target_deg_ = motor_.position_deg();
  demand_deg_s_ = 0;
  pv_demand_rpm_ = motor_.velocity_rpm();
  following_error_since_.reset();
  UpdateStatusword();
}

void SimulatedIpos::OnControlword(std::uint16_t controlword, TimeNs /*now*/) {
  const std::uint16_t previous = controlword_;
  controlword_ = controlword;
  const DriveState before = state_machine_.state();
  int count = 0;
  const std::array<int, 2> taken = state_machine_.ApplyControlword(controlword, &count);
  for (int i = 0; i < count; ++i) {
    if (taken[i] == 4 || taken[i] == 16) {
      // Enabling holds the present position: no jump to a stale target.
      demand_deg_ = pp_target_deg_ = hold_deg_ = motor_.position_deg();
      demand_deg_s_ = 0;
      pv_demand_rpm_ = 0;
      following_error_since_.reset();
    } else if (taken[i] == 11) {
      quick_stop_rpm_ = motor_.velocity_rpm();
    } else if (taken[i] == 15) {
      Set(canopen::kErrorRegisterIndex, 0, 0);
      Set(kErrorCodeIndex, 0, 0);
      SendEmcy(canopen::kEmcyNoError, 0);
    }
  }
  // Profile position: bit 4's rising edge takes a new set-point (bit 6: relative to the last).
  constexpr std::uint16_t kNewSetpoint = 0x0010, kRelative = 0x0040;
  if (mode_ == 1 && state_machine_.state() == DriveState::kOperationEnabled &&
      before == DriveState::kOperationEnabled && (controlword & kNewSetpoint) &&
      !(previous & kNewSetpoint)) {
    const double target = units_.Degrees(Value(objects_.target_position));
    pp_target_deg_ = (controlword & kRelative) ? pp_target_deg_ + target : target;
    setpoint_acknowledged_ = true;
  }
  if (!(controlword & kNewSetpoint)) setpoint_acknowledged_ = false;
  UpdateStatusword();
}

// ---- The slow loop ----

void SimulatedIpos::Advance(TimeNs now) {
  if (!powered_) return;
  while (next_sample_ <= now) {
    last_now_ = next_sample_;
    SlowLoopSample(next_sample_);
    next_sample_ += config_.slow_loop_period_ns;
  }
  last_now_ = now;
  if (std::optional<can::Frame> abort = sdo_server_.Poll(now)) {
    RecordError({.kind = FrameError::kSdoTimeout,
                 .cob_id = CobId(Service::kSdoRequest, config_.node),
                 .dlc = 8,
                 .index = canopen::SdoIndex(*abort),
                 .subindex = canopen::SdoSubindex(*abort),
                 .sdo_abort = canopen::SdoPayload(*abort),
                 .at = now});
    Emit(*abort);
  }
}

double SimulatedIpos::DegreesPerSecond(const canopen::ObjectEntry* entry) const {
  return units_.DegreesPerSecond(Value(entry));
}

double SimulatedIpos::DegreesPerSecondSquared(const canopen::ObjectEntry* entry) const {
  return units_.DegreesPerSecondSquared(Value(entry));
}

double SimulatedIpos::ModeCommandRpm() {
  const double period_s = units_.options().slow_loop_s;
  const double gain_rpm_per_deg = config_.position_gain_per_s / 6.0;
  switch (mode_) {
    case 3: {  // profile velocity: the target through the acceleration/deceleration ramps
      const double target = DegreesPerSecond(objects_.target_velocity) / kDegreesPerSecondPerRpm;
      const bool speeding_up =
          std::abs(target) > std::abs(pv_demand_rpm_) && Sign(target) * Sign(pv_demand_rpm_) >= 0;
      const double ramp_deg_s2 = DegreesPerSecondSquared(
          speeding_up ? objects_.profile_acceleration : objects_.profile_deceleration);
      const double step_rpm = ramp_deg_s2 / 6.0 * period_s;  // 0: no ramp
      const double gap = target - pv_demand_rpm_;
      pv_demand_rpm_ = step_rpm <= 0 || std::abs(gap) <= step_rpm
                           ? target
                           : pv_demand_rpm_ + Sign(gap) * step_rpm;
      return pv_demand_rpm_;
    }
    case 9:  // cyclic synchronous velocity: the target as it is
      return DegreesPerSecond(objects_.target_velocity) / kDegreesPerSecondPerRpm;
    case 8: {  // cyclic synchronous position: the position loop on the target
      demand_deg_ = units_.Degrees(Value(objects_.target_position));
      return gain_rpm_per_deg * (demand_deg_ - motor_.position_deg());
    }
    case 1: {  // profile position: a trapezoid to the set-point, followed by the position loop
      const double max_speed = DegreesPerSecond(objects_.profile_velocity);
      const double acceleration = DegreesPerSecondSquared(objects_.profile_acceleration);
      const double deceleration = DegreesPerSecondSquared(objects_.profile_deceleration);
      const double remaining = pp_target_deg_ - demand_deg_;
      const double direction = Sign(remaining);
      const double speed = std::abs(demand_deg_s_);
      const double stopping = deceleration > 0 ? speed * speed / (2 * deceleration) : 0.0;
      double next_speed;
      if (Sign(demand_deg_s_) == -direction || std::abs(remaining) <= stopping) {
        next_speed = deceleration > 0 ? std::max(0.0, speed - deceleration * period_s) : 0.0;
      } else {
        next_speed =
            acceleration > 0 ? std::min(max_speed, speed + acceleration * period_s) : max_speed;
      }
      demand_deg_s_ = direction * next_speed;
      if (std::abs(demand_deg_s_ * period_s) >= std::abs(remaining)) {
        demand_deg_ = pp_target_deg_;
        demand_deg_s_ = 0;
      } else {
        demand_deg_ += demand_deg_s_ * period_s;
      }
      return demand_deg_s_ / 6.0 + gain_rpm_per_deg * (demand_deg_ - motor_.position_deg());
    }
    default:
      return 0.0;  // no mode: the velocity loop holds zero
  }
}

double SimulatedIpos::QuickStopCommandRpm(TimeNs /*now*/) {
  using canopen::QuickStopOption;
  const QuickStopOption option = state_machine_.option();
  if (option == QuickStopOption::kDisableDrive) {
    state_machine_.QuickStopDone();
    return 0.0;
  }
  const bool profile_ramp = option == QuickStopOption::kSlowDownRampThenDisable ||
                            option == QuickStopOption::kSlowDownRampAndHold;
  const bool quick_stop_ramp = option == QuickStopOption::kQuickStopRampThenDisable ||
                               option == QuickStopOption::kQuickStopRampAndHold;
  double ramp_deg_s2 = 0;  // current or voltage limit: as fast as the velocity loop can
  if (profile_ramp) ramp_deg_s2 = DegreesPerSecondSquared(objects_.profile_deceleration);
  if (quick_stop_ramp) ramp_deg_s2 = DegreesPerSecondSquared(objects_.quick_stop_deceleration);
  const double step_rpm = ramp_deg_s2 / 6.0 * units_.options().slow_loop_s;
  if (quick_stop_rpm_ != 0) {
    quick_stop_rpm_ = step_rpm <= 0 || std::abs(quick_stop_rpm_) <= step_rpm
                          ? 0.0
                          : quick_stop_rpm_ - Sign(quick_stop_rpm_) * step_rpm;
    if (quick_stop_rpm_ == 0) {
      hold_deg_ = motor_.position_deg();
      state_machine_.QuickStopDone();  // options 1..4: on to Switch on disabled
    }
    return quick_stop_rpm_;
  }
  state_machine_.QuickStopDone();
  // Options 5..8: stand still, the position loop closed on where the ramp ended.
  return config_.position_gain_per_s / 6.0 * (hold_deg_ - motor_.position_deg());
}

void SimulatedIpos::SlowLoopSample(TimeNs now) {
  ++counters_.slow_loop_samples;
  RunInjections(now);
  double command_rpm = 0.0;
  switch (state_machine_.state()) {
    case DriveState::kOperationEnabled:
      command_rpm = ModeCommandRpm();
      break;
    case DriveState::kQuickStopActive:
      command_rpm = QuickStopCommandRpm(now);
      break;
    case DriveState::kFaultReactionActive:
      state_machine_.FaultReactionDone();  // the reaction: the power stage off
      break;
    default:
      break;  // power stage off: the motor runs down with the velocity loop's lag
  }
  if (state_machine_.state() == DriveState::kFault && state_machine_.fault_cause() &&
      now >= fault_cause_until_) {
    state_machine_.ClearFaultCause();
  }
  motor_.Step(command_rpm);
  if (state_machine_.state() != DriveState::kOperationEnabled) {
    demand_deg_ = pp_target_deg_ = motor_.position_deg();
  }
  PublishActuals();
  MonitorFollowingError(now);
  UpdateStatusword();
  if (std::optional<can::Frame> beat = heartbeat_.Poll(now, nmt_state_)) Emit(*beat);
  PollEventTpdos(now);
}

void SimulatedIpos::MonitorFollowingError(TimeNs now) {
  const bool position_mode = mode_ == 1 || mode_ == 8;
  const std::int64_t window = Value(objects_.following_error_window);
  const double error_counts = static_cast<double>(following_error_actual_);
  following_error_ = false;
  if (!position_mode || state_machine_.state() != DriveState::kOperationEnabled ||
      window == kUnsigned32Max || std::abs(error_counts) <= static_cast<double>(window)) {
    following_error_since_.reset();
    return;
  }
  following_error_ = true;
  if (!following_error_since_) following_error_since_ = now;
  if (now - *following_error_since_ >= Value(objects_.following_error_timeout) * 1'000'000) {
    fault_cause_until_ = now;  // gone once the power stage is off
    RaiseFault(kFollowingErrorEmcy);
  }
}

void SimulatedIpos::RaiseFault(std::uint16_t error_code) {
  const std::uint8_t error_register = ErrorRegisterFor(error_code);
  Set(canopen::kErrorRegisterIndex, 0, error_register);
  Set(kErrorCodeIndex, 0, error_code);
  state_machine_.RaiseFault();
  following_error_since_.reset();
  SendEmcy(error_code, error_register);
  UpdateStatusword();
}

void SimulatedIpos::PublishActuals() {
  const double position_deg = motor_.position_deg();
  position_actual_ = units_.PositionToDrive(position_deg);
  velocity_actual_ = units_.VelocityToDrive(motor_.velocity_rpm() * kDegreesPerSecondPerRpm);
  const bool position_mode = mode_ == 1 || mode_ == 8;
  following_error_actual_ = position_mode ? units_.PositionToDrive(demand_deg_ - position_deg) : 0;
}

const std::int64_t* SimulatedIpos::Actual(std::uint16_t index, std::uint8_t subindex) const {
  if (subindex != 0) return nullptr;
  switch (index) {
    case canopen::kStatuswordIndex:
      return &statusword_;
    case kPositionActualIndex:
      return &position_actual_;
    case kVelocityActualIndex:
      return &velocity_actual_;
    case kFollowingErrorActualIndex:
      return &following_error_actual_;
    default:
      return nullptr;
  }
}

void SimulatedIpos::WriteActuals() {
  for (std::uint16_t index : {canopen::kStatuswordIndex, kPositionActualIndex, kVelocityActualIndex,
                              kFollowingErrorActualIndex}) {
    Set(index, 0, *Actual(index, 0));
  }
}

void SimulatedIpos::UpdateStatusword() {
  namespace sw = canopen::statusword;
  constexpr std::uint16_t kSetpointAcknowledge = 0x1000;
  constexpr std::uint16_t kAxisOn = 0x8000;  // Technosoft: power stage on, control running
  const DriveState state = state_machine_.state();
  std::uint16_t word = state_machine_.statusword() | sw::kVoltageEnabled | sw::kRemote;
  const bool power_on = state == DriveState::kOperationEnabled ||
                        state == DriveState::kQuickStopActive ||
                        state == DriveState::kFaultReactionActive;
  if (power_on) word |= kAxisOn;
  if (state == DriveState::kOperationEnabled) {
    if (mode_ == 1) {
      const double error = std::abs(pp_target_deg_ - motor_.position_deg());
      if (demand_deg_ == pp_target_deg_ &&
          units_.PositionToDrive(error) <= Value(objects_.position_window)) {
        word |= sw::kTargetReached;
      }
      if (setpoint_acknowledged_) word |= kSetpointAcknowledge;
    } else if (mode_ == 3) {
      const double target = DegreesPerSecond(objects_.target_velocity) / kDegreesPerSecondPerRpm;
      if (pv_demand_rpm_ == target) word |= sw::kTargetReached;
    }
    if (following_error_) word |= sw::kFollowingError;
  }
  statusword_ = word;
}

}  // namespace plexus::ipos_sim
