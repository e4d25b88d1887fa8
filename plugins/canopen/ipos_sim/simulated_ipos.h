// File: canopen/ipos_sim/simulated_ipos.h
//
// A simulated Technosoft iPOS4808 drive as pure code: CAN frames in, frames out, graph time as
// arguments, no I/O, no clock, deterministic. What the component canopen/SimulatedIposDrive and
// the program plexus_ipos_sim put on a bus, and what the CANopen master is tested against.
// It has an NMT slave (boot-up, states, reset node and communication), a heartbeat producer
// (0x1017), the object dictionary of the iPOS objects a master uses (README.md lists them) with
// access rights and mappability, an SDO server with the real abort codes, a PDO engine (SYNC
// every n-th, acyclic, event-driven with inhibit time and event timer; synchronous RPDOs applied
// at the next SYNC), an EMCY producer, the CiA 402 state machine with quick stop per 0x605A,
// modes profile position (1), profile velocity (3), CSP (8) and CSV (9) driving the paper's
// motor model (motor_model.h), and a following-error fault (0x6065 for 0x6066 ms: EMCY 0x8611).
// Tests and graphs inject faults: a drive fault, an EMCY, silence (heartbeat loss), dropped SDO
// responses. Malformed frames are counted per kind, the last one kept; never a crash.
// Handle(), Advance() and NextOutput() neither allocate nor block.
//
// Example:
//   SimulatedIpos drive({.node = 1});
//   drive.PowerOn(now);                               // queues the boot-up frame
//   drive.Handle(frame, now);                         // every frame received by `now`
//   drive.Advance(now);                               // slow-loop samples up to `now`
//   while (std::optional<can::Frame> out = drive.NextOutput()) bus.Send(*out, now);
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "canopen/ipos_sim/motor_model.h"
#include "canopen/units/units.h"
#include "plexus/can/frame.h"
#include "plexus/canopen/cia402.h"
#include "plexus/canopen/nmt.h"
#include "plexus/canopen/od.h"
#include "plexus/canopen/pdo.h"
#include "plexus/canopen/sdo_server.h"
#include "plexus/result.h"
#include "plexus/time.h"

