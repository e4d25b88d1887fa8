// File: canopen/cia402_drive/cia402_drive.h
//
// canopen/Cia402Drive: one CiA 402 drive (node 1..127) on the bus of a canopen/Master. It steps
// once per SYNC cycle, after the master: its `sync` input is bound to the master's `sync` output
// topic, and every sample there triggers it. It talks to its node through the canopen::Network
// link of its `bus` (network.h), whichever of master and drive is configured first.
//
// Bring-up (over SDO, each transfer with the node's timeout and retries, each result checked):
// NMT reset communication and the boot-up frame; device type 0x1000 (profile 402) and identity
// 0x1018:1..4; heartbeat producer 0x1017 (read back; the master consumes it from this write on);
// the PDOs of its tpdo1_*, tpdo2_* and rpdo1_* parameters (drive_pdos.h; by default TPDO1 = 0x6041
// + 0x6061, TPDO2 = 0x6064 + 0x606C, both every SYNC, RPDO1 = 0x6040 + the mode's target, 0x607A or
// 0x60FF, latched at SYNC), TPDO3/4 invalidated, each written in CiA 301's order (pdo.h) and read
// back; quick-stop option 0x605A (read back); in profile position the profile velocity 0x6081,
// and in both profile modes the acceleration 0x6083 and deceleration 0x6084 (each read back);
// mode 0x6060, checked in 0x6061; NMT start; then the
// CiA 402 state machine to Switched on, each transition checked (cia402.h), and to Operation
// enabled once enabled. Feedback comes only by TPDO at SYNC, never by SDO polling, decoded by the
// configured maps.
//
// Modes. csp and csv send the target every SYNC (the drive's loops follow it; a trajectory).
// profile_velocity sends the target velocity every SYNC; the drive ramps to it with 0x6083 and
// 0x6084. profile_position hands each new target over by CiA 402-2's set-point handshake: the
// target with controlword bit 4 (new set-point) and bit 5 (change set immediately), bit 4 held
// until the statusword shows bit 12 (set-point acknowledge), then cleared, and the next target
// only once bit 12 fell again; the drive runs its trapezoid (0x6081, 0x6083, 0x6084) to it. Bit 5
// is always set, not a parameter: the target input is one value, the latest command, and a
// buffered set-point (bit 5 clear) would first finish a move the graph has already replaced.
// A handshake step not seen within transition_timeout_ms is a fault like a refused transition.
// `status.target_reached` is statusword bit 10 in the profile modes, once the drive has the
// latest target (always false in csp and csv, where bit 10 means nothing).
//
// Safety: a drive fault (statusword), an EMCY, a lost heartbeat, a bus-off or a stale command
// sends the drive to its safe state (quick stop with the configured option, by default the one
// that holds position; voltage disabled when the quick stop is not confirmed within
// `safe_state_deadline_ms`), said in one log line naming node, object and code, on `faults` and in
// `status`. So does a true `quick_stop` input (another drive's fault or a lost sensor, raised by
// an interlock such as std/Watchdog), which holds the safe state for as long as it stays true. A
// rising edge on `fault_reset` clears it (and verifies the node again after a lost heartbeat, a
// bus-off or a failed bring-up); the drive goes to Switched on by Switch on disabled, never through
// Operation enabled (where it would follow a target); Operation enabled again needs a new rising
// edge on `enable`. `auto_enable` stands for the first rising edge only while the `enable` input
// has had no sample: once it has one, the input decides. After a bus restart the node is verified
// again, and nothing moves before re-enable.
//
// Malformed frames: an EMCY, heartbeat or TPDO of the node that does not decode (wrong DLC, a
// remote frame, a TPDO shorter than its map) changes nothing, counts in `status.malformed_frames`
// and is logged with its COB-ID and what is wrong (one line a step at most).
//
// Example (graph; the master's sync output topic is "neck/sync"):
//   <component name="yaw" type="canopen/Cia402Drive">
//     <param name="bus" value="virtual:neck"/>
//     <param name="node_id" value="1"/>
//     <param name="mode" value="csp"/>
//     <param name="gear_ratio" value="3.7"/>
//     <input port="sync" topic="neck/sync"/>
//     <input port="target" topic="yaw/target_deg"/>
//     <output port="position" topic="yaw/position_deg"/>
//   </component>
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "canopen/cia402_drive/drive_pdos.h"
#include "canopen/network/network.h"
#include "canopen/units/units.h"
#include "plexus/canopen/cia402.h"
#include "plexus/canopen/emcy.h"
#include "plexus/canopen/pdo.h"
#include "plexus/canopen/sdo_client.h"
#include "plexus/component.h"
#include "plexus/msg/canopen.h"
#include "plexus/msg/signals.h"

