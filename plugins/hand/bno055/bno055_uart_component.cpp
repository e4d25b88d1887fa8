// File: hand/bno055/bno055_uart_component.cpp
#include "hand/bno055/bno055_uart_component.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "common/serial/serial_port.h"

namespace plexus::hand {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

msg::Axes3 ToAxes(const std::array<double, 3>& v) {
  msg::Axes3 axes;
  axes.x(v[0]);
  axes.y(v[1]);
  axes.z(v[2]);
  return axes;
}

// The engine's counts in the LinkHealth's terms: a transaction attempt is a frame sent, a
// failure status or a malformed reply is malformed, garbage and stale bytes are discarded bytes.
void CopyCounts(const bno055::UartCounts& uart, std::uint64_t restarts,
                serial::LinkCounters& counters) {
  std::uint64_t statuses = 0;
  for (const std::uint64_t count : uart.status) statuses += count;
  counters.frames_sent.store(uart.attempts, std::memory_order_relaxed);
  counters.frames_ok.store(
      uart.attempts - uart.timeouts - uart.truncated - uart.malformed - uart.garbage - statuses,
      std::memory_order_relaxed);
  counters.truncated.store(uart.truncated, std::memory_order_relaxed);
  counters.malformed.store(uart.malformed + statuses, std::memory_order_relaxed);
  counters.bytes_discarded.store(uart.bytes_discarded + uart.garbage, std::memory_order_relaxed);
  counters.frames_missed.store(uart.timeouts, std::memory_order_relaxed);
  counters.device_resets.store(restarts, std::memory_order_relaxed);
}

}  // namespace

Bno055Uart::Bno055Uart()
    : device_(DeclareString("device", {.default_value = "/dev/ttyUSB0",
                                       .doc = "the serial device the BNO055's UART is on (PS1 "
                                              "high, PS0 low); need not exist yet"})),
      mode_(DeclareEnum<bno055::OperatingMode>(
          "mode", {.choices = {{"ndof", bno055::OperatingMode::kNdof},
                               {"ndof_fmc_off", bno055::OperatingMode::kNdofFmcOff},
                               {"imu", bno055::OperatingMode::kImu},
                               {"amg", bno055::OperatingMode::kAmg}},
                   .default_value = bno055::OperatingMode::kNdof,
                   .doc = "ndof: 9-axis fusion (quaternion, CALIB_STAT, offset-compensated "
                          "data, magnetometer 20 Hz); imu: 6-axis fusion; amg: raw data, no "
                          "fusion output"})),
      placement_(DeclareInteger("placement", {.default_value = 1,
                                              .min = 0,
                                              .max = 7,
                                              .doc = "the datasheet's axis-remap placement "
                                                     "P0 ... P7 (P1: the chip's own axes)"})),
      calibration_dir_(DeclareString(
          "calibration_dir", {.default_value = "",
                              .doc = "a folder of calibration offsets per UNIQUE_ID "
                                     "(bno055-caldata-<id>.dat), restored at start; empty: none"})),
      rate_(DeclareReal("rate", {.default_value = 100.0,
                                 .min = 1.0,
                                 .max = 100.0,
                                 .unit = "Hz",
                                 .doc = "samples read per second (the chip's output rate: 100)"})),
      stale_deadline_(DeclareReal("stale_deadline",
                                  {.default_value = 0.1,
                                   .min = 0.01,
                                   .max = 10.0,
                                   .unit = "s",
                                   .doc = "without a sample for this long health.stale is set"})),
      reconnect_interval_(DeclareReal(
          "reconnect_interval", {.default_value = 0.5,
                                 .min = 0.01,
                                 .max = 60.0,
                                 .unit = "s",
                                 .doc = "how long to wait before opening the device or starting "
                                        "the chip again after a failure"})),
      imu_(DeclareOutput<msg::ImuSample>(
          "imu", {.doc = "the data registers in SI units, remapped frame, with CALIB_STAT (255 in "
                         "amg, where the chip has none); one per sample"})),
      fusion_(DeclareOutput<msg::OrientationEstimate>(
          "fusion", {.doc = "the chip's fusion quaternion (fusion modes), covariance NaN; one per "
                            "sample"})),
      health_(DeclareOutput<msg::LinkHealth>(
          "health", {.doc = "link state and the UART's fault counters, every step"})) {
  SetPeriodicTrigger(100.0);
}

Bno055Uart::~Bno055Uart() { Stop(); }

Status Bno055Uart::CheckParameters() const {
  if (device_.empty()) {
    return Status::InvalidArgument("parameter device is empty: name the BNO055's serial device");
  }
  return Status::Ok();
}

Status Bno055Uart::Configure(const ConfigureContext& context) {
  if (context.simulated) {
    return Status::FailedPrecondition(
        "talks to a BNO055 on a serial line, which a lockstep (--sim) run cannot wait for; run "
        "the graph on the wall clock");
  }
  return Status::Ok();
}

Status Bno055Uart::Activate() {
  counters_.Reset();
  queue_.Reset();
  last_sample_ns_ = 0;
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
  return Status::Ok();
}

