#include "hand/sensor_hub/sensor_hub.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "orientation/estimator_component/message_conversion.h"

namespace plexus::hand {

namespace {

using serial::Nanoseconds;
using serial::Seconds;

msg::Axes3 ToAxes(const std::array<double, 3>& v) {
  return orientation::ToMessage(Eigen::Vector3d(v.data()));
}

constexpr const char* kLinkForms =
    "serial:DEVICE[?baud=N] (as serial:/dev/ttyACM0?baud=2000000) or "
    "udp:ADDRESS:PORT[?hub=ADDRESS:PORT] (as udp:0.0.0.0:7781)";

bool SameRaw(const hub::SensorEntry& a, const hub::SensorEntry& b) {
  return a.acc == b.acc && a.gyr == b.gyr && a.mag == b.mag;
}

}  // namespace

Status ParseHubLink(std::string_view link, HubLinkAddress& address) {
  const auto invalid = [&](const std::string& why) {
    return Status::InvalidArgument("parameter link \"" + std::string(link) + "\": " + why +
                                   "; valid: " + kLinkForms);
  };
  address = HubLinkAddress{};
  std::string_view rest = link;
  std::string_view query;
  if (const std::size_t mark = rest.find('?'); mark != std::string_view::npos) {
    query = rest.substr(mark + 1);
    rest = rest.substr(0, mark);
  }
  std::string_view key;
  std::string_view value;
  if (!query.empty()) {
    const std::size_t equals = query.find('=');
    if (equals == std::string_view::npos)
      return invalid("option \"" + std::string(query) + "\" has no value");
    key = query.substr(0, equals);
    value = query.substr(equals + 1);
  }
  if (rest.starts_with("serial:")) {
    address.device = std::string(rest.substr(7));
    if (address.device.empty()) return invalid("no serial device");
    if (!key.empty()) {
      if (key != "baud")
        return invalid("unknown option \"" + std::string(key) + "\" (serial: baud)");
      const auto choice = std::find_if(serial::kBaudRates.begin(), serial::kBaudRates.end(),
                                       [&](const auto& c) { return c.name == value; });
      if (choice == serial::kBaudRates.end()) {
        std::string names;
        for (const auto& c : serial::kBaudRates) names += (names.empty() ? "" : ", ") + c.name;
        return invalid("baud " + std::string(value) + " is not one of " + names);
      }
      address.baud = choice->value;
      address.baud_name = choice->name;
    }
    return Status::Ok();
  }
  if (rest.starts_with("udp:")) {
    address.udp = true;
    const std::string_view endpoint = rest.substr(4);
    sockaddr_in parsed{};
    if (!net::ParseIpv4Endpoint(endpoint, parsed))
      return invalid("\"" + std::string(endpoint) + "\" is not ADDRESS:PORT (IPv4)");
    const std::size_t colon = endpoint.rfind(':');
    address.bind = std::string(endpoint.substr(0, colon));
    address.port = ntohs(parsed.sin_port);
    if (!key.empty()) {
      if (key != "hub") return invalid("unknown option \"" + std::string(key) + "\" (udp: hub)");
      if (!net::ParseIpv4Endpoint(value, parsed))
        return invalid("hub=" + std::string(value) + " is not ADDRESS:PORT (IPv4)");
      address.hub = std::string(value);
    }
    return Status::Ok();
  }
  return invalid("it starts with neither serial: nor udp:");
}

SensorHub::SensorHub()
    : link_text_(DeclareString("link", {.default_value = "serial:/dev/ttyACM0?baud=2000000",
                                        .doc = std::string("where the hub is: ") + kLinkForms})),
      opr_mode_(DeclareEnum<std::uint8_t>(
          "mode", {.choices = {{"amg", hub::kModeAmg},
                               {"imu", hub::kModeImu},
                               {"ndof_fmc_off", 0x0B},
                               {"ndof", hub::kModeNdof}},
                   .default_value = hub::kModeNdof,
                   .doc = "the BNO055 operation mode SET_MODE asks of every sensor (amg: raw only; "
                          "imu, ndof_fmc_off, ndof: with the chip's fusion orientation)"})),
      rate_(DeclareReal("rate", {.default_value = 100.0,
                                 .min = 1.0,
                                 .max = hub::kMaxRateHz,
                                 .unit = "Hz",
                                 .doc = "IMU_FRAMEs per second asked of the hub (the BNO055's "
                                        "fusion output is 100 Hz)"})),
      stuck_frames_(DeclareInteger(
          "stuck_frames", {.default_value = 10,
                           .min = 2,
                           .max = 100000,
                           .doc = "a sensor whose raw accelerometer, gyroscope and magnetometer "
                                  "repeat exactly in this many frames in a row is stuck: its "
                                  "samples are dropped until they change (noise makes a live "
                                  "sensor's repeat within a few frames unlikely)"})),
      calibration_dir_(DeclareString(
          "calibration_dir",
          {.default_value = "",
           .doc = "a folder for each sensor's calibration offsets, one file per UNIQUE_ID "
                  "(bno055-<uid>.calib): restored at activation, saved once a sensor is fully "
                  "calibrated; empty: neither"})),
      stale_deadline_(DeclareReal("stale_deadline",
                                  {.default_value = 0.1,
                                   .min = 0.005,
                                   .max = 10.0,
                                   .unit = "s",
                                   .doc = "without an IMU_FRAME for this long the outputs are "
                                          "stale: nothing is written and health.stale is set"})),
      reconnect_interval_(DeclareReal(
          "reconnect_interval",
          {.default_value = 0.5,
           .min = 0.01,
           .max = 60.0,
           .unit = "s",
           .doc = "how often to try opening the serial device while it is away, and to repeat "
                  "an unanswered SET_MODE"})),
      health_(DeclareOutput<msg::LinkHealth>("health",
                                             {.doc = "link state and fault counters, every step"})),
      sensor_health_(DeclareOutput<msg::HubSensorHealth>(
          "sensor_health", {.doc = "per sensor: present, CALIB_STAT, samples and fault counts "
                                   "(missing, stuck, stale, bus errors), every step"})) {
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    const std::string name(kSensorNames[id]);
    imu_[id] = &DeclareOutput<msg::ImuSample>(
        "imu_" + name, {.doc = "sensor " + std::to_string(id) + " (" + name +
                               "): raw samples in SI units, BNO055 axes, stamped when the hub "
                               "read it; one per IMU_FRAME with new data"});
    orientation_[id] = &DeclareOutput<msg::OrientationEstimate>(
        "orientation_" + name,
        {.doc = "sensor " + std::to_string(id) + " (" + name +
                "): the BNO055's fusion quaternion (normalised; its own earth frame), in fusion "
                "modes only; covariance NaN"});
  }
  SetPeriodicTrigger(kDefaultRateHz);
}