namespace plexus::canopen {

enum class DriveProfile : std::uint8_t { kIpos, kGeneric };
enum class DriveMode : std::uint8_t { kProfilePosition, kProfileVelocity, kCsp, kCsv };

class Cia402Drive final : public Component {
 public:
  Cia402Drive();

  Status CheckParameters() const override;
  // "CAN node N on BUS" and "COB-ID 0x... on BUS" for every identifier the node uses: its PDOs,
  // SDO response and request, EMCY and heartbeat.
  std::vector<Claim> Claims() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Cleanup() override;

  const Input<msg::CanopenSync>& sync() const { return sync_; }
  const Input<msg::Scalar>& target() const { return target_; }
  const Input<msg::Flag>& enable() const { return enable_; }
  const Input<msg::Flag>& fault_reset() const { return fault_reset_; }
  const Input<msg::Flag>& quick_stop() const { return quick_stop_; }
  const Output<msg::Scalar>& position() const { return position_; }
  const Output<msg::Scalar>& velocity() const { return velocity_; }
  const Output<msg::Cia402Status>& status() const { return status_; }
  const Output<msg::Cia402Fault>& faults() const { return faults_; }

 private:
  // One SDO transfer of the bring-up and what its result must be.
  enum class Check : std::uint8_t {
    kNone,
    kProfile402,   // 0x1000: the low 16 bits are 402
    kEquals,       // the value read is `value`
    kPdoReadBack,  // CheckPdoReadBack against pdos_[pdo]
    kMayNotExist,  // a write that may abort with "object does not exist" (optional PDOs)
  };
  struct SdoStep {
    SdoDirection direction = SdoDirection::kUpload;
    std::uint16_t index = 0;
    std::uint8_t subindex = 0;
    std::uint64_t value = 0;
    std::uint8_t size = 0;
    Check check = Check::kNone;
    std::size_t pdo = 0;
  };
  enum class BringUp : std::uint8_t { kReset, kWaitBootUp, kSdo, kWaitOperational, kDone };
  using Reason = msg::Cia402FaultReason;

  // The three parameters of one PDO, as references to their values.
  struct PdoParameters {
    std::string_view name;
    PdoDirection direction;
    int number;
    const std::string& map;
    const std::string& cob_id;
    const std::int64_t& transmission_type;
  };
  PdoParameters DeclarePdo(std::string_view name, PdoDirection direction, int number,
                           std::string default_map, std::string map_doc);
  // TPDO1, TPDO2 and RPDO1 from the parameters.
  Result<std::vector<DrivePdo>> ConfiguredPdos() const;
  Status BuildBringUp();
  void StartBringUp(TimeNs now);
  void Handle(const can::Frame& frame, TimeNs now);
  void HandleTpdo(const DrivePdo& pdo, const can::Frame& frame, TimeNs now);
  // A frame on one of the node's COB-IDs that does not decode: counted in status, logged.
  void CountMalformed(const can::Frame& frame, std::string_view why);
  void ReadInputs(TimeNs now);
  void StepBringUp(TimeNs now);
  void HandleSdoResult(const SdoResult& result, TimeNs now);
  void StepStateMachine(TimeNs now);
  void WatchSafety(TimeNs now);
  void React(Reason reason, std::uint16_t object, std::uint32_t code, TimeNs now,
             const char* format, ...) __attribute__((format(printf, 6, 7)));
  void FailBringUp(std::uint16_t object, std::uint32_t code, TimeNs now, const char* format, ...)
      __attribute__((format(printf, 5, 6)));
  void ClearReaction();
  void Command(DriveCommand command, TimeNs now);
  // The tag of the present step's transfer: results of an abandoned bring-up never match it.
  std::uint32_t SdoTag() const { return static_cast<std::uint32_t>(bring_up_count_ << 16 | step_); }
  // Profile position: the next step of the set-point handshake, from the last statusword.
  void StepSetpoint(TimeNs now);
  void ResetSetpoint(std::int32_t units);
  bool TargetReached() const;
  Status CheckProfileParameter(const DriveUnits& units, std::string_view name, double value,
                               std::uint16_t index, double max) const;
  DriveUnits Units() const;
  void SendRpdo(TimeNs now);
  void SendNmt(NmtCommand command, TimeNs now);
  void Send(const can::Frame& frame, TimeNs now);
  void Publish(TimeNs now);
  bool ReactionHolds() const { return safe_reason_ != msg::CIA402_FAULT_NONE; }
  bool PositionMode() const {
    return mode_ == DriveMode::kProfilePosition || mode_ == DriveMode::kCsp;
  }
  std::uint16_t TargetIndex() const;
  OperationMode Mode() const;