void Bno055Uart::Run() {
  const auto pause = std::chrono::duration<double>(reconnect_interval_);
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_));
  std::string last_error;
  const auto report = [&](const Status& status) {
    if (status.message() != last_error) log().Warn("%s", status.message().c_str());
    last_error = status.message();
  };
  // One driver for the thread's life, so that its counts add up over reconnections.
  bno055::FdTransport transport(-1);
  bno055::Bno055Driver driver(transport,
                              {.mode = mode_,
                               .remap = bno055::kPlacements[static_cast<std::size_t>(placement_)],
                               .calibration_dir = calibration_dir_});
  std::uint64_t restarts = 0;  // a running chip failed; the driver counts those CheckHealth found
  const auto copy = [&] {
    CopyCounts(driver.uart_counts(), restarts + driver.counts().device_resets, counters_);
  };
  while (!stop_) {
    serial::SerialPort port;
    if (Status opened = port.Open(device_, B115200); !opened.ok()) {
      report(opened);
      std::this_thread::sleep_for(pause);
      continue;
    }
    serial::LinkCounters::Increment(counters_.connects);
    counters_.connected = true;
    transport.set_fd(port.fd());
    Status status = driver.Start();
    const bool started = status.ok();
    int failures = 0;
    std::array<double, 3> last_field{std::nan(""), 0.0, 0.0};
    Clock::time_point next = Clock::now(), next_health = next + std::chrono::seconds(1);
    while (!stop_ && status.ok()) {
      std::this_thread::sleep_until(next);
      next += period;
      if (Clock::now() > next) next = Clock::now() + period;  // behind: no catching up
      Result<bno055::Reading> reading = driver.ReadSample();
      if (reading.ok()) {
        failures = 0;
        const bool field_new = reading.value().magnetic_field_ut != last_field;
        last_field = reading.value().magnetic_field_ut;
        const std::int64_t now = NowNs();
        queue_.Push({reading.value(), field_new, now});
        last_sample_ns_.store(now, std::memory_order_relaxed);
      } else if (++failures >= 3) {
        status = reading.status();  // three in a row: start the chip again
      } else {
        report(reading.status());
      }
      if (status.ok() && Clock::now() >= next_health) {
        next_health += std::chrono::seconds(1);
        status = driver.CheckHealth();
      }
      copy();
    }
    if (!status.ok()) {
      report(status);
      if (started) ++restarts;  // it ran, then failed: it reset or went away
      serial::LinkCounters::Increment(counters_.disconnects);
    }
    copy();
    transport.set_fd(-1);
    counters_.connected = false;
    if (!stop_) std::this_thread::sleep_for(pause);
  }
}

StepResult Bno055Uart::Step(const StepContext& context) {
  // Host stamps (steady clock) into graph time: the graph's now is the steady clock's now.
  const std::int64_t steady_now = NowNs();
  const bool fusion = bno055::IsFusion(mode_);
  queue_.Drain([&](const Sample& sample) {
    const auto stamp = static_cast<std::uint64_t>(
        std::max<std::int64_t>(context.now_ns - (steady_now - sample.host_ns), 1));
    const bno055::Reading& r = sample.reading;
    msg::ImuSample imu;
    imu.header().stamp_ns(stamp);
    imu.specific_force(ToAxes(r.specific_force_m_s2));
    imu.angular_velocity(ToAxes(r.angular_velocity_rad_s));
    imu.magnetic_field(ToAxes(r.magnetic_field_ut));
    imu.magnetic_field_new(sample.magnetic_field_new);
    const std::uint8_t none = 255;  // CALIB_STAT means nothing outside fusion modes
    imu.calibration().gyroscope(fusion ? r.calibration.gyroscope : none);
    imu.calibration().accelerometer(fusion ? r.calibration.accelerometer : none);
    imu.calibration().magnetometer(fusion ? r.calibration.magnetometer : none);
    imu.calibration().system(fusion ? r.calibration.system : none);
    imu_.Write(imu);
    if (!fusion) return;
    msg::OrientationEstimate estimate;
    estimate.header().stamp_ns(stamp);
    estimate.orientation().w(r.quaternion[0]);
    estimate.orientation().x(r.quaternion[1]);
    estimate.orientation().y(r.quaternion[2]);
    estimate.orientation().z(r.quaternion[3]);
    estimate.covariance().fill(std::numeric_limits<double>::quiet_NaN());
    fusion_.Write(estimate);
  });
  const bool stale = steady_now - last_sample_ns_.load(std::memory_order_relaxed) >
                     static_cast<std::int64_t>(stale_deadline_ * 1e9);
  if (stale && !counters_.stale.load(std::memory_order_relaxed)) {
    serial::LinkCounters::Increment(counters_.stale_events);
  }
  counters_.stale.store(stale, std::memory_order_relaxed);
  msg::LinkHealth health;
  counters_.CopyTo(health);
  health.header().stamp_ns(static_cast<std::uint64_t>(context.now_ns));
  health_.Write(health);
  return StepResult::kOk;
}

void Bno055Uart::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void Bno055Uart::Deactivate() { Stop(); }

}  // namespace plexus::hand
