#include "neck/imu_link/simulated_imu.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <vector>

namespace plexus::neck {

namespace {

constexpr int kOutputRateHz = 200;  // the MPU-9250's, as the sketch sets it
constexpr std::chrono::microseconds kOutputPeriod(1'000'000 / kOutputRateHz);

imu::Sample AtRest(double) {
  // Flat: +1 g on z at +-2 g; the AK8963 in Madrid's field (about 25 uT north, 37 uT down) in its
  // own axes: x and y swapped, z down.
  return imu::Sample{.accel = {0, 0, 16384},
                     .mag = {0, 167, 247},
                     .scales = imu::kScaleMag16Bit,
                     .status = imu::kStatusMagNew};
}

imu::LegacyReading Upright(double) { return {}; }

}  // namespace

SimulatedImu::SimulatedImu() : sample_source_(AtRest), angles_source_(Upright) {
  thread_ = std::thread([this] { Run(); });
}

SimulatedImu::~SimulatedImu() { Hangup(); }

void SimulatedImu::Hangup() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  pty_.Close();
  changed_.notify_all();
}

void SimulatedImu::set_sample_source(SampleSource source) {
  std::lock_guard lock(mutex_);
  sample_source_ = std::move(source);
}

void SimulatedImu::set_angles_source(AnglesSource source) {
  std::lock_guard lock(mutex_);
  angles_source_ = std::move(source);
}

void SimulatedImu::Boot(std::chrono::milliseconds calibration) {
  std::lock_guard lock(mutex_);
  booted_ = Clock::now();
  booted_once_ = true;
  banner_at_ = booted_ + calibration;
  binary_ = false;
  divider_ = 0;
  tx_seq_ = 0;
  std::vector<imu::StreamEvent> ignored;
  receiver_.Gap(ignored);  // a frame the host was sending is lost with the reset
}

void SimulatedImu::SendRaw(std::string_view bytes) { pty_.Write(bytes); }

void SimulatedImu::DamageNextSample() {
  std::lock_guard lock(mutex_);
  damage_next_ = true;
}

void SimulatedImu::CutNextSample(std::size_t bytes) {
  std::lock_guard lock(mutex_);
  cut_next_ = bytes;
}

void SimulatedImu::DamageEvery(int every) {
  std::lock_guard lock(mutex_);
  damage_every_ = every;
  since_damaged_ = 0;
}

void SimulatedImu::SkipNextSamples(int count) {
  std::lock_guard lock(mutex_);
  skip_next_ = count;
}

void SimulatedImu::Silence() { silent_ = true; }

void SimulatedImu::Speak() { silent_ = false; }

bool SimulatedImu::WaitFor(const std::function<bool()>& done,
                           std::chrono::milliseconds timeout) const {
  const Clock::time_point deadline = Clock::now() + timeout;
  std::unique_lock lock(mutex_);
  while (!done()) {
    if (Clock::now() >= deadline) return false;
    changed_.wait_for(
        lock, std::min<Clock::duration>(std::chrono::milliseconds(10), deadline - Clock::now()));
  }
  return true;
}

std::uint32_t SimulatedImu::DeviceMicros(Clock::time_point now) const {
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(now - booted_).count());
}

double SimulatedImu::SecondsSinceBoot(Clock::time_point now) const {
  return std::chrono::duration<double>(now - booted_).count();
}

void SimulatedImu::SendFrame(const imu::Message& message, std::uint32_t device_us) {
  pty_.Write(imu::Encode(imu::Frame{.seq = tx_seq_++, .device_us = device_us, .message = message}));
}

void SimulatedImu::SendSample(Clock::time_point taken) {
  imu::Sample sample = sample_source_(SecondsSinceBoot(taken));
  if (skip_next_ > 0) {
    --skip_next_;
    ++tx_seq_;
    return;
  }
  std::string wire = imu::Encode(
      imu::Frame{.seq = tx_seq_++, .device_us = DeviceMicros(taken), .message = sample},
      damage_next_ || (damage_every_ > 0 && ++since_damaged_ % damage_every_ == 0) ? 0x0100 : 0);
  damage_next_ = false;
  if (cut_next_ > 0) {
    wire.resize(std::min(cut_next_, wire.size() - 1));
    cut_next_ = 0;
    silent_ = true;
  }
  pty_.Write(wire);
  ++samples_sent_;
}

