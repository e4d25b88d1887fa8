#include "hand/sensor_hub/simulated_hub.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace plexus::hand::hub {

namespace {

std::int16_t Lsb(double value) {
  return static_cast<std::int16_t>(std::lround(std::clamp(value, -32768.0, 32767.0)));
}

}  // namespace

void RestingSource::Read(double t, SensorEntry& entry) {
  // Two LSB of noise at incommensurate frequencies: never the same twice in a row.
  const auto noise = [&](int axis) {
    return 2.0 * std::sin(97.0 * t + 1.3 * axis + phase_) + std::sin(151.0 * t + phase_);
  };
  entry.acc = {Lsb(noise(0)), Lsb(noise(1)), Lsb(981.0 + noise(2))};
  entry.gyr = {Lsb(noise(3)), Lsb(noise(4)), Lsb(noise(5))};
  // 20 uT north (y), 35 uT down, at 16 LSB/uT.
  entry.mag = {Lsb(noise(6)), Lsb(320.0 + noise(7)), Lsb(-560.0 + noise(8))};
  entry.quat = {16384, 0, 0, 0};
  entry.calib_stat = 0xFF;
  entry.sys_status = 5;  // fusion algorithm running
  entry.status = kStatusMagNew;
}

SimulatedHub::SimulatedHub(Transport transport, int host_port)
    : transport_(transport), host_port_(host_port) {
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    sources_[id] = std::make_unique<RestingSource>(id);
  }
  if (transport == Transport::kSerial) {
    pty_ = std::make_unique<serial::PseudoTerminal>("simulated sensor hub");
  } else {
    udp_fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    if (udp_fd_ < 0 || bind(udp_fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        getsockname(udp_fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      throw std::runtime_error(std::string("simulated sensor hub: no UDP socket on 127.0.0.1: ") +
                               std::strerror(errno));
    }
    udp_port_ = ntohs(address.sin_port);
  }
  stop_fd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  thread_ = std::thread([this] { Run(); });
}

SimulatedHub::~SimulatedHub() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t written = write(stop_fd_, &one, sizeof one);
  thread_.join();
  close(stop_fd_);
  if (udp_fd_ >= 0) close(udp_fd_);
  if (pty_) pty_->Close();
}

void SimulatedHub::set_source(std::size_t id, std::unique_ptr<SensorSource> source) {
  std::lock_guard lock(mutex_);
  sources_.at(id) = std::move(source);
}

void SimulatedHub::set_frame_observer(FrameObserver observer) {
  std::lock_guard lock(mutex_);
  frame_observer_ = std::move(observer);
}

Uid SimulatedHub::uid(std::size_t id) const {
  Uid uid{};
  uid[0] = 0xA0;
  uid[15] = static_cast<std::uint8_t>(id);
  return uid;
}

void SimulatedHub::SetMissing(std::size_t id, bool missing) {
  std::lock_guard lock(mutex_);
  missing_.at(id) = missing;
}
void SimulatedHub::SetStuck(std::size_t id, bool stuck) {
  std::lock_guard lock(mutex_);
  stuck_.at(id) = stuck;
}
void SimulatedHub::BusErrors(std::size_t id, int cycles) {
  std::lock_guard lock(mutex_);
  bus_errors_.at(id) = cycles;
}
void SimulatedHub::DamageNextFrames(int count) {
  std::lock_guard lock(mutex_);
  damage_next_ = count;
}
void SimulatedHub::Reset() {
  std::lock_guard lock(mutex_);
  booted_ = Clock::now();
  tx_seq_ = 0;
  sample_counter_ = 0;
  mask_ = kAllSensors;
  rate_hz_ = 100;
  opr_mode_ = kModeNdof;
  calibration_ = {};
  next_status_ = booted_;
}
void SimulatedHub::Silence() { silent_ = true; }
void SimulatedHub::Speak() { silent_ = false; }

std::optional<CalibData> SimulatedHub::calibration(std::size_t id) const {
  std::lock_guard lock(mutex_);
  return calibration_.at(id);
}

