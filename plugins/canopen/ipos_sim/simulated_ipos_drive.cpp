#include "canopen/ipos_sim/simulated_ipos_drive.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string>

#include "canopen/network/network.h"
#include "plexus/can/open.h"
#include "plexus/canopen/cob_id.h"

namespace plexus::ipos_sim {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

RealParameter Time(const char* doc, double default_value = kNever) {
  return {
      .default_value = default_value, .min = 0.0, .allow_infinite = true, .unit = "s", .doc = doc};
}

}  // namespace

// The simulators of one process on one bus URL share one endpoint, as plexus_ipos_sim's nodes do:
// a cannelloni tunnel can listen on its UDP port only once (a second endpoint fails with "address
// already in use"), and one interface serves every node behind it. Whichever member steps first
// in a tick receives for all of them. Ticks run one at a time (the host's executor), so stepping
// takes no lock; the registry's lock is taken in Configure and Cleanup only.
class SimulatedIposDrive::SharedEndpoint {
 public:
  explicit SharedEndpoint(std::unique_ptr<can::Bus> bus) : bus_(std::move(bus)) {}

  static Result<std::shared_ptr<SharedEndpoint>> Join(const std::string& url,
                                                      SimulatedIposDrive* member) {
    const std::lock_guard lock(mutex_);
    std::shared_ptr<SharedEndpoint> endpoint = endpoints_[url].lock();
    if (endpoint == nullptr) {
      Result<std::unique_ptr<can::Bus>> bus = can::OpenBus(url);
      if (!bus.ok()) return Status(bus.code(), "bus: " + bus.message());
      endpoint = std::make_shared<SharedEndpoint>(*std::move(bus));
      endpoints_[url] = endpoint;
    }
    endpoint->members_.push_back(member);
    return endpoint;
  }
  void Leave(SimulatedIposDrive* member) {
    const std::lock_guard lock(mutex_);
    members_.erase(std::remove(members_.begin(), members_.end(), member), members_.end());
  }

  can::Bus& bus() { return *bus_; }
  // Every frame received by `now`, to every member.
  void Receive(TimeNs now) {
    while (std::optional<can::Frame> frame = bus_->Receive(now)) {
      for (SimulatedIposDrive* member : members_) member->Deliver(*frame, now);
    }
  }

 private:
  static inline std::mutex mutex_;
  static inline std::map<std::string, std::weak_ptr<SharedEndpoint>> endpoints_;

  std::unique_ptr<can::Bus> bus_;
  std::vector<SimulatedIposDrive*> members_;
};