SensorHub::~SensorHub() {
  serial_.Stop();
  udp_.Stop();
}

Status SensorHub::CheckParameters() const {
  HubLinkAddress address;
  return ParseHubLink(link_text_, address);
}

Status SensorHub::Configure(const ConfigureContext& context) {
  if (context.simulated) {
    return Status::FailedPrecondition(
        "talks to the hand's sensor hub, which a lockstep (--sim) run cannot wait for; run "
        "hand_hub_sim for a hub on a pseudo-terminal or UDP and the graph on the wall clock");
  }
  if (const Status status = ParseHubLink(link_text_, address_); !status.ok()) return status;
  const double baud = std::stod(address_.baud_name);
  // A frame stops in the middle when the serial line is quiet for 10 ms plus 10 character
  // times (the hub writes a frame in one go).
  quiet_gap_ = Seconds(0.01 + 10.0 * 10.0 / baud);
  return Status::Ok();
}

Status SensorHub::Activate() {
  link_ = Link{};
  queue_.Reset();
  for (SensorCounters& c : sensor_counters_) {
    c.present = false;
    c.calib_stat = 0;
    for (auto* counter : {&c.samples, &c.missing, &c.stuck, &c.stale, &c.bus_errors}) *counter = 0;
  }
  if (address_.udp) {
    return udp_.Start({.bind = address_.bind, .port = address_.port, .peer = address_.hub});
  }
  return serial_.Start({.device = address_.device,
                        .baud = address_.baud,
                        .baud_name = address_.baud_name,
                        .reconnect_interval = reconnect_interval_,
                        .connected_note = "",
                        .lost_note = "outputs stale"});
}