namespace plexus::ipos_sim {

// Objects beyond the CiA 402 ones cia402.h names.
inline constexpr std::uint16_t kDeviceTypeIndex = 0x1000;
inline constexpr std::uint16_t kIdentityIndex = 0x1018;
inline constexpr std::uint16_t kErrorCodeIndex = 0x603F;
inline constexpr std::uint16_t kPositionActualIndex = 0x6064;
inline constexpr std::uint16_t kFollowingErrorWindowIndex = 0x6065;
inline constexpr std::uint16_t kFollowingErrorTimeoutIndex = 0x6066;
inline constexpr std::uint16_t kPositionWindowIndex = 0x6067;
inline constexpr std::uint16_t kVelocityActualIndex = 0x606C;
inline constexpr std::uint16_t kTargetPositionIndex = 0x607A;
inline constexpr std::uint16_t kProfileVelocityIndex = 0x6081;
inline constexpr std::uint16_t kProfileAccelerationIndex = 0x6083;
inline constexpr std::uint16_t kProfileDecelerationIndex = 0x6084;
inline constexpr std::uint16_t kQuickStopDecelerationIndex = 0x6085;
inline constexpr std::uint16_t kFollowingErrorActualIndex = 0x60F4;
inline constexpr std::uint16_t kTargetVelocityIndex = 0x60FF;
inline constexpr std::uint16_t kSupportedModesIndex = 0x6502;

// CiA 402 device type: profile 402, servo drive (CiA 402-2, object 0x1000).
inline constexpr std::uint32_t kDeviceType = 0x00020192;
// Technosoft's CiA vendor id (not verified against the CiA list); the product code is a
// placeholder: iPOS4808's was not found (README.md).
inline constexpr std::uint32_t kTechnosoftVendorId = 0x000001A3;
inline constexpr std::uint32_t kSimulatedProductCode = 0x00004808;

// EMCY codes the simulator raises (emcy.h has their texts).
inline constexpr std::uint16_t kFollowingErrorEmcy = 0x8611;
inline constexpr std::uint16_t kWrongModeEmcy = 0xFF04;       // iPOS: wrong 0x6060 mode
inline constexpr std::uint16_t kPdoLengthErrorEmcy = 0x8210;  // RPDO shorter than its map
inline constexpr std::uint16_t kPdoLengthExceededEmcy = 0x8220;
inline constexpr std::uint16_t kSyncLengthEmcy = 0x8240;  // SYNC of another DLC than 0/1

struct SimulatedIposConfig {
  canopen::NodeId node = 1;
  TimeNs slow_loop_period_ns = 1'000'000;  // the drive's slow loop: motor model and units
  double encoder_lines = 500;
  double gear_ratio = 3.7;
  double motor_pole_rad_s = 54.89;
  // CSP and PP: the position loop, output-shaft rpm per degree of error times 6 (1/s).
  double position_gain_per_s = 20.0;
  std::uint16_t heartbeat_ms = 0;  // 0x1017 after a reset
  std::uint32_t serial_number = 1;
  TimeNs sdo_timeout_ns = 1'000'000'000;
};

// The kinds of malformed or unexpected frame the drive counts (FrameErrorName gives the names).
enum class FrameError : std::uint8_t {
  kWrongDlc,         // NMT not 2 bytes, SYNC above 1, SDO not 8, an RPDO shorter than its map
  kUnexpectedCobId,  // this node's id on a service it transmits: another node has its id
  kRemoteFrame,      // RTR: node guarding and RTR PDOs are not implemented
  kBadNmtCommand,    // an NMT command specifier CiA 301 does not define
  kSdoProtocol,      // bad command specifier, toggle bit, segment with no transfer, bad length
  kSdoTimeout,       // a segmented transfer the client left unfinished
  kUnsupportedMode,  // 0x6060 written with a mode the drive lacks
};
inline constexpr std::size_t kFrameErrorCount = 7;
std::string_view FrameErrorName(FrameError error);  // "wrong DLC", ...

// The last malformed frame, with where it went wrong.
struct FrameErrorRecord {
  FrameError kind = FrameError::kWrongDlc;
  std::uint32_t cob_id = 0;
  std::uint8_t dlc = 0;
  int byte = -1;            // the offending byte's offset, or -1 (the frame as a whole)
  std::uint16_t index = 0;  // SDO: the object
  std::uint8_t subindex = 0;
  std::uint32_t sdo_abort = 0;  // SDO: the abort sent, or 0
  TimeNs at = 0;
};
// "node 1: wrong DLC on COB-ID 0x601 at 0.250000 s: 7 bytes, SDO requests have 8 (byte 7)".
std::string FrameErrorText(canopen::NodeId node, const FrameErrorRecord& record);

struct SimulatedIposCounters {
  std::array<std::uint64_t, kFrameErrorCount> frame_errors{};
  std::uint64_t frames_in = 0;
  std::uint64_t frames_out = 0;
  std::uint64_t ignored = 0;                // other nodes' traffic, ids outside the predefined set
  std::uint64_t output_overflows = 0;       // frames lost because NextOutput() was not drained
  std::uint64_t sdo_responses_dropped = 0;  // injected
  std::uint64_t syncs = 0;
  std::uint64_t slow_loop_samples = 0;

  std::uint64_t FrameErrors() const;
};

class SimulatedIpos {
 public:
  // The dictionary is built here (this allocates; nothing after it does).
  explicit SimulatedIpos(const SimulatedIposConfig& config);
  SimulatedIpos(const SimulatedIpos&) = delete;
  SimulatedIpos& operator=(const SimulatedIpos&) = delete;

  // Power-on at `now`: transitions 0 and 1, the boot-up frame, then pre-operational.
  void PowerOn(TimeNs now);
  // A frame received at `now` (after Advance(now): slow-loop samples due by then run first).
  void Handle(const can::Frame& frame, TimeNs now);
  // Runs the slow-loop samples due by `now`: motor, modes, monitoring, heartbeat, event PDOs.
  void Advance(TimeNs now);
  // The next frame to send, oldest first.
  std::optional<can::Frame> NextOutput();