  // ---- Parameters. ----
  const std::string& bus_url_ = DeclareString(
      "bus", {.doc = "the master's bus URL; its ?options may be left out (virtual:neck)"});
  const std::int64_t& node_id_ =
      DeclareInteger("node_id", {.min = 1, .max = 127, .doc = "the drive's CANopen node id"});
  const DriveProfile& profile_ = DeclareEnum<DriveProfile>(
      "profile", {.choices = {{"ipos", DriveProfile::kIpos}, {"generic", DriveProfile::kGeneric}},
                  .default_value = DriveProfile::kIpos,
                  .doc = "ipos: Technosoft iPOS units and EMCY texts; generic: CiA 402 with "
                         "velocity in increments/s"});
  const DriveMode& mode_ = DeclareEnum<DriveMode>(
      "mode", {.choices = {{"profile_position", DriveMode::kProfilePosition},
                           {"profile_velocity", DriveMode::kProfileVelocity},
                           {"csp", DriveMode::kCsp},
                           {"csv", DriveMode::kCsv}},
               .default_value = DriveMode::kCsp,
               .doc = "mode of operation (0x6060): target is deg (position modes) or deg/s"});
  const double& encoder_lines_ = DeclareReal(
      "encoder_lines", {.default_value = 2000.0,
                        .min = 1.0,
                        .unit = "lines",
                        .doc = "motor encoder lines per revolution (4 increments each)"});
  const double& gear_ratio_ = DeclareReal(
      "gear_ratio",
      {.default_value = 1.0, .min = 1e-6, .doc = "motor revolutions per output-shaft revolution"});
  const double& slow_loop_ms_ = DeclareReal(
      "slow_loop_ms", {.default_value = 1.0,
                       .min = 1e-3,
                       .max = 1000.0,
                       .unit = "ms",
                       .doc = "iPOS slow-loop sampling period: its velocity unit is increments "
                              "per sample (16.16)"});
  const std::int64_t& sdo_timeout_ms_ =
      DeclareInteger("sdo_timeout_ms", {.default_value = 100,
                                        .min = 1,
                                        .max = 60'000,
                                        .unit = "ms",
                                        .doc = "time for the node to answer one SDO request"});
  const std::int64_t& sdo_retries_ = DeclareInteger(
      "sdo_retries",
      {.default_value = 2, .min = 0, .max = 10, .doc = "further attempts after an SDO timeout"});
  const std::int64_t& boot_timeout_ms_ = DeclareInteger(
      "boot_timeout_ms", {.default_value = 2000,
                          .min = 1,
                          .max = 60'000,
                          .unit = "ms",
                          .doc = "time for the boot-up frame after the NMT reset, and for the "
                                 "node to report operational after NMT start"});
  const std::int64_t& heartbeat_producer_ms_ = DeclareInteger(
      "heartbeat_producer_ms", {.default_value = 100,
                                .min = 1,
                                .max = 65535,
                                .unit = "ms",
                                .doc = "the node's heartbeat period, written to 0x1017"});
  const std::int64_t& heartbeat_consumer_ms_ = DeclareInteger(
      "heartbeat_consumer_ms", {.default_value = 250,
                                .min = 1,
                                .max = 65535,
                                .unit = "ms",
                                .doc = "silence after which the master calls the node lost; "
                                       "more than heartbeat_producer_ms"});
  const std::int64_t& transition_timeout_ms_ = DeclareInteger(
      "transition_timeout_ms", {.default_value = 500,
                                .min = 1,
                                .max = 60'000,
                                .unit = "ms",
                                .doc = "time for each CiA 402 transition to show in the "
                                       "statusword"});
  const std::int64_t& command_timeout_ms_ = DeclareInteger(
      "command_timeout_ms", {.default_value = 100,
                             .min = 0,
                             .max = 60'000,
                             .unit = "ms",
                             .doc = "while enabled, a target older than this is stale: safe "
                                    "state; 0: no check (also when target is not bound)"});
  const std::int64_t& safe_state_deadline_ms_ = DeclareInteger(
      "safe_state_deadline_ms", {.default_value = 50,
                                 .min = 1,
                                 .max = 10'000,
                                 .unit = "ms",
                                 .doc = "time for the quick stop to show in the statusword; "
                                        "voltage is disabled when it does not"});
  const QuickStopOption& quick_stop_option_ = DeclareEnum<QuickStopOption>(
      "quick_stop_option",
      {.choices = {{"quick_stop_ramp_and_hold", QuickStopOption::kQuickStopRampAndHold},
                   {"slow_down_ramp_and_hold", QuickStopOption::kSlowDownRampAndHold},
                   {"quick_stop_ramp_then_disable", QuickStopOption::kQuickStopRampThenDisable},
                   {"slow_down_ramp_then_disable", QuickStopOption::kSlowDownRampThenDisable},
                   {"disable_drive", QuickStopOption::kDisableDrive}},
       .default_value = kHoldPositionQuickStop,
       .doc = "0x605A; the default stops on the quick-stop ramp and holds position (a spring "
              "neck must not fall)"});
  const bool& auto_enable_ = DeclareBool(
      "auto_enable", {.default_value = false,
                      .doc = "enable once after the first bring-up, as a rising edge of enable "
                             "would, unless enable has had a sample (then it decides: false "
                             "holds Switched on); never after a safety reaction"});
  // The profile (CiA 402-2 6.4, 6.5), at the output shaft, written at bring-up in the profile
  // modes: 0x6081 in profile_position, 0x6083 and 0x6084 in both. CheckParameters() refuses a
  // value that does not fit the UNSIGNED32 object in the drive's units, or rounds to 0.
  const double& profile_velocity_ = DeclareReal(
      "profile_velocity", {.default_value = 30.0,
                           .min = 0.0,
                           .unit = "deg/s",
                           .doc = "profile_position: the trapezoid's top speed (0x6081)"});
  const double& profile_acceleration_ =
      DeclareReal("profile_acceleration", {.default_value = 100.0,
                                           .min = 0.0,
                                           .unit = "deg/s^2",
                                           .doc = "profile modes: the ramp up to speed (0x6083)"});
  const double& profile_deceleration_ = DeclareReal(
      "profile_deceleration", {.default_value = 100.0,
                               .min = 0.0,
                               .unit = "deg/s^2",
                               .doc = "profile modes: the ramp down, to a stop at the target "
                                      "position or to a lower speed (0x6084)"});
  // The PDOs (drive_pdos.h): NAME_map, NAME_cob_id, NAME_transmission_type each. The feedback
  // objects may sit in either TPDO, 64 bits each at most.
  const PdoParameters tpdo1_ =
      DeclarePdo("tpdo1", PdoDirection::kTransmit, 1, "0x6041:00/16, 0x6061:00/8",
                 "TPDO1's objects, INDEX:SUBINDEX/BITS each, 64 bits in all: any of 0x6041:00/16 "
                 "statusword, 0x6061:00/8 mode display, 0x6064:00/32 position, 0x606C:00/32 "
                 "velocity; empty: TPDO1 unused");
  const PdoParameters tpdo2_ =
      DeclarePdo("tpdo2", PdoDirection::kTransmit, 2, "0x6064:00/32, 0x606C:00/32",
                 "TPDO2's objects, as tpdo1_map; together they must map the statusword and the "
                 "position; empty: TPDO2 unused");
  const PdoParameters rpdo1_ =
      DeclarePdo("rpdo1", PdoDirection::kReceive, 1, "",
                 "RPDO1's objects: 0x6040:00/16 controlword and the mode's target, 0x607A:00/32 "
                 "(position modes) or 0x60FF:00/32 (velocity modes), in either order; empty: the "
                 "controlword, then the target");