void SimulatedImu::Run() {
  std::vector<imu::StreamEvent> events;
  while (!stop_) {
    Clock::time_point now = Clock::now();
    bool calibrating = false;
    {
      std::lock_guard lock(mutex_);
      if (banner_at_ && now >= *banner_at_) {
        pty_.Write(std::string(imu::kBanner) + "\n");
        banner_at_.reset();
        changed_.notify_all();
      }
      calibrating = !booted_once_ || banner_at_.has_value();
      if (!calibrating && binary_ && divider_ > 0 && now >= next_sample_) {
        // Stamped on the sensor's own 200 Hz grid, however late this thread woke up to send it.
        if (!silent_) SendSample(next_sample_);
        next_sample_ += divider_ * kOutputPeriod;
        if (now - next_sample_ > std::chrono::milliseconds(100)) next_sample_ = now;  // stalled
        changed_.notify_all();
      }
    }
    auto wait = std::chrono::milliseconds(10);
    {
      std::lock_guard lock(mutex_);
      if (!calibrating && binary_ && divider_ > 0) {
        wait = std::min(wait, std::chrono::ceil<std::chrono::milliseconds>(next_sample_ - now));
      }
      if (banner_at_) {
        wait = std::min(wait, std::chrono::ceil<std::chrono::milliseconds>(*banner_at_ - now));
      }
    }
    // While calibrating the sketch reads nothing: the host's bytes wait in the buffer.
    if (calibrating) {
      pollfd waiting{.fd = pty_.master_fd(), .events = POLLIN, .revents = 0};
      if (::poll(&waiting, 1, 0) > 0 && (waiting.revents & POLLIN) != 0) {
        host_spoke_while_calibrating_ = true;
      }
    }
    pollfd input{.fd = calibrating ? -1 : pty_.master_fd(), .events = POLLIN, .revents = 0};
    ::poll(&input, 1, static_cast<int>(std::max<std::int64_t>(wait.count(), 0)));
    if ((input.revents & POLLIN) == 0) continue;
    char buffer[256];
    const ssize_t count = ::read(pty_.master_fd(), buffer, sizeof buffer);
    if (count <= 0) continue;
    now = Clock::now();
    events.clear();
    std::lock_guard lock(mutex_);
    receiver_.Feed({buffer, static_cast<std::size_t>(count)}, events);
    for (const imu::StreamEvent& event : events) Handle(event, now);
    changed_.notify_all();
  }
}

void SimulatedImu::Handle(const imu::StreamEvent& event, Clock::time_point now) {
  if (std::holds_alternative<imu::StreamFault>(event)) {
    ++faults_received_;
    return;
  }
  if (std::holds_alternative<imu::ReceivedRequest>(event)) {
    ++requests_received_;
    if (binary_ || silent_) return;
    pty_.Write(imu::EncodeLegacyReply(angles_source_(SecondsSinceBoot(now))));
    ++replies_sent_;
    return;
  }
  const auto* received = std::get_if<imu::ReceivedFrame>(&event);
  if (received == nullptr) return;
  if (const auto* hello = std::get_if<imu::Hello>(&received->frame.message)) {
    ++hellos_received_;
    binary_ = true;
    tx_seq_ = 0;
    // The sketch's rounding: the nearest divisor of its 200 Hz, at least 1.
    divider_ = hello->rate_hz == 0
                   ? 0
                   : std::clamp((kOutputRateHz + hello->rate_hz / 2) / hello->rate_hz, 1, 200);
    next_sample_ = now + kOutputPeriod;
    pty_.Write(std::string(1, '\0'));
    SendFrame(imu::Info{.firmware = 1,
                        .mpu_who_am_i = 0x71,
                        .mag_who_am_i = 0x48,
                        .mag_asa = {176, 177, 165},
                        .output_rate_hz = kOutputRateHz,
                        .mag_rate_hz = 100,
                        .stream_rate_hz = static_cast<std::uint16_t>(
                            divider_ == 0 ? 0 : kOutputRateHz / divider_),
                        .reset_cause = 2},
              DeviceMicros(now));
  } else if (std::holds_alternative<imu::Legacy>(received->frame.message)) {
    binary_ = false;
    divider_ = 0;
  }
}

}  // namespace plexus::neck