StepResult SensorHub::Step(const StepContext& context) {
  // Host stamps (steady clock) into graph time: the graph's now is the steady clock's now.
  const std::int64_t steady_now = Nanoseconds(Clock::now());
  queue_.Drain([&](const Reading& reading) {
    const auto stamp = static_cast<std::uint64_t>(
        std::max<std::int64_t>(context.now_ns - (steady_now - reading.host_ns), 1));
    msg::ImuSample sample;
    sample.header().stamp_ns(stamp);
    sample.specific_force(ToAxes(reading.si.specific_force));
    sample.angular_velocity(ToAxes(reading.si.angular_velocity));
    sample.magnetic_field(ToAxes(reading.si.magnetic_field));
    sample.magnetic_field_new(reading.mag_new);
    sample.calibration().gyroscope(reading.calib.gyroscope);
    sample.calibration().accelerometer(reading.calib.accelerometer);
    sample.calibration().magnetometer(reading.calib.magnetometer);
    sample.calibration().system(reading.calib.system);
    imu_[reading.sensor]->Write(sample);
    if (!reading.fusion) return;
    const auto& q = reading.si.orientation;
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(norm > 0.5)) return;  // a chip that has not started its fusion yet reports zeros
    msg::OrientationEstimate estimate;
    estimate.header().stamp_ns(stamp);
    estimate.orientation().w(q[0] / norm);
    estimate.orientation().x(q[1] / norm);
    estimate.orientation().y(q[2] / norm);
    estimate.orientation().z(q[3] / norm);
    estimate.covariance().fill(std::numeric_limits<double>::quiet_NaN());
    orientation_[reading.sensor]->Write(estimate);
  });

  msg::LinkHealth health;
  counters().CopyTo(health);
  health_.Write(health);
  msg::HubSensorHealth sensors;
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    const SensorCounters& c = sensor_counters_[id];
    const auto load = [](const std::atomic<std::uint64_t>& v) {
      return static_cast<unsigned long long>(v.load(std::memory_order_relaxed));
    };
    sensors.present()[id] = c.present.load(std::memory_order_relaxed);
    sensors.calib_stat()[id] = c.calib_stat.load(std::memory_order_relaxed);
    sensors.samples()[id] = load(c.samples);
    sensors.missing()[id] = load(c.missing);
    sensors.stuck()[id] = load(c.stuck);
    sensors.stale()[id] = load(c.stale);
    sensors.bus_errors()[id] = load(c.bus_errors);
  }
  sensor_health_.Write(sensors);
  return StepResult::kOk;
}

void SensorHub::Deactivate() {
  serial_.Stop();
  udp_.Stop();
}

// ---- The link thread. ----

serial::LinkCounters& SensorHub::counters() {
  return address_.udp ? udp_.counters() : serial_.counters();
}

bool SensorHub::SetStale(bool stale) {
  return address_.udp ? udp_.SetStale(stale) : serial_.SetStale(stale);
}

void SensorHub::LogFault(Clock::time_point now, const std::string& text) {
  if (address_.udp) {
    udp_.LogFault(now, "%s", text.c_str());
  } else {
    serial_.LogFault(now, "%s %s", serial_.device().c_str(), text.c_str());
  }
}

void SensorHub::Send(const hub::Message& message, Clock::time_point now) {
  const hub::Frame frame{.seq = link_.tx_seq++, .message = message};
  const char* what = hub::TypeName(hub::TypeOf(message));
  if (address_.udp) {
    udp_.Send(hub::EncodeRaw(frame), what, now);
  } else {
    serial_.Send(hub::EncodeSerial(frame), what, now);
  }
}

void SensorHub::CountFault(hub::FaultKind kind, std::uint64_t bytes, const std::string& text,
                           Clock::time_point now) {
  counters().CountFault(hub::StreamFault{.kind = kind, .bytes = bytes});
  LogFault(now, text);
}

void SensorHub::Connected(Clock::time_point now) {
  link_.events.clear();
  link_.last_byte = now;
  link_.mode_acked = false;
  link_.next_mode = now;
  link_.sequence.Restart();
  link_.clock.Restart();
}