  // ---- Ports. ----
  Input<msg::CanopenSync>& sync_ = DeclareInput<msg::CanopenSync>(
      "sync", {.doc = "the master's sync output: one step per SYNC cycle, after the master"});
  // Not feedthrough: the position and velocity a step writes come from the TPDOs of the
  // previous SYNC, the target goes out in the RPDO; so a loop closed around the drive (a host-side
  // position controller) needs no delay block.
  Input<msg::Scalar>& target_ = DeclareInput<msg::Scalar>(
      "target", {.doc = "deg (position modes) or deg/s (velocity modes) at the output shaft",
                 .required = false,
                 .direct_feedthrough = false});
  Input<msg::Flag>& enable_ = DeclareInput<msg::Flag>(
      "enable",
      {.doc = "a rising edge enables operation; false disables (Switched on)", .required = false});
  Input<msg::Flag>& fault_reset_ = DeclareInput<msg::Flag>(
      "fault_reset", {.doc = "a rising edge resets a fault or safety reaction", .required = false});
  Input<msg::Flag>& quick_stop_ = DeclareInput<msg::Flag>(
      "quick_stop", {.doc = "true sends the drive to its safe state and holds it there (a fault "
                            "reset takes effect once it is false): an interlock's output",
                     .required = false});
  Output<msg::Scalar>& position_ = DeclareOutput<msg::Scalar>(
      "position", {.doc = "output-shaft position (deg), from TPDO2 at each SYNC"});
  Output<msg::Scalar>& velocity_ = DeclareOutput<msg::Scalar>(
      "velocity", {.doc = "output-shaft velocity (deg/s), from TPDO2 at each SYNC"});
  Output<msg::Cia402Status>& status_ = DeclareOutput<msg::Cia402Status>(
      "status", {.doc = "phase, CiA 402 state, statusword, mode and the last fault, every step"});
  Output<msg::Cia402Fault>& faults_ = DeclareOutput<msg::Cia402Fault>(
      "faults", {.doc = "each safety reaction and bring-up failure, when it happens"});