  // Fault injection (before or between calls; not from a real-time path: they may refuse with
  // a sentence). Times are graph time.
  // A drive fault with `error_code` (EMCY, Fault) at `at`; its cause lasts `cause_for`, during
  // which a fault reset is refused.
  Status InjectDriveFault(TimeNs at, std::uint16_t error_code, TimeNs cause_for = 0);
  // An EMCY with `error_code` at `at`, without a state change (a warning).
  Status InjectEmcy(TimeNs at, std::uint16_t error_code);
  // From `at`, for `duration`, the drive neither sends nor receives (a dead node: heartbeat loss).
  Status InjectSilence(TimeNs at, TimeNs duration);
  // From `at`, the next `count` SDO responses are processed but not sent.
  Status InjectDroppedSdoResponses(TimeNs at, int count);

  canopen::NmtState nmt_state() const { return nmt_state_; }
  canopen::DriveState drive_state() const { return state_machine_.state(); }
  std::int8_t mode() const { return mode_; }
  double position_deg() const { return motor_.position_deg(); }
  double velocity_rpm() const { return motor_.velocity_rpm(); }
  const canopen::DriveUnits& units() const { return units_; }
  // The dictionary with the actual values of the last slow-loop sample written into it.
  const canopen::ObjectDictionary& dictionary() {
    WriteActuals();
    return dictionary_;
  }
  const SimulatedIposCounters& counters() const { return counters_; }
  const canopen::SdoServerCounters& sdo_counters() const { return sdo_server_.counters(); }
  const std::optional<FrameErrorRecord>& last_error() const { return last_error_; }
  const SimulatedIposConfig& config() const { return config_; }

 private:
  struct Pdo {
    bool valid = false;
    std::uint32_t cob_id = 0;
    std::uint8_t transmission_type = 0;
    TimeNs inhibit_ns = 0;
    TimeNs event_timer_ns = 0;
    canopen::PdoMap map;
    int syncs_seen = 0;
    std::optional<TimeNs> last_sent;
    can::Frame last_frame;            // TPDO: for change detection; RPDO: the one waiting for SYNC
    bool pending = false;             // RPDO: a synchronous frame waits for SYNC
    bool changed_since_sync = false;  // TPDO type 0
  };
  struct Injection {
    enum class Kind : std::uint8_t { kNone, kDriveFault, kEmcy, kSilence, kDropSdo };
    Kind kind = Kind::kNone;
    TimeNs at = 0;
    TimeNs duration = 0;
    std::uint16_t error_code = 0;
    int count = 0;
  };

  void BuildDictionary();
  Status AddInjection(const Injection& injection);
  void ResetCommunication(TimeNs now);
  void ResetApplication();
  void ReloadPdos();
  void LoadPdo(canopen::PdoDirection direction, int number, Pdo& pdo);

  void HandleNmt(const can::Frame& frame, TimeNs now);
  void HandleSync(const can::Frame& frame, TimeNs now);
  void HandleSdo(const can::Frame& frame, TimeNs now);
  void HandleRpdo(int number, const can::Frame& frame, TimeNs now);
  void ApplyRpdo(const Pdo& pdo, const can::Frame& frame, TimeNs now);
  void SendTpdo(Pdo& pdo, TimeNs now);
  bool PackTpdo(const Pdo& pdo, can::Frame& frame) const;
  void PollEventTpdos(TimeNs now);

  // What a write (SDO or RPDO) to index:subindex does besides storing the value.
  void OnWritten(std::uint16_t index, std::uint8_t subindex, TimeNs now);
  void OnControlword(std::uint16_t controlword, TimeNs now);
  void ChangeMode(std::int8_t mode, TimeNs now);

  void SlowLoopSample(TimeNs now);
  double ModeCommandRpm();
  double QuickStopCommandRpm(TimeNs now);
  void MonitorFollowingError(TimeNs now);
  void RaiseFault(std::uint16_t error_code);
  void RunInjections(TimeNs now);
  void PublishActuals();
  void UpdateStatusword();
  // The member an actual value lives in (below), or nullptr for an object the dictionary holds.
  const std::int64_t* Actual(std::uint16_t index, std::uint8_t subindex) const;
  // Into the dictionary, before anything reads them there (an SDO request, dictionary()).
  void WriteActuals();