void SensorHub::Received(std::string_view bytes, Clock::time_point now) {
  if (address_.udp) {
    const hub::Decoded decoded = hub::DecodeFrame(bytes, hub::Sender::kHub);
    if (!decoded.ok) {
      CountFault(decoded.error.kind, bytes.size(), "datagram: " + decoded.error.message, now);
      return;
    }
    HandleFrame(decoded.frame, 0, now);
    return;
  }
  link_.last_byte = now;
  link_.events.clear();
  link_.receiver.Feed(bytes, link_.events);
  for (hub::StreamEvent& event : link_.events) {
    if (auto* fault = std::get_if<hub::StreamFault>(&event)) {
      CountFault(fault->kind, fault->bytes, fault->message, now);
    } else {
      const auto& received = std::get<hub::ReceivedFrame>(event);
      HandleFrame(received.frame, received.offset, now);
    }
  }
}

void SensorHub::Lost(Clock::time_point now) {
  link_.events.clear();
  link_.receiver.Restart(link_.events);
  for (const hub::StreamEvent& event : link_.events) {
    const auto& fault = std::get<hub::StreamFault>(event);
    CountFault(fault.kind, fault.bytes, fault.message, now);
  }
}

SensorHub::Clock::time_point SensorHub::Serve(Clock::time_point now) {
  Clock::time_point wake = serial::SerialLink::kNever;
  if (!counters().stale.load(std::memory_order_relaxed)) {
    if (now >= link_.fresh_until) {
      log().Warn("no IMU_FRAME for %g s: outputs stale (nothing written) until frames return",
                 stale_deadline_);
      SetStale(true);
    } else {
      wake = link_.fresh_until;
    }
  }
  if (!address_.udp && link_.receiver.pending()) {
    if (now - link_.last_byte >= quiet_gap_) {
      link_.events.clear();
      link_.receiver.Gap(link_.events);
      for (const hub::StreamEvent& event : link_.events) {
        const auto& fault = std::get<hub::StreamFault>(event);
        CountFault(fault.kind, fault.bytes, fault.message, now);
      }
    } else {
      wake = std::min(wake, link_.last_byte + quiet_gap_);
    }
  }
  // SET_MODE until it is acknowledged, and again when the frames stop (a hub that reset and
  // lost it, and whose first frames were lost too).
  const bool can_send = !address_.udp || udp_.has_peer();
  if (can_send && (!link_.mode_acked || counters().stale.load(std::memory_order_relaxed))) {
    if (now >= link_.next_mode) {
      link_.mode_seq = link_.tx_seq;
      Send(hub::SetMode{.sensor_mask = hub::kAllSensors,
                        .opr_mode = opr_mode_,
                        .rate_hz = static_cast<std::uint16_t>(std::lround(rate_))},
           now);
      link_.next_mode = now + Seconds(reconnect_interval_);
    }
    wake = std::min(wake, link_.next_mode);
  }
  return wake;
}

void SensorHub::Stopping(Clock::time_point) {}

void SensorHub::HubRestarted() {
  link_.mode_acked = false;
  link_.next_mode = Clock::time_point{};
  link_.clock.Restart();
  for (SensorState& sensor : link_.sensors) {
    sensor.restored = false;
    sensor.saved = false;
    sensor.profile_seq.reset();
    sensor.profile = false;
  }
}