  // ---- Configured. ----
  NodeId node_ = 0;
  std::shared_ptr<Network> network_;
  NodeLink* link_ = nullptr;
  std::optional<SdoClient> sdo_;
  std::optional<DriveUnits> units_;
  std::vector<DrivePdo> pdos_;  // TPDO1, TPDO2, RPDO1 (kRpdo1)
  std::vector<SdoStep> steps_;
  EmcyProfile emcy_profile_ = EmcyProfile::kTechnosoftIpos;

  // ---- Running. ----
  msg::Cia402Phase phase_ = msg::CIA402_PHASE_WAITING_FOR_BUS;
  BringUp bring_up_ = BringUp::kReset;
  std::size_t step_ = 0;
  std::uint32_t bring_up_count_ = 0;
  bool step_issued_ = false;
  TimeNs deadline_ = 0;
  bool boot_up_seen_ = false;
  bool heartbeat_expected_ = false;  // 0x1017 written since the last NMT reset
  std::uint64_t generation_ = 0;
  std::array<std::uint32_t, 4> identity_{};
  std::uint32_t device_type_ = 0;

  std::optional<std::uint16_t> statusword_;
  bool in_fault_ = false;  // the last statusword showed Fault or Fault reaction active
  std::uint8_t mode_display_ = 0;
  std::int64_t position_increments_ = 0;
  bool feedback_fresh_ = false;
  std::uint64_t malformed_frames_ = 0;  // EMCY, heartbeat and TPDO frames that did not decode
  bool malformed_logged_ = false;       // this step
  bool position_known_ = false;
  std::uint16_t controlword_ = 0;  // the state bits (0-3, 7) the drive was last sent
  std::optional<DriveCommand> pending_command_;
  DriveState pending_from_ = DriveState::kNotReadyToSwitchOn;
  TimeNs pending_since_ = 0;
  std::int32_t target_units_ = 0;  // the latest target, in drive units
  std::int32_t last_sent_target_ = 0;
  int target_age_steps_ = 0;  // steps since the target sent last changed (saturates)
  // Profile position's set-point handshake: kSent holds bit 4 until bit 12 shows, kAcknowledged
  // waits with bit 4 clear for bit 12 to fall; setpoint_units_ is the target handed over.
  enum class Setpoint : std::uint8_t { kIdle, kSent, kAcknowledged };
  Setpoint setpoint_ = Setpoint::kIdle;
  std::int32_t setpoint_units_ = 0;
  TimeNs setpoint_since_ = 0;

  bool armed_ = false;  // an enable edge since the last reaction or verification
  bool auto_enable_used_ = false;
  bool enable_level_ = false;
  bool fault_reset_level_ = false;
  bool quick_stop_level_ = false;
  bool fault_reset_requested_ = false;
  TimeNs operating_since_ = 0;

  Reason safe_reason_ = msg::CIA402_FAULT_NONE;
  TimeNs reaction_at_ = 0;
  bool reaction_confirmed_ = false;
  bool escalated_ = false;

  msg::Cia402Status status_sample_;
};

}  // namespace plexus::canopen