  void Emit(const can::Frame& frame);
  void SendEmcy(std::uint16_t error_code, std::uint8_t error_register);
  void RecordError(const FrameErrorRecord& record);
  bool Silent(TimeNs now) const;

  std::int64_t Get(std::uint16_t index, std::uint8_t subindex = 0) const;
  void Set(std::uint16_t index, std::uint8_t subindex, std::int64_t value);
  // The entry of an object the slow loop reads every sample (SlowLoopObjects), its value, and
  // that value in output-shaft units.
  const canopen::ObjectEntry* EntryOf(std::uint16_t index) const;
  static std::int64_t Value(const canopen::ObjectEntry* entry) {
    return canopen::ObjectDictionary::NumberOf(*entry);
  }
  double DegreesPerSecond(const canopen::ObjectEntry* entry) const;
  double DegreesPerSecondSquared(const canopen::ObjectEntry* entry) const;

  SimulatedIposConfig config_;
  canopen::DriveUnits units_;
  MotorModel motor_;
  canopen::ObjectDictionary dictionary_;
  canopen::SdoServer sdo_server_;
  canopen::HeartbeatProducer heartbeat_;
  canopen::DriveStateMachine state_machine_;
  canopen::NmtState nmt_state_ = canopen::NmtState::kBootUp;
  bool powered_ = false;
  TimeNs next_sample_ = 0;
  TimeNs last_now_ = 0;

  std::array<Pdo, 4> rpdos_;
  std::array<Pdo, 4> tpdos_;

  // The objects the slow loop reads every sample, found once after BuildDictionary(): a lookup
  // by index per read was a fifth of a simulated drive's cost.
  struct SlowLoopObjects {
    const canopen::ObjectEntry* target_position;
    const canopen::ObjectEntry* target_velocity;
    const canopen::ObjectEntry* profile_velocity;
    const canopen::ObjectEntry* profile_acceleration;
    const canopen::ObjectEntry* profile_deceleration;
    const canopen::ObjectEntry* quick_stop_deceleration;
    const canopen::ObjectEntry* following_error_window;
    const canopen::ObjectEntry* following_error_timeout;
    const canopen::ObjectEntry* position_window;
  };
  SlowLoopObjects objects_{};

  // The values every slow-loop sample updates (0x6041, 0x6064, 0x606C, 0x60F4), kept here: a
  // dictionary write is a lookup by index, four per sample, and an SDO upload is rare (a TPDO
  // packs them from here). Their dictionary entries are written only by WriteActuals().
  std::int64_t statusword_ = 0;
  std::int64_t position_actual_ = 0;
  std::int64_t velocity_actual_ = 0;
  std::int64_t following_error_actual_ = 0;

  std::int8_t mode_ = 0;
  std::uint16_t controlword_ = 0;
  // Profile position: the set-point the trajectory runs to, and where it is.
  double pp_target_deg_ = 0;
  double demand_deg_ = 0;
  double demand_deg_s_ = 0;
  double pv_demand_rpm_ = 0;
  bool setpoint_acknowledged_ = false;
  double hold_deg_ = 0;  // quick stop with an option that holds: the standstill position
  double quick_stop_rpm_ = 0;
  std::optional<TimeNs> following_error_since_;
  bool following_error_ = false;
  TimeNs fault_cause_until_ = 0;

  std::array<Injection, 16> injections_{};
  // The earliest waiting injection's time (max: none): the slow loop scans them only from then.
  TimeNs next_injection_at_ = std::numeric_limits<TimeNs>::max();
  TimeNs silent_from_ = 0;
  TimeNs silent_until_ = 0;
  int sdo_responses_to_drop_ = 0;

  // The SDO download in flight, to know which object a finished transfer wrote.
  std::uint16_t download_index_ = 0;
  std::uint8_t download_subindex_ = 0;

  std::array<can::Frame, 64> outputs_{};
  std::size_t output_head_ = 0;
  std::size_t output_count_ = 0;
  SimulatedIposCounters counters_;
  std::optional<FrameErrorRecord> last_error_;
};

}  // namespace plexus::ipos_sim
