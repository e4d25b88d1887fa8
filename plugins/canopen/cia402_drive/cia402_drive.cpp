// canopen/Cia402Drive (cia402_drive.h).
#include "canopen/cia402_drive/cia402_drive.h"

#include <array>
#include <cstdarg>
#include <cstdio>
#include <span>
#include <utility>

#include "plexus/canopen/cob_id.h"
#include "plexus/canopen/nmt.h"

namespace plexus::canopen {

namespace {

constexpr TimeNs kNsPerMs = 1'000'000;
constexpr std::uint16_t kDeviceTypeIndex = 0x1000;
constexpr std::uint16_t kIdentityIndex = 0x1018;
constexpr std::uint16_t kEmcyCobIdIndex = 0x1014;
constexpr std::uint16_t kPositionActualIndex = 0x6064;
constexpr std::uint16_t kVelocityActualIndex = 0x606C;
constexpr std::uint16_t kTargetPositionIndex = 0x607A;
constexpr std::uint16_t kTargetVelocityIndex = 0x60FF;
constexpr std::uint16_t kProfileVelocityIndex = 0x6081;
constexpr std::uint16_t kProfileAccelerationIndex = 0x6083;
constexpr std::uint16_t kProfileDecelerationIndex = 0x6084;
// Profile position: controlword bit 4 new set-point, bit 5 change set immediately; statusword
// bit 12 set-point acknowledge (CiA 402-2 6.4.1, 6.4.2).
constexpr std::uint16_t kNewSetpointBits = 0x0030;
constexpr std::uint16_t kSetpointAcknowledge = 0x1000;
// A target is the drive's from the SYNC after its RPDO, and the TPDO of that SYNC says so: two
// steps after it went out, the statusword's target reached is about it.
constexpr int kTargetLatencySteps = 2;
constexpr std::size_t kFaultTextBytes = 256;
constexpr std::size_t kRpdo1 = 2;  // pdos_: TPDO1, TPDO2, RPDO1

msg::Cia402State ToMessage(DriveState state) {
  return static_cast<msg::Cia402State>(static_cast<int>(state));
}

// States in which the power stage does not follow a target: what a safety reaction must reach.
bool IsSafe(DriveState state) { return state != DriveState::kOperationEnabled; }

}  // namespace

Cia402Drive::Cia402Drive() { SetInputTrigger(sync_); }

Status Cia402Drive::CheckParameters() const {
  if (bus_url_.empty()) {
    return Status::InvalidArgument("bus is empty; name the master's bus URL (virtual:neck)");
  }
  if (heartbeat_consumer_ms_ <= heartbeat_producer_ms_) {
    return Status::InvalidArgument(
        "heartbeat_consumer_ms (" + std::to_string(heartbeat_consumer_ms_) +
        ") must be greater than heartbeat_producer_ms (" + std::to_string(heartbeat_producer_ms_) +
        "); 2.5 times it is usual");
  }
  const DriveUnits units = Units();
  if (mode_ == DriveMode::kProfilePosition) {
    PLEXUS_RETURN_IF_ERROR(CheckProfileParameter(units, "profile_velocity", profile_velocity_,
                                                 kProfileVelocityIndex,
                                                 units.MaxProfileVelocity()));
  }
  if (mode_ == DriveMode::kProfilePosition || mode_ == DriveMode::kProfileVelocity) {
    PLEXUS_RETURN_IF_ERROR(CheckProfileParameter(units, "profile_acceleration",
                                                 profile_acceleration_, kProfileAccelerationIndex,
                                                 units.MaxProfileAcceleration()));
    PLEXUS_RETURN_IF_ERROR(CheckProfileParameter(units, "profile_deceleration",
                                                 profile_deceleration_, kProfileDecelerationIndex,
                                                 units.MaxProfileAcceleration()));
  }
  return ConfiguredPdos().status();
}

Status Cia402Drive::CheckProfileParameter(const DriveUnits& units, std::string_view name,
                                          double value, std::uint16_t index, double max) const {
  const bool velocity = index == kProfileVelocityIndex;
  const std::uint32_t drive_units =
      velocity ? units.ProfileVelocityToDrive(value) : units.AccelerationToDrive(value);
  const char* unit = velocity ? "deg/s" : "deg/s^2";
  char text[320];
  const int scale_digits = 6;
  if (value > max) {
    std::snprintf(text, sizeof(text),
                  "%.*s %.*g %s does not fit 0x%04X (UNSIGNED32) in the drive's units: at most "
                  "%.*g %s with encoder_lines %g, gear_ratio %g, slow_loop_ms %g",
                  static_cast<int>(name.size()), name.data(), scale_digits, value, unit, index,
                  scale_digits, max, unit, encoder_lines_, gear_ratio_, slow_loop_ms_);
    return Status::InvalidArgument(text);
  }
  if (drive_units == 0) {
    const double one_unit = velocity ? units.DegreesPerSecond(1) : units.DegreesPerSecondSquared(1);
    std::snprintf(text, sizeof(text),
                  "%.*s %.*g %s is 0 in the drive's units (0x%04X: 1 unit is %.*g %s here), "
                  "and the drive would not move; at least %.*g %s",
                  static_cast<int>(name.size()), name.data(), scale_digits, value, unit, index,
                  scale_digits, one_unit, unit, scale_digits, one_unit / 2, unit);
    return Status::InvalidArgument(text);
  }
  return Status::Ok();
}

DriveUnits Cia402Drive::Units() const {
  return DriveUnits({.encoder_lines = encoder_lines_,
                     .gear_ratio = gear_ratio_,
                     .slow_loop_s = slow_loop_ms_ * 1e-3,
                     .velocity = profile_ == DriveProfile::kIpos
                                     ? VelocityUnit::kIposFixedPoint
                                     : VelocityUnit::kIncrementsPerSecond});
}

std::vector<Claim> Cia402Drive::Claims() const {
  const Result<std::vector<DrivePdo>> pdos = ConfiguredPdos();
  const auto node = static_cast<NodeId>(node_id_);
  std::vector<Claim> claims{{.resource = NodeResource(bus_url_, node), .parameter = "node_id"}};
  for (const DrivePdo& pdo : pdos.ok() ? *pdos : std::vector<DrivePdo>{}) {
    if (!pdo.used) continue;
    claims.push_back({.resource = CobIdResource(bus_url_, pdo.config.cob_id),
                      .parameter = pdo.cob_id_set ? pdo.name + "_cob_id" : "node_id"});
  }
  for (Service service :
       {Service::kEmcy, Service::kSdoResponse, Service::kSdoRequest, Service::kHeartbeat}) {
    claims.push_back(
        {.resource = CobIdResource(bus_url_, CobId(service, node)), .parameter = "node_id"});
  }
  return claims;
}

Cia402Drive::PdoParameters Cia402Drive::DeclarePdo(std::string_view name, PdoDirection direction,
                                                   int number, std::string default_map,
                                                   std::string map_doc) {
  const std::string prefix(name);
  const bool receive = direction == PdoDirection::kReceive;
  char upper[8];
  std::snprintf(upper, sizeof(upper), "%cPDO%d", receive ? 'R' : 'T', number);
  char cob_id_doc[96];
  std::snprintf(cob_id_doc, sizeof(cob_id_doc),
                "%s's COB-ID, 0x%03X..0x%03X; empty: 0x%03X + node_id", upper, kMinPdoCobId,
                kMaxPdoCobId, DefaultPdoCobId(direction, number, 0));
  char type_doc[192];
  std::snprintf(type_doc, sizeof(type_doc), "0x%04X:02: %s",
                PdoCommunicationIndex(direction, number),
                receive ? "0..240 applied at the next SYNC (every drive moves on one SYNC), "
                          "254/255 applied at once"
                        : "1..240 every n-th SYNC, 0 at SYNC after a change, 252/253 on RTR, "
                          "254/255 on change");
  return {
      .name = name,
      .direction = direction,
      .number = number,
      .map = DeclareString(prefix + "_map",
                           {.default_value = std::move(default_map), .doc = std::move(map_doc)}),
      .cob_id = DeclareString(prefix + "_cob_id", {.default_value = "", .doc = cob_id_doc}),
      .transmission_type = DeclareInteger(
          prefix + "_transmission_type",
          {.default_value = transmission_type::kEverySync, .min = 0, .max = 255, .doc = type_doc})};
}

Result<std::vector<DrivePdo>> Cia402Drive::ConfiguredPdos() const {
  std::vector<DrivePdoParameters> parameters;
  for (const PdoParameters* pdo : {&tpdo1_, &tpdo2_, &rpdo1_}) {
    parameters.push_back({.name = pdo->name,
                          .direction = pdo->direction,
                          .number = pdo->number,
                          .map = pdo->map,
                          .cob_id = pdo->cob_id,
                          .transmission_type = pdo->transmission_type});
  }
  return MakeDrivePdos(static_cast<NodeId>(node_id_),
                       PositionMode() ? DriveObject::kTargetPosition : DriveObject::kTargetVelocity,
                       OperationModeName(Mode()), parameters);
}

OperationMode Cia402Drive::Mode() const {
  switch (mode_) {
    case DriveMode::kProfilePosition:
      return OperationMode::kProfilePosition;
    case DriveMode::kProfileVelocity:
      return OperationMode::kProfileVelocity;
    case DriveMode::kCsp:
      return OperationMode::kCyclicSynchronousPosition;
    case DriveMode::kCsv:
      return OperationMode::kCyclicSynchronousVelocity;
  }
  return OperationMode::kCyclicSynchronousPosition;
}

std::uint16_t Cia402Drive::TargetIndex() const {
  return PositionMode() ? kTargetPositionIndex : kTargetVelocityIndex;
}

Status Cia402Drive::BuildBringUp() {
  steps_.clear();
  PLEXUS_ASSIGN_OR_RETURN(pdos_, ConfiguredPdos());

  constexpr SdoDirection kRead = SdoDirection::kUpload;
  constexpr SdoDirection kWrite = SdoDirection::kDownload;
  // One transfer: `object` holds the value to write, or for a check the value expected.
  const auto add = [&](SdoDirection direction, const SdoWrite& object, Check check = Check::kNone,
                       std::size_t pdo = 0) {
    steps_.push_back({.direction = direction,
                      .index = object.index,
                      .subindex = object.subindex,
                      .value = object.value,
                      .size = object.size,
                      .check = check,
                      .pdo = pdo});
  };
  // A PDO the drive does not use: invalid, so that a drive's default mapping does not fill the
  // bus (a drive without it aborts "object does not exist", which is fine).
  const auto invalidate = [&](PdoDirection direction, int number) {
    add(kWrite,
        {PdoCommunicationIndex(direction, number), pdo_communication::kCobId,
         pdo_communication::kInvalidBit | DefaultPdoCobId(direction, number, node_), 4},
        Check::kMayNotExist);
  };

  add(kRead, {kDeviceTypeIndex, 0}, Check::kProfile402);
  for (std::uint8_t sub = 1; sub <= 4; ++sub) add(kRead, {kIdentityIndex, sub});
  const auto heartbeat = static_cast<std::uint64_t>(heartbeat_producer_ms_);
  add(kWrite, {kProducerHeartbeatTimeIndex, 0, heartbeat, 2});
  add(kRead, {kProducerHeartbeatTimeIndex, 0, heartbeat}, Check::kEquals);
  for (int number : {3, 4}) invalidate(PdoDirection::kTransmit, number);
  for (const DrivePdo& pdo : pdos_) {
    if (!pdo.used) {
      invalidate(pdo.config.direction, pdo.config.number);
      continue;
    }
    PLEXUS_ASSIGN_OR_RETURN(std::vector<SdoWrite> writes, PdoConfigurationWrites(pdo.config));
    for (const SdoWrite& w : writes) add(kWrite, w);
  }
  for (std::size_t pdo = 0; pdo < pdos_.size(); ++pdo) {
    if (!pdos_[pdo].used) continue;
    PLEXUS_ASSIGN_OR_RETURN(std::vector<SdoWrite> reads, PdoReadBack(pdos_[pdo].config));
    for (const SdoWrite& r : reads) add(kRead, r, Check::kPdoReadBack, pdo);
  }
  const auto option = static_cast<std::uint16_t>(quick_stop_option_);
  add(kWrite, {kQuickStopOptionIndex, 0, option, 2});
  add(kRead, {kQuickStopOptionIndex, 0, option}, Check::kEquals);
  // The profile, in the modes that use it (its values fit: CheckParameters()).
  const auto profile = [&](std::uint16_t index, std::uint32_t value) {
    add(kWrite, {index, 0, value, 4});
    add(kRead, {index, 0, value}, Check::kEquals);
  };
  if (mode_ == DriveMode::kProfilePosition) {
    profile(kProfileVelocityIndex, units_->ProfileVelocityToDrive(profile_velocity_));
  }
  if (mode_ == DriveMode::kProfilePosition || mode_ == DriveMode::kProfileVelocity) {
    profile(kProfileAccelerationIndex, units_->AccelerationToDrive(profile_acceleration_));
    profile(kProfileDecelerationIndex, units_->AccelerationToDrive(profile_deceleration_));
  }
  const auto mode = static_cast<std::uint8_t>(Mode());
  add(kWrite, {kModesOfOperationIndex, 0, mode, 1});
  add(kRead, {kModesOfOperationDisplayIndex, 0, mode}, Check::kEquals);
  return Status::Ok();
}

Status Cia402Drive::Configure(const ConfigureContext&) {
  node_ = static_cast<NodeId>(node_id_);
  units_.emplace(Units());
  emcy_profile_ =
      profile_ == DriveProfile::kIpos ? EmcyProfile::kTechnosoftIpos : EmcyProfile::kCiA301;
  sdo_.emplace(node_, SdoClientOptions{.timeout = sdo_timeout_ms_ * kNsPerMs,
                                       .retries = static_cast<int>(sdo_retries_)});
  PLEXUS_RETURN_IF_ERROR(BuildBringUp());
  NodeLinkOptions link_options{.heartbeat_consumer_time = heartbeat_consumer_ms_ * kNsPerMs};
  for (Service service : {Service::kEmcy, Service::kSdoResponse, Service::kHeartbeat}) {
    link_options.cob_ids.push_back(CobId(service, node_));
  }
  for (const DrivePdo& pdo : pdos_) {
    if (pdo.used && pdo.config.direction == PdoDirection::kTransmit) {
      link_options.cob_ids.push_back(pdo.config.cob_id);
    }
  }
  network_ = Network::Get(bus_url_);
  Result<NodeLink*> link = network_->Attach(node_id_, name(), link_options);
  if (!link.ok()) {
    network_.reset();
    return link.status();
  }
  link_ = *link;
  return Status::Ok();
}

Status Cia402Drive::Activate() {
  phase_ = msg::CIA402_PHASE_WAITING_FOR_BUS;
  generation_ = link_->generation();
  armed_ = false;
  auto_enable_used_ = false;
  safe_reason_ = msg::CIA402_FAULT_NONE;
  return Status::Ok();
}

void Cia402Drive::Cleanup() {
  if (network_ != nullptr && link_ != nullptr) network_->Detach(node_);
  link_ = nullptr;
  network_.reset();
}

StepResult Cia402Drive::Step(const StepContext& context) {
  const TimeNs now = context.now_ns;
  sync_.ForEachNew([](const msg::CanopenSync&) {});
  feedback_fresh_ = false;
  malformed_logged_ = false;
  if (!link_->bus_open()) {
    if (phase_ != msg::CIA402_PHASE_WAITING_FOR_BUS) {
      log().Error("node %u: bus %s closed", node_, bus_url_.c_str());
    }
    phase_ = msg::CIA402_PHASE_WAITING_FOR_BUS;
    Publish(now);
    return StepResult::kOk;
  }
  if (phase_ == msg::CIA402_PHASE_WAITING_FOR_BUS) StartBringUp(now);
  if (link_->generation() != generation_) {
    // The bus came back from bus-off: whatever the node did meanwhile, verify it from the start.
    generation_ = link_->generation();
    log().Warn(
        "node %u: bus %s restarted: verifying the node again; it stays disabled until "
        "enabled again",
        node_, link_->bus_url().c_str());
    ClearReaction();
    StartBringUp(now);
  }

  while (std::optional<can::Frame> frame = link_->Pop()) Handle(*frame, now);
  while (std::optional<SdoResult> result = sdo_->NextResult()) HandleSdoResult(*result, now);
  ReadInputs(now);
  WatchSafety(now);
  if (phase_ == msg::CIA402_PHASE_FAILED && fault_reset_requested_) {
    fault_reset_requested_ = false;
    log().Info("node %u: fault reset: bringing the node up again", node_);
    ClearReaction();
    StartBringUp(now);
  }
  if (phase_ == msg::CIA402_PHASE_BRINGING_UP) {
    StepBringUp(now);
  } else if (phase_ != msg::CIA402_PHASE_FAILED) {
    StepStateMachine(now);
  }
  while (std::optional<can::Frame> frame = sdo_->NextFrame(now)) Send(*frame, now);
  Publish(now);
  return StepResult::kOk;
}

void Cia402Drive::StartBringUp(TimeNs now) {
  phase_ = msg::CIA402_PHASE_BRINGING_UP;
  bring_up_ = BringUp::kReset;
  step_ = 0;
  step_issued_ = false;
  boot_up_seen_ = false;
  heartbeat_expected_ = false;
  ++bring_up_count_;
  statusword_.reset();
  in_fault_ = false;
  position_known_ = false;
  pending_command_.reset();
  controlword_ = 0;
  armed_ = false;
  ResetSetpoint(0);
  (void)now;
}

void Cia402Drive::Handle(const can::Frame& frame, TimeNs now) {
  if (frame.error || frame.extended) return;
  if (frame.id == CobId(Service::kSdoResponse, node_)) {
    sdo_->Handle(frame, now);
  } else if (frame.id == CobId(Service::kEmcy, node_)) {
    const Result<Emcy> emcy = DecodeEmcy(frame);
    if (!emcy.ok()) return CountMalformed(frame, emcy.status().message());
    if (emcy->error_code == kEmcyNoError) return;
    if (phase_ == msg::CIA402_PHASE_BRINGING_UP && bring_up_ <= BringUp::kWaitBootUp) return;
    const std::string text = EmcyText(*emcy, emcy_profile_);  // a fault: may allocate
    React(msg::CIA402_FAULT_EMCY, kEmcyCobIdIndex, emcy->error_code, now, "%s", text.c_str());
  } else if (frame.id == CobId(Service::kHeartbeat, node_)) {
    // The master's consumer watches the beat; the drive looks for a boot-up (a reset node).
    const Result<Heartbeat> heartbeat = DecodeHeartbeat(frame);
    if (!heartbeat.ok()) return CountMalformed(frame, heartbeat.status().message());
    if (heartbeat->state != NmtState::kBootUp) return;
    if (phase_ == msg::CIA402_PHASE_BRINGING_UP && bring_up_ == BringUp::kWaitBootUp) {
      boot_up_seen_ = true;
    } else if (phase_ != msg::CIA402_PHASE_BRINGING_UP) {
      React(msg::CIA402_FAULT_HEARTBEAT, kProducerHeartbeatTimeIndex, 0, now,
            "node %u sent a boot-up frame: it reset itself and lost its configuration", node_);
    }
  } else if (!frame.remote) {
    for (const DrivePdo& pdo : pdos_) {
      if (pdo.used && pdo.config.direction == PdoDirection::kTransmit &&
          pdo.config.cob_id == frame.id) {
        HandleTpdo(pdo, frame, now);
        return;
      }
    }
  }
}

void Cia402Drive::CountMalformed(const can::Frame& frame, std::string_view why) {
  ++malformed_frames_;
  // One line a step: a node that sends nothing but bad frames must not flood the log.
  if (malformed_logged_) return;
  malformed_logged_ = true;
  log().Warn("node %u: malformed frame on COB-ID 0x%03X ignored: %.*s (%llu malformed in all)",
             node_, frame.id, static_cast<int>(why.size()), why.data(),
             static_cast<unsigned long long>(malformed_frames_));
}

void Cia402Drive::HandleTpdo(const DrivePdo& pdo, const can::Frame& frame, TimeNs now) {
  const std::size_t count = pdo.config.map.entries().size();
  std::array<std::uint64_t, kMaxPdoMappingEntries> values;
  if (!pdo.config.map.Unpack(frame, std::span(values.data(), count))) {
    char why[96];
    std::snprintf(why, sizeof(why), "%s of %u bytes, its map has %zu", pdo.name.c_str(),
                  static_cast<unsigned>(frame.dlc), pdo.config.map.bytes());
    return CountMalformed(frame, why);
  }
  std::optional<std::int64_t> velocity;
  bool position = false;
  for (std::size_t i = 0; i < count; ++i) {
    switch (pdo.roles[i]) {
      case DriveObject::kStatusword:
        statusword_ = static_cast<std::uint16_t>(values[i]);
        feedback_fresh_ = true;
        break;
      case DriveObject::kModeDisplay:
        mode_display_ = static_cast<std::uint8_t>(values[i]);
        break;
      case DriveObject::kPositionActual:
        position_increments_ = SignExtend(values[i], 32);
        position_known_ = true;
        position = true;
        break;
      case DriveObject::kVelocityActual:
        velocity = SignExtend(values[i], 32);
        break;
      default:
        break;  // RPDO objects: MakeDrivePdos() keeps them out of TPDOs
    }
  }
  msg::Scalar sample;
  sample.header().stamp_ns(static_cast<std::uint64_t>(now));
  if (position) {
    sample.value(units_->Degrees(position_increments_));
    position_.Write(sample);
  }
  if (velocity) {
    sample.value(units_->DegreesPerSecond(*velocity));
    velocity_.Write(sample);
  }
}

void Cia402Drive::ReadInputs(TimeNs now) {
  enable_.ForEachNew([&](const msg::Flag& flag) {
    if (flag.value() && !enable_level_ && !ReactionHolds()) armed_ = true;
    if (!flag.value()) armed_ = false;
    enable_level_ = flag.value();
  });
  fault_reset_.ForEachNew([&](const msg::Flag& flag) {
    if (flag.value() && !fault_reset_level_) fault_reset_requested_ = true;
    fault_reset_level_ = flag.value();
  });
  quick_stop_.ForEachNew([&](const msg::Flag& flag) { quick_stop_level_ = flag.value(); });
  if (target_.HasNew()) {
    const double value = target_.Latest().value();
    target_.ForEachNew([](const msg::Scalar&) {});
    // Profile position hands it over when the handshake allows (StepSetpoint).
    if (phase_ == msg::CIA402_PHASE_OPERATING) {
      target_units_ =
          PositionMode() ? units_->PositionToDrive(value) : units_->VelocityToDrive(value);
    }
  }
  (void)now;
}

void Cia402Drive::StepBringUp(TimeNs now) {
  switch (bring_up_) {
    case BringUp::kReset:
      SendNmt(NmtCommand::kResetCommunication, now);
      link_->SuspendHeartbeat(now);  // 0x1017 is back to its default: the node may not beat
      deadline_ = now + boot_timeout_ms_ * kNsPerMs;
      bring_up_ = BringUp::kWaitBootUp;
      return;
    case BringUp::kWaitBootUp:
      if (boot_up_seen_) {
        bring_up_ = BringUp::kSdo;
        step_ = 0;
        step_issued_ = false;
      } else if (now >= deadline_) {
        FailBringUp(0, 0, now,
                    "node %u: no boot-up frame within %lld ms of NMT reset "
                    "communication; is the node on bus %s, with this id?",
                    node_, static_cast<long long>(boot_timeout_ms_), link_->bus_url().c_str());
        return;
      } else {
        return;
      }
      [[fallthrough]];
    case BringUp::kSdo:
      if (step_ == steps_.size()) {
        SendNmt(NmtCommand::kStart, now);
        deadline_ = now + boot_timeout_ms_ * kNsPerMs;
        bring_up_ = BringUp::kWaitOperational;
        return;
      }
      if (!step_issued_) {
        const SdoStep& step = steps_[step_];
        const bool queued =
            step.direction == SdoDirection::kUpload
                ? sdo_->Upload(step.index, step.subindex, SdoTag())
                : sdo_->Download(step.index, step.subindex,
                                 SdoData::Unsigned(step.value, step.size), SdoTag());
        step_issued_ = queued;
      }
      return;
    case BringUp::kWaitOperational:
      if (link_->nmt_state() == NmtState::kOperational && statusword_) {
        bring_up_ = BringUp::kDone;
        phase_ = msg::CIA402_PHASE_ENABLING;
        log().Info(
            "node %u: verified (device type 0x%08X, vendor 0x%08X, product 0x%08X, "
            "revision 0x%08X, serial 0x%08X), operational, mode %s",
            node_, device_type_, identity_[0], identity_[1], identity_[2], identity_[3],
            std::string(OperationModeName(Mode())).c_str());
        // auto_enable is a first rising edge only while enable has said nothing: a false
        // there (an operator holding the drive) wins.
        if (auto_enable_ && !auto_enable_used_) {
          auto_enable_used_ = true;
          if (!enable_.HasValue()) armed_ = true;
        }
      } else if (now >= deadline_) {
        FailBringUp(0x6041, 0, now,
                    "node %u: not operational with a statusword by TPDO1 within %lld ms of NMT "
                    "start",
                    node_, static_cast<long long>(boot_timeout_ms_));
      }
      return;
    case BringUp::kDone:
      return;
  }
}

void Cia402Drive::HandleSdoResult(const SdoResult& result, TimeNs now) {
  if (phase_ != msg::CIA402_PHASE_BRINGING_UP || bring_up_ != BringUp::kSdo ||
      result.request.tag != SdoTag()) {
    return;  // a transfer of a bring-up that was abandoned
  }
  const SdoStep& step = steps_[step_];
  if (result.outcome != SdoOutcome::kDone) {
    const bool optional = step.check == Check::kMayNotExist &&
                          result.outcome == SdoOutcome::kAborted &&
                          result.abort_code == sdo_abort::kObjectDoesNotExist;
    if (!optional) {
      const std::string text = SdoResultText(node_, result);
      FailBringUp(step.index, result.abort_code, now, "%s", text.c_str());
      return;
    }
  }
  const std::uint64_t value = result.data.AsUnsigned();
  switch (step.check) {
    case Check::kNone:
    case Check::kMayNotExist:
      break;
    case Check::kProfile402:
      device_type_ = static_cast<std::uint32_t>(value);
      if ((value & 0xFFFF) != 402) {
        FailBringUp(step.index, device_type_, now,
                    "node %u: device type 0x1000:00 is 0x%08X, profile %u; a CiA 402 drive "
                    "reports profile 402 in the low 16 bits",
                    node_, device_type_, static_cast<unsigned>(value & 0xFFFF));
        return;
      }
      break;
    case Check::kEquals:
      if (value != step.value) {
        FailBringUp(step.index, static_cast<std::uint32_t>(value), now,
                    "node %u: 0x%04X:%02X reads back as %llu, expected %llu", node_, step.index,
                    step.subindex, static_cast<unsigned long long>(value),
                    static_cast<unsigned long long>(step.value));
        return;
      }
      break;
    case Check::kPdoReadBack: {
      const SdoWrite expected{.index = step.index, .subindex = step.subindex, .value = step.value};
      if (Status checked = CheckPdoReadBack(node_, pdos_[step.pdo].config, expected, value);
          !checked.ok()) {
        FailBringUp(step.index, static_cast<std::uint32_t>(value), now, "%s",
                    checked.message().c_str());
        return;
      }
      break;
    }
  }
  if (step.index == kIdentityIndex)
    identity_[step.subindex - 1] = static_cast<std::uint32_t>(value);
  if (step.index == kProducerHeartbeatTimeIndex && step.direction == SdoDirection::kDownload) {
    link_->RearmHeartbeat(now);  // the node beats from now on: a consumer time to be heard
    heartbeat_expected_ = true;
  }
  ++step_;
  step_issued_ = false;
}

void Cia402Drive::WatchSafety(TimeNs now) {
  if (phase_ == msg::CIA402_PHASE_WAITING_FOR_BUS) return;
  if (link_->bus_off() && safe_reason_ != msg::CIA402_FAULT_BUS_OFF) {
    React(msg::CIA402_FAULT_BUS_OFF, 0, 0, now,
          "node %u: bus %s is bus-off: the drive cannot be commanded and stops by its own "
          "communication-fault reaction; it is verified again once the bus is back",
          node_, link_->bus_url().c_str());
    return;
  }
  if (link_->bus_off()) return;
  // From the NMT reset until 0x1017 is written the node need not beat: the boot timeout and
  // the SDO timeouts watch it, and the master's consumer waits (what it said before the reset
  // is stale until its next step).
  const HeartbeatHealth heartbeat =
      heartbeat_expected_ ? link_->heartbeat() : HeartbeatHealth::kWaiting;
  if ((heartbeat == HeartbeatHealth::kNeverHeard || heartbeat == HeartbeatHealth::kTimedOut) &&
      safe_reason_ != msg::CIA402_FAULT_HEARTBEAT) {
    const std::string text = link_->heartbeat_fault()
                                 ? HeartbeatFaultText(*link_->heartbeat_fault())
                                 : std::string("heartbeat lost");
    React(msg::CIA402_FAULT_HEARTBEAT, kProducerHeartbeatTimeIndex,
          static_cast<std::uint32_t>(heartbeat_consumer_ms_), now, "%s", text.c_str());
    return;
  }
  if (phase_ == msg::CIA402_PHASE_BRINGING_UP || phase_ == msg::CIA402_PHASE_FAILED) return;
  if (statusword_) {
    const std::optional<DriveState> state = DecodeStatusword(*statusword_);
    // On entering Fault only: after a fault reset the statusword shows Fault until the drive
    // acted, and a reset the drive refuses is the transition check's to say.
    const bool fault =
        state && (*state == DriveState::kFault || *state == DriveState::kFaultReactionActive);
    const bool entered = fault && !in_fault_;
    in_fault_ = fault;
    if (entered && safe_reason_ == msg::CIA402_FAULT_NONE) {
      React(msg::CIA402_FAULT_DRIVE_FAULT, kStatuswordIndex, *statusword_, now,
            "node %u: drive fault: statusword 0x6041 = 0x%04X (%s)", node_, *statusword_,
            std::string(DriveStateName(*state)).c_str());
      return;
    }
  }
  // Checked again after a fault reset: a reset while the input is still true is undone at once.
  if (quick_stop_level_ && safe_reason_ == msg::CIA402_FAULT_NONE) {
    React(msg::CIA402_FAULT_QUICK_STOP_INPUT, 0, 0, now,
          "node %u: quick stop requested on input quick_stop", node_);
    return;
  }
  if (phase_ == msg::CIA402_PHASE_OPERATING && command_timeout_ms_ > 0 && target_.connected() &&
      safe_reason_ == msg::CIA402_FAULT_NONE) {
    TimeNs last = operating_since_;
    if (target_.HasValue() && target_.LatestTimeNs() > last) last = target_.LatestTimeNs();
    if (now - last > command_timeout_ms_ * kNsPerMs) {
      React(msg::CIA402_FAULT_STALE_COMMAND, TargetIndex(),
            static_cast<std::uint32_t>((now - last) / kNsPerMs), now,
            "node %u: command stale: no new target (0x%04X) for %.3f ms, command_timeout_ms %lld",
            node_, TargetIndex(), NsToSeconds(now - last) * 1e3,
            static_cast<long long>(command_timeout_ms_));
    }
  }
}

void Cia402Drive::React(Reason reason, std::uint16_t object, std::uint32_t code, TimeNs now,
                        const char* format, ...) {
  char why[kFaultTextBytes];
  va_list args;
  va_start(args, format);
  std::vsnprintf(why, sizeof(why), format, args);
  va_end(args);

  const bool can_command = reason != msg::CIA402_FAULT_BUS_OFF;
  safe_reason_ = reason;
  reaction_at_ = now;
  reaction_confirmed_ = false;
  escalated_ = false;
  armed_ = false;
  ResetSetpoint(setpoint_units_);
  if (phase_ != msg::CIA402_PHASE_BRINGING_UP && phase_ != msg::CIA402_PHASE_FAILED) {
    phase_ = msg::CIA402_PHASE_SAFE_STATE;
  }
  char line[kFaultTextBytes * 2];
  pending_command_.reset();
  if (can_command && statusword_) {
    Command(DriveCommand::kQuickStop, now);
    const std::string_view option = QuickStopOptionText(quick_stop_option_);
    std::snprintf(line, sizeof(line),
                  "%s; safe state: quick stop (0x6040 = 0x%04X, 0x605A option %d: %.*s) within "
                  "%lld ms",
                  why, controlword_, static_cast<int>(quick_stop_option_),
                  static_cast<int>(option.size()), option.data(),
                  static_cast<long long>(safe_state_deadline_ms_));
  } else {
    std::snprintf(line, sizeof(line), "%s", why);
  }
  log().Error("%s", line);
  status_sample_.fault_reason(reason);
  status_sample_.fault_object(object);
  status_sample_.fault_code(code);
  status_sample_.fault_text(line);
  msg::Cia402Fault fault;
  fault.header().stamp_ns(static_cast<std::uint64_t>(now));
  fault.node(node_);
  fault.reason(reason);
  fault.fault_object(object);
  fault.fault_code(code);
  fault.text(line);
  faults_.Write(fault);
}

void Cia402Drive::FailBringUp(std::uint16_t object, std::uint32_t code, TimeNs now,
                              const char* format, ...) {
  char why[kFaultTextBytes];
  va_list args;
  va_start(args, format);
  std::vsnprintf(why, sizeof(why), format, args);
  va_end(args);
  phase_ = msg::CIA402_PHASE_FAILED;
  React(msg::CIA402_FAULT_BRING_UP, object, code, now,
        "%s; bring-up failed: the drive stays disabled (fault_reset starts it again)", why);
}

void Cia402Drive::StepStateMachine(TimeNs now) {
  if (link_->bus_off() || !statusword_) return;
  const std::optional<DriveState> state = DecodeStatusword(*statusword_);
  if (!state) return;

  if (fault_reset_requested_) {
    fault_reset_requested_ = false;
    const Reason reason = safe_reason_;
    if (reason != msg::CIA402_FAULT_NONE) {
      log().Info("node %u: fault reset (%s)", node_,
                 reason == msg::CIA402_FAULT_HEARTBEAT ? "verifying the node again" : "clearing");
    }
    ClearReaction();
    if (reason == msg::CIA402_FAULT_HEARTBEAT) {
      StartBringUp(now);
      return;
    }
    phase_ = msg::CIA402_PHASE_ENABLING;
  }

  if (ReactionHolds()) {
    if (IsSafe(*state)) {
      reaction_confirmed_ = true;
    } else if (!reaction_confirmed_ && !escalated_ &&
               now - reaction_at_ >= safe_state_deadline_ms_ * kNsPerMs) {
      escalated_ = true;
      Command(DriveCommand::kDisableVoltage, now);
      log().Error(
          "node %u: quick stop not confirmed within %lld ms (statusword 0x6041 = 0x%04X, "
          "%s): voltage disabled (0x6040 = 0x%04X)",
          node_, static_cast<long long>(safe_state_deadline_ms_), *statusword_,
          std::string(DriveStateName(*state)).c_str(), controlword_);
      status_sample_.fault_reason(msg::CIA402_FAULT_SAFE_STATE_LATE);
    }
    SendRpdo(now);
    return;
  }

  const DriveState target = armed_ ? DriveState::kOperationEnabled : DriveState::kSwitchedOn;
  if (pending_command_) {
    bool pending = false;
    const Status checked = CheckTransition(node_, pending_from_, *pending_command_, controlword_,
                                           *state, quick_stop_option_, &pending);
    if (!checked.ok()) {
      React(msg::CIA402_FAULT_BRING_UP, kStatuswordIndex, *statusword_, now, "%s",
            checked.message().c_str());
      return;
    }
    if (pending && now - pending_since_ > transition_timeout_ms_ * kNsPerMs) {
      React(msg::CIA402_FAULT_BRING_UP, kStatuswordIndex, *statusword_, now,
            "node %u: %s (0x6040 = 0x%04X) not taken within %lld ms: statusword 0x6041 = "
            "0x%04X (%s)",
            node_, std::string(DriveCommandName(*pending_command_)).c_str(), controlword_,
            static_cast<long long>(transition_timeout_ms_), *statusword_,
            std::string(DriveStateName(*state)).c_str());
      return;
    }
    if (!pending) pending_command_.reset();
  }
  if (!pending_command_) {
    // From Quick stop active to Switched on by Switch on disabled (12, 2, 3), not through
    // Operation enabled, where the drive would creep to the whole-increment hold position.
    const std::optional<DriveCommand> next = NextCommand(*state, target, quick_stop_option_);
    if (next) {
      // Hold where the drive is while enabling, so that Operation enabled does not jump.
      if (*next == DriveCommand::kEnableOperation) {
        target_units_ = PositionMode() ? static_cast<std::int32_t>(position_increments_) : 0;
        ResetSetpoint(target_units_);
      }
      if (*next == DriveCommand::kFaultReset && (controlword_ & 0x0080) != 0) {
        controlword_ &= static_cast<std::uint16_t>(~0x0080);  // the edge needs bit 7 low first
      } else {
        Command(*next, now);
        pending_command_ = *next;
        pending_from_ = *state;
        pending_since_ = now;
      }
    }
  }
  const bool operating = *state == DriveState::kOperationEnabled;
  if (operating && phase_ != msg::CIA402_PHASE_OPERATING) operating_since_ = now;
  phase_ = operating ? msg::CIA402_PHASE_OPERATING
                     : (target == DriveState::kSwitchedOn && *state == DriveState::kSwitchedOn
                            ? msg::CIA402_PHASE_READY
                            : msg::CIA402_PHASE_ENABLING);
  if (operating && mode_ == DriveMode::kProfilePosition) StepSetpoint(now);
  SendRpdo(now);
}

void Cia402Drive::StepSetpoint(TimeNs now) {
  const bool acknowledged = (*statusword_ & kSetpointAcknowledge) != 0;
  if (setpoint_ != Setpoint::kIdle && now - setpoint_since_ > transition_timeout_ms_ * kNsPerMs) {
    const bool sent = setpoint_ == Setpoint::kSent;
    React(msg::CIA402_FAULT_BRING_UP, kStatuswordIndex, *statusword_, now,
          "node %u: profile position set-point %d (0x607A) %s within %lld ms: statusword "
          "0x6041 = 0x%04X, bit 12 (set-point acknowledge) %s",
          node_, setpoint_units_, sent ? "not acknowledged" : "acknowledge not withdrawn",
          static_cast<long long>(transition_timeout_ms_), *statusword_,
          sent ? "never set after bit 4 (new set-point)" : "still set after bit 4 was cleared");
    return;
  }
  switch (setpoint_) {
    case Setpoint::kIdle:
      // A new set-point only once the drive withdrew its last acknowledge.
      if (target_units_ != setpoint_units_ && !acknowledged) {
        setpoint_units_ = target_units_;
        setpoint_ = Setpoint::kSent;
        setpoint_since_ = now;
      }
      return;
    case Setpoint::kSent:
      if (acknowledged) {
        setpoint_ = Setpoint::kAcknowledged;
        setpoint_since_ = now;
      }
      return;
    case Setpoint::kAcknowledged:
      if (!acknowledged) setpoint_ = Setpoint::kIdle;
      return;
  }
}

void Cia402Drive::ResetSetpoint(std::int32_t units) {
  setpoint_ = Setpoint::kIdle;
  setpoint_units_ = units;
}

bool Cia402Drive::TargetReached() const {
  if (phase_ != msg::CIA402_PHASE_OPERATING || ReactionHolds() || !statusword_ ||
      (*statusword_ & statusword::kTargetReached) == 0) {
    return false;
  }
  switch (mode_) {
    case DriveMode::kProfilePosition:  // the acknowledge says the drive has the set-point
      return setpoint_ == Setpoint::kIdle && setpoint_units_ == target_units_;
    case DriveMode::kProfileVelocity:
      return target_age_steps_ >= kTargetLatencySteps;
    case DriveMode::kCsp:
    case DriveMode::kCsv:
      return false;
  }
  return false;
}

void Cia402Drive::ClearReaction() {
  safe_reason_ = msg::CIA402_FAULT_NONE;
  pending_command_.reset();
  status_sample_.fault_reason(msg::CIA402_FAULT_NONE);
  status_sample_.fault_object(0);
  status_sample_.fault_code(0);
  status_sample_.fault_text("");
}

void Cia402Drive::Command(DriveCommand command, TimeNs now) {
  // A fault reset needs bit 7's rising edge: NextControlword sends bit 7 clear first.
  controlword_ = Controlword(command, controlword_);
  (void)now;
}

void Cia402Drive::SendRpdo(TimeNs now) {
  std::uint16_t controlword = controlword_;
  const bool operating = phase_ == msg::CIA402_PHASE_OPERATING && !ReactionHolds();
  std::int32_t target = operating ? target_units_ : last_sent_target_;
  if (!operating && !PositionMode()) target = 0;
  if (!operating && position_known_ && PositionMode()) {
    target = static_cast<std::int32_t>(position_increments_);
  }
  if (mode_ == DriveMode::kProfilePosition && operating) {
    target = setpoint_units_;
    if (setpoint_ == Setpoint::kSent) controlword |= kNewSetpointBits;
  }
  const DrivePdo& rpdo = pdos_[kRpdo1];
  const std::size_t count = rpdo.config.map.entries().size();
  std::array<std::uint64_t, kMaxPdoMappingEntries> values;
  for (std::size_t i = 0; i < count; ++i) {
    values[i] = rpdo.roles[i] == DriveObject::kControlword ? controlword
                                                           : static_cast<std::uint32_t>(target);
  }
  can::Frame frame;
  frame.id = rpdo.config.cob_id;
  rpdo.config.map.Pack(std::span(values.data(), count), frame);
  Send(frame, now);
  if (target != last_sent_target_) target_age_steps_ = 0;
  if (target_age_steps_ < kTargetLatencySteps) ++target_age_steps_;
  last_sent_target_ = target;
}

void Cia402Drive::SendNmt(NmtCommand command, TimeNs now) {
  Send(EncodeNmt({.command = command, .node = node_}), now);
}

void Cia402Drive::Send(const can::Frame& frame, TimeNs now) {
  const can::SendResult result = link_->Send(frame, now);
  if (result != can::SendResult::kQueued && !link_->bus_off()) {
    log().Warn("node %u: frame 0x%03X not sent: %s", node_, frame.id, can::SendResultName(result));
  }
}

void Cia402Drive::Publish(TimeNs now) {
  msg::Cia402Status& status = status_sample_;
  status.header().stamp_ns(static_cast<std::uint64_t>(now));
  status.node(node_);
  status.phase(phase_);
  const std::optional<DriveState> state =
      statusword_ ? DecodeStatusword(*statusword_) : std::nullopt;
  status.state(ToMessage(state.value_or(DriveState::kNotReadyToSwitchOn)));
  status.statusword(statusword_.value_or(0));
  status.controlword(controlword_);
  status.mode_display(mode_display_);
  status.feedback_fresh(feedback_fresh_);
  status.target_reached(TargetReached());
  status.malformed_frames(malformed_frames_);
  status_.Write(status);
}

}  // namespace plexus::canopen