SimulatedIposDrive::SimulatedIposDrive()
    : bus_url_(DeclareString("bus", {.default_value = "virtual:neck",
                                     .doc = "URL of the CAN bus (docs/can.md): virtual:NAME, "
                                            "socketcan:IFACE, cannelloni:udp://HOST:PORT"})),
      node_(DeclareInteger("node", {.default_value = 1,
                                    .min = canopen::kMinNodeId,
                                    .max = canopen::kMaxNodeId,
                                    .doc = "CANopen node id"})),
      slow_loop_period_(
          DeclareReal("slow_loop_period",
                      {.default_value = 0.001,
                       .min = 1e-5,
                       .max = 0.1,
                       .unit = "s",
                       .doc = "the drive's slow loop: motor model step and velocity unit"})),
      encoder_lines_(DeclareReal(
          "encoder_lines", {.default_value = 500.0,
                            .min = 1.0,
                            .doc = "motor encoder lines per revolution (4 increments each)"})),
      gear_ratio_(DeclareReal(
          "gear_ratio",
          {.default_value = 3.7, .min = 1e-3, .doc = "motor revolutions per output revolution"})),
      motor_pole_(DeclareReal("motor_pole", {.default_value = 54.89,
                                             .min = 1e-3,
                                             .unit = "rad/s",
                                             .doc = "a of eq. 4: the velocity loop's bandwidth"})),
      position_gain_(
          DeclareReal("position_gain",
                      {.default_value = 20.0,
                       .min = 0.0,
                       .unit = "1/s",
                       .doc = "position loop of CSP and PP: deg/s commanded per deg of error"})),
      heartbeat_ms_(DeclareInteger("heartbeat_ms",
                                   {.default_value = 0,
                                    .min = 0,
                                    .max = 65535,
                                    .unit = "ms",
                                    .doc = "0x1017 after a reset (0: no heartbeat until set)"})),
      fault_at_(DeclareReal("fault_at", Time("a drive fault (EMCY fault_code, Fault) at this "
                                             "time after the first step; inf: none"))),
      fault_code_(DeclareInteger("fault_code", {.default_value = 0x2310,
                                                .min = 1,
                                                .max = 0xFFFF,
                                                .doc = "EMCY error code of fault_at (0x2310: "
                                                       "continuous over-current)"})),
      fault_cause_for_(DeclareReal(
          "fault_cause_for", Time("how long the fault's cause lasts (fault reset refused)", 0.0))),
      emcy_at_(DeclareReal("emcy_at", Time("an EMCY without a state change at this time"))),
      emcy_code_(DeclareInteger(
          "emcy_code",
          {.default_value = 0x4310, .min = 0, .max = 0xFFFF, .doc = "EMCY error code of emcy_at"})),
      silent_at_(DeclareReal("silent_at", Time("the drive stops answering (heartbeat loss)"))),
      silent_for_(DeclareReal("silent_for", Time("how long it stays silent; inf: for good"))),
      drop_sdo_at_(DeclareReal("drop_sdo_at", Time("SDO responses are dropped from this time"))),
      drop_sdo_count_(DeclareInteger(
          "drop_sdo_count",
          {.default_value = 1, .min = 0, .max = 1'000'000, .doc = "how many, from drop_sdo_at"})),
      position_(DeclareOutput<msg::Scalar>(
          "position", {.doc = "true output-shaft position, deg (the model's, not the encoder's)"})),
      velocity_(
          DeclareOutput<msg::Scalar>("velocity", {.doc = "true output-shaft velocity, rpm"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status SimulatedIposDrive::CheckParameters() const {
  if (std::isfinite(silent_at_) != std::isfinite(silent_for_) && std::isfinite(silent_for_)) {
    return Status::InvalidArgument("silent_for needs silent_at");
  }
  return Status::Ok();
}

SimulatedIposConfig SimulatedIposDrive::DriveConfig() const {
  return {.node = static_cast<canopen::NodeId>(node_),
          .slow_loop_period_ns = SecondsToNs(slow_loop_period_),
          .encoder_lines = encoder_lines_,
          .gear_ratio = gear_ratio_,
          .motor_pole_rad_s = motor_pole_,
          .position_gain_per_s = position_gain_,
          .heartbeat_ms = static_cast<std::uint16_t>(heartbeat_ms_),
          .serial_number = static_cast<std::uint32_t>(node_)};
}

std::vector<Claim> SimulatedIposDrive::Claims() const {
  return {{.resource = "simulated " + canopen::NodeResource(bus_url_, static_cast<int>(node_)),
           .parameter = "node"}};
}

Status SimulatedIposDrive::Configure(const ConfigureContext&) {
  PLEXUS_ASSIGN_OR_RETURN(endpoint_, SharedEndpoint::Join(bus_url_, this));
  return Status::Ok();
}

Status SimulatedIposDrive::Activate() {
  drive_ = std::make_unique<SimulatedIpos>(DriveConfig());
  powered_ = false;
  errors_reported_ = overflows_reported_ = send_failures_ = 0;
  return Status::Ok();
}

Status SimulatedIposDrive::ScheduleFaults(TimeNs origin) {
  const auto at = [origin](double seconds) { return origin + SecondsToNs(seconds); };
  if (std::isfinite(fault_at_)) {
    PLEXUS_RETURN_IF_ERROR(drive_->InjectDriveFault(
        at(fault_at_), static_cast<std::uint16_t>(fault_code_), SecondsToNs(fault_cause_for_)));
  }
  if (std::isfinite(emcy_at_)) {
    PLEXUS_RETURN_IF_ERROR(
        drive_->InjectEmcy(at(emcy_at_), static_cast<std::uint16_t>(emcy_code_)));
  }
  if (std::isfinite(silent_at_)) {
    const TimeNs duration =
        std::isfinite(silent_for_) ? SecondsToNs(silent_for_) : std::numeric_limits<TimeNs>::max();
    PLEXUS_RETURN_IF_ERROR(drive_->InjectSilence(at(silent_at_), duration));
  }
  if (std::isfinite(drop_sdo_at_)) {
    PLEXUS_RETURN_IF_ERROR(
        drive_->InjectDroppedSdoResponses(at(drop_sdo_at_), static_cast<int>(drop_sdo_count_)));
  }
  return Status::Ok();
}

void SimulatedIposDrive::PowerOnOnce(TimeNs now) {
  if (powered_) return;
  // Faults count from the power-on, so that a wall-clock run means the same as a lockstep one.
  // At most four injections wait: ScheduleFaults cannot fail on its slots.
  (void)ScheduleFaults(now);
  drive_->PowerOn(now);
  powered_ = true;
}

void SimulatedIposDrive::Deliver(const can::Frame& frame, TimeNs now) {
  if (drive_ == nullptr) return;  // not activated: a powered-off drive hears nothing
  PowerOnOnce(now);
  drive_->Handle(frame, now);
}

StepResult SimulatedIposDrive::Step(const StepContext& context) {
  const TimeNs now = context.now_ns;
  PowerOnOnce(now);
  endpoint_->Receive(now);
  drive_->Advance(now);
  can::Bus& bus = endpoint_->bus();
  while (std::optional<can::Frame> frame = drive_->NextOutput()) {
    if (bus.Send(*frame, now) != can::SendResult::kQueued && send_failures_++ == 0) {
      log().Warn("node %d: the bus refused a frame (COB-ID 0x%03X): %s; counting the rest",
                 static_cast<int>(node_), frame->id, can::BusStateName(bus.state()));
    }
  }
  ReportNewErrors();
  msg::Scalar sample;
  sample.value(drive_->position_deg());
  position_.Write(sample);
  sample.value(drive_->velocity_rpm());
  velocity_.Write(sample);
  return StepResult::kOk;
}

void SimulatedIposDrive::ReportNewErrors() {
  const SimulatedIposCounters& counters = drive_->counters();
  if (counters.FrameErrors() != errors_reported_ && drive_->last_error()) {
    // Only a malformed frame pays for its text; it leaves out what the frame did not name.
    const std::string text =
        FrameErrorText(static_cast<canopen::NodeId>(node_), *drive_->last_error());
    log().Warn("%s (%llu malformed frames in all)", text.c_str(),
               static_cast<unsigned long long>(counters.FrameErrors()));
    errors_reported_ = counters.FrameErrors();
  }
  if (counters.output_overflows != overflows_reported_) {
    log().Warn("node %d: %llu frames lost: more than 64 waited to be sent", static_cast<int>(node_),
               static_cast<unsigned long long>(counters.output_overflows - overflows_reported_));
    overflows_reported_ = counters.output_overflows;
  }
}

void SimulatedIposDrive::Cleanup() {
  drive_.reset();
  if (endpoint_ != nullptr) endpoint_->Leave(this);
  endpoint_.reset();
}

}  // namespace plexus::ipos_sim