void SensorHub::HandleFrame(const hub::Frame& frame, std::uint64_t offset, Clock::time_point now) {
  serial::LinkCounters::Increment(counters().frames_ok);
  using Verdict = serial::SequenceTracker<std::uint16_t>::Verdict;
  const auto order = link_.sequence.Observe(frame.seq);
  char text[160];
  switch (order.verdict) {
    case Verdict::kFirst:
    case Verdict::kNext:
      break;
    case Verdict::kSkipped:
      serial::LinkCounters::Increment(counters().sequence_gaps);
      serial::LinkCounters::Increment(counters().frames_missed, order.missed);
      std::snprintf(text, sizeof text, "byte %llu: frame %u follows %u (%u missing)",
                    static_cast<unsigned long long>(offset), frame.seq, order.previous,
                    order.missed);
      LogFault(now, text);
      break;
    case Verdict::kRestarted:
      serial::LinkCounters::Increment(counters().device_resets);
      std::snprintf(text, sizeof text, "byte %llu: frame 0 follows %u: the hub restarted",
                    static_cast<unsigned long long>(offset), order.previous);
      LogFault(now, text);
      HubRestarted();
      break;
    case Verdict::kBackwards:
      serial::LinkCounters::Increment(counters().sequence_gaps);
      break;
    case Verdict::kRepeated:
      serial::LinkCounters::Increment(counters().sequence_gaps);
      return;  // old data
  }
  const hub::HubClock::Mapping at = link_.clock.Observe(frame.hub_time_us, Nanoseconds(now));
  if (const auto* imu = std::get_if<hub::ImuFrame>(&frame.message)) {
    HandleImu(*imu, at.host_ns, now);
  } else if (const auto* status = std::get_if<hub::HubStatus>(&frame.message)) {
    HandleStatus(*status, now);
  } else if (const auto* ack = std::get_if<hub::Ack>(&frame.message)) {
    HandleAck(*ack, now);
  } else if (const auto* blob = std::get_if<hub::CalibBlob>(&frame.message)) {
    SaveCalibration(*blob);
  }
}

void SensorHub::HandleImu(const hub::ImuFrame& imu, std::int64_t frame_host_ns,
                          Clock::time_point now) {
  std::array<bool, kSensorCount> seen{};
  for (std::size_t i = 0; i < imu.count; ++i) {
    const hub::SensorEntry& entry = imu.entries[i];
    const std::size_t id = entry.sensor_id;
    SensorCounters& c = sensor_counters_[id];
    SensorState& state = link_.sensors[id];
    seen[id] = (entry.status & hub::kStatusPresent) != 0;
    c.calib_stat.store(entry.calib_stat, std::memory_order_relaxed);
    if (!seen[id]) continue;
    if ((entry.status & hub::kStatusBusError) != 0) {
      serial::LinkCounters::Increment(c.bus_errors);
      continue;
    }
    if ((entry.status & hub::kStatusStale) != 0) {
      serial::LinkCounters::Increment(c.stale);
      continue;
    }
    state.repeats = SameRaw(entry, state.last) ? state.repeats + 1 : 0;
    state.last = entry;
    if (state.repeats + 1 >= stuck_frames_) {
      if (state.repeats + 1 == stuck_frames_) {
        LogFault(now, "sensor " + std::to_string(id) + " (" + std::string(kSensorNames[id]) +
                          ") is stuck: the same raw data in " + std::to_string(stuck_frames_) +
                          " frames in a row; dropping its samples until they change");
      }
      serial::LinkCounters::Increment(c.stuck);
      continue;
    }
    // Save a fully calibrated sensor's offsets once per hub boot.
    if (!calibration_dir_.empty() && entry.calib_stat == 0xFF && state.known && !state.saved) {
      state.saved = true;
      Send(hub::GetCalib{.sensor_id = static_cast<std::uint8_t>(id)}, now);
    }
    Reading reading{.sensor = static_cast<std::uint8_t>(id),
                    .fusion = (entry.status & hub::kStatusFusion) != 0,
                    .mag_new = (entry.status & hub::kStatusMagNew) != 0,
                    .calib = hub::SplitCalibStat(entry.calib_stat),
                    .si = hub::ToSi(entry),
                    .host_ns = frame_host_ns + entry.dt_us * 1000};
    if (state.profile) {
      // A BNO055 leaves CALIB_STAT at 0 after a restore and raises it only as its own routine
      // sees the poses again (six faces, a turning field), which a hand at work may never show;
      // its offsets are those saved at 0xFF, so its data are calibrated (README.md,
      // "Calibration"). The fusion's system status stays the chip's.
      reading.calib.gyroscope = reading.calib.accelerometer = reading.calib.magnetometer =
          hub::kCalibrated;
    }
    if (!queue_.Push(reading) && queue_.dropped() == 1) {
      log().Error("queue full: the component has not stepped for %zu samples; dropping new ones",
                  queue_.kCapacity);
    }
    serial::LinkCounters::Increment(c.samples);
  }
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    sensor_counters_[id].present.store(seen[id], std::memory_order_relaxed);
    if (!seen[id]) serial::LinkCounters::Increment(sensor_counters_[id].missing);
  }
  link_.fresh_until = now + Seconds(stale_deadline_);
  if (SetStale(false)) log().Info("IMU_FRAMEs from the hub are fresh");
}