bool SimulatedHub::WaitFor(const std::function<bool()>& done,
                           std::chrono::milliseconds timeout) const {
  // `done` may call the accessors, which lock mutex_: it is called without it.
  const Clock::time_point deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() >= deadline) return false;
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::milliseconds(10));
  }
  return true;
}

std::uint64_t SimulatedHub::HubMicros(Clock::time_point now) const {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(now - booted_).count());
}

void SimulatedHub::Run() {
  std::vector<char> buffer(4096);
  std::vector<StreamEvent> events;
  while (true) {
    const int input = transport_ == Transport::kSerial ? pty_->master_fd() : udp_fd_;
    pollfd fds[2] = {{stop_fd_, POLLIN, 0}, {input, POLLIN, 0}};
    Clock::time_point next_due;
    {
      std::lock_guard lock(mutex_);  // Reset() on the test's thread moves both
      next_due = std::min(next_cycle_, next_status_);
    }
    const auto wait =
        std::chrono::duration_cast<std::chrono::milliseconds>(next_due - Clock::now());
    poll(fds, 2, static_cast<int>(std::clamp<std::int64_t>(wait.count(), 0, 10)));
    if ((fds[0].revents & POLLIN) != 0) return;
    std::lock_guard lock(mutex_);
    if ((fds[1].revents & POLLIN) != 0) {
      if (transport_ == Transport::kSerial) {
        const ssize_t got = read(input, buffer.data(), buffer.size());
        events.clear();
        if (got > 0)
          receiver_.Feed(std::string_view(buffer.data(), static_cast<std::size_t>(got)), events);
        for (const StreamEvent& event : events) {
          if (const auto* frame = std::get_if<ReceivedFrame>(&event)) {
            Handle(frame->frame);
          } else {
            ++faults_received_;
          }
        }
      } else {
        sockaddr_in from{};
        socklen_t length = sizeof from;
        const ssize_t got = recvfrom(input, buffer.data(), buffer.size(), 0,
                                     reinterpret_cast<sockaddr*>(&from), &length);
        if (got > 0) {
          host_port_ = ntohs(from.sin_port);  // answer whoever commands
          const Decoded decoded = DecodeFrame(
              std::string_view(buffer.data(), static_cast<std::size_t>(got)), Sender::kHost);
          if (decoded.ok) {
            Handle(decoded.frame);
          } else {
            ++faults_received_;
          }
        }
      }
    }
    const Clock::time_point now = Clock::now();
    if (now >= next_cycle_) Cycle(now);
    changed_.notify_all();
  }
}

void SimulatedHub::SendFrame(const Message& message, std::uint64_t hub_us) {
  if (silent_) return;
  const Frame frame{.seq = tx_seq_++, .hub_time_us = hub_us, .message = message};
  const std::uint32_t damage = damage_next_ > 0 ? 0x5A5A5A5Au : 0u;
  if (damage != 0) --damage_next_;
  if (transport_ == Transport::kSerial) {
    pty_->Write(EncodeSerial(frame, damage));
  } else if (host_port_ != 0) {
    const std::string raw = EncodeRaw(frame, damage);
    sockaddr_in host{};
    host.sin_family = AF_INET;
    host.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    host.sin_port = htons(static_cast<std::uint16_t>(host_port_));
    sendto(udp_fd_, raw.data(), raw.size(), 0, reinterpret_cast<sockaddr*>(&host), sizeof host);
  }
}