std::string SensorHub::CalibrationPath(const hub::Uid& uid) const {
  std::string hex;
  char digits[3];
  for (const std::uint8_t byte : uid) {
    std::snprintf(digits, sizeof digits, "%02x", byte);
    hex += digits;
  }
  return (std::filesystem::path(calibration_dir_) / ("bno055-" + hex + ".calib")).string();
}

void SensorHub::HandleStatus(const hub::HubStatus& status, Clock::time_point now) {
  for (std::size_t i = 0; i < status.sensor_count; ++i) {
    const hub::SensorInfo& info = status.sensors[i];
    SensorState& state = link_.sensors[info.sensor_id];
    if (info.chip_id != 0xA0) continue;  // absent, or not a BNO055
    if (state.known && state.uid != info.uid) {
      log().Warn("sensor %u (%s): a new chip (another UNIQUE_ID)", info.sensor_id,
                 std::string(kSensorNames[info.sensor_id]).c_str());
      state.restored = state.saved = state.profile = false;
      state.profile_seq.reset();
    }
    state.known = true;
    state.uid = info.uid;
    if (calibration_dir_.empty() || state.restored) continue;
    state.restored = true;
    std::ifstream in(CalibrationPath(info.uid));
    std::string hex;
    if (!(in >> hex)) continue;  // none saved yet
    hub::SetCalib set{.sensor_id = info.sensor_id, .uid = info.uid};
    bool valid = hex.size() == 2 * set.data.size();
    for (std::size_t b = 0; valid && b < set.data.size(); ++b) {
      valid = std::from_chars(hex.data() + 2 * b, hex.data() + 2 * b + 2, set.data[b], 16).ec ==
              std::errc();
    }
    if (!valid) {
      log().Warn("%s: not 44 hex digits; sensor %u keeps its boot calibration",
                 CalibrationPath(info.uid).c_str(), info.sensor_id);
      continue;
    }
    log().Info("sensor %u (%s): restoring its calibration from %s", info.sensor_id,
               std::string(kSensorNames[info.sensor_id]).c_str(),
               CalibrationPath(info.uid).c_str());
    state.profile_seq = link_.tx_seq;
    Send(set, now);
  }
}

void SensorHub::HandleAck(const hub::Ack& ack, Clock::time_point now) {
  if (ack.command == hub::MessageType::kSetMode && ack.command_seq == link_.mode_seq) {
    if (ack.status == hub::AckStatus::kOk) {
      link_.mode_acked = true;
      log().Info("hub set to %s at %g Hz", ChoiceName(opr_mode_).c_str(), rate_);
    }
  }
  if (ack.command == hub::MessageType::kSetCalib && ack.status == hub::AckStatus::kOk) {
    for (SensorState& state : link_.sensors) {
      if (state.profile_seq == ack.command_seq) state.profile = true;
    }
  }
  if (ack.status != hub::AckStatus::kOk) {
    LogFault(now, std::string(hub::TypeName(ack.command)) + " " + std::to_string(ack.command_seq) +
                      " refused: " + hub::StatusName(ack.status));
  }
}

void SensorHub::SaveCalibration(const hub::CalibBlob& blob) {
  if (calibration_dir_.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(calibration_dir_, error);
  const std::string path = CalibrationPath(blob.uid);
  std::ofstream out(path, std::ios::trunc);
  char digits[3];
  for (const std::uint8_t byte : blob.data) {
    std::snprintf(digits, sizeof digits, "%02x", byte);
    out << digits;
  }
  out << "\n";
  if (!out) {
    log().Warn("cannot write %s: sensor %u's calibration is not saved", path.c_str(),
               blob.sensor_id);
    return;
  }
  log().Info("sensor %u (%s): calibration saved to %s", blob.sensor_id,
             std::string(kSensorNames[blob.sensor_id]).c_str(), path.c_str());
}

}  // namespace plexus::hand