void SimulatedHub::Cycle(Clock::time_point now) {
  const Clock::duration period = std::chrono::microseconds(1'000'000 / rate_hz_.load());
  next_cycle_ += period;
  if (next_cycle_ <= now) next_cycle_ = now + period;  // fell behind
  const std::uint64_t hub_us = HubMicros(now);
  const double t = static_cast<double>(hub_us) * 1e-6;
  ImuFrame imu{.sample_counter = sample_counter_++};
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    if (((mask_ >> id) & 1u) == 0 || missing_[id]) continue;
    SensorEntry& entry = imu.entries[imu.count++];
    if (bus_errors_[id] > 0) {
      --bus_errors_[id];
      ++bus_error_counts_[BusOf(id)];
      entry = last_[id];
      entry.status = kStatusBusError | kStatusStale;
    } else if (stuck_[id]) {
      entry = last_[id];
      entry.status &= static_cast<std::uint8_t>(~kStatusMagNew);
    } else {
      entry = SensorEntry{};
      sources_[id]->Read(t, entry);
      last_[id] = entry;
    }
    entry.sensor_id = static_cast<std::uint8_t>(id);
    entry.status |= kStatusPresent;
    const bool fusion = opr_mode_ >= 0x08;
    if (fusion) {
      entry.status |= kStatusFusion;
    } else {
      entry.quat = {};
    }
    // The buses are read one after another, 0.8 ms a sensor, before the frame is assembled.
    entry.dt_us = static_cast<std::int16_t>(-800 * static_cast<int>(kSensorCount - id));
  }
  SendFrame(imu, hub_us);
  if (frame_observer_) frame_observer_(imu, Clock::now());
  ++frames_sent_;
  if (now >= next_status_) {
    next_status_ = now + std::chrono::seconds(1);
    HubStatus status{.firmware = 1,
                     .cycle_us = static_cast<std::uint16_t>(800 * kSensorCount),
                     .bus_count = kBuses};
    for (std::size_t bus = 0; bus < kBuses; ++bus)
      status.buses[bus].errors = bus_error_counts_[bus];
    for (std::size_t id = 0; id < kSensorCount; ++id) {
      SensorInfo& info = status.sensors[status.sensor_count++];
      info = {.sensor_id = static_cast<std::uint8_t>(id),
              .chip_id = missing_[id] ? std::uint8_t{0} : std::uint8_t{0xA0},
              .sw_rev = 0x0311,
              .st_result = 0x0F,
              .bus = BusOf(id),
              .uid = uid(id)};
    }
    SendFrame(status, hub_us);
  }
}

void SimulatedHub::Handle(const Frame& frame) {
  ++commands_received_;
  const std::uint64_t hub_us = HubMicros(Clock::now());
  Ack ack{.command = TypeOf(frame.message), .command_seq = frame.seq};
  const auto absent = [this](std::size_t id) { return missing_[id]; };
  if (const auto* mode = std::get_if<SetMode>(&frame.message)) {
    mask_ = mode->sensor_mask;
    opr_mode_ = mode->opr_mode;
    rate_hz_ = mode->rate_hz;
  } else if (const auto* get = std::get_if<GetCalib>(&frame.message)) {
    if (absent(get->sensor_id)) {
      ack.status = AckStatus::kAbsent;
    } else {
      CalibBlob blob{.sensor_id = get->sensor_id, .uid = uid(get->sensor_id)};
      blob.data = calibration_[get->sensor_id].value_or(CalibData{});
      blob.data[21] = static_cast<std::uint8_t>(0x40 + get->sensor_id);  // some radius
      SendFrame(blob, hub_us);
    }
  } else if (const auto* set = std::get_if<SetCalib>(&frame.message)) {
    if (absent(set->sensor_id)) {
      ack.status = AckStatus::kAbsent;
    } else if (set->uid != uid(set->sensor_id)) {
      ack.status = AckStatus::kWrongSensor;
    } else {
      calibration_[set->sensor_id] = set->data;
    }
  } else if (const auto* reset = std::get_if<hub::Reset>(&frame.message)) {
    for (std::size_t id = 0; id < kSensorCount; ++id) {
      if ((reset->sensor_mask >> id) & 1u) calibration_[id].reset();
    }
  } else if (const auto* sync = std::get_if<Sync>(&frame.message)) {
    ack.echo = sync->host_time_ns;
  }
  SendFrame(ack, hub_us);
}

}  // namespace plexus::hand::hub
