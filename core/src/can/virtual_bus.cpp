#include "can/virtual_bus.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace plexus::can {

namespace {

constexpr std::uint8_t kWarningLimit = 96;   // ISO 11898-1: error warning
constexpr std::uint8_t kPassiveLimit = 128;  // error passive
constexpr std::uint8_t kNoAckStep = 8;       // a transmitter's TEC step per error

bool ValidName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

Frame ErrorFrame(std::uint32_t error_class, TimeNs now) {
  Frame frame;
  frame.error = true;
  frame.id = error_class;
  frame.dlc = kMaxDataLength;
  frame.timestamp_ns = now;
  return frame;
}

}  // namespace

// The endpoints of one in-process bus, and the registry that finds a bus by name.
class VirtualHub {
 public:
  static std::mutex& Mutex() {
    static std::mutex mutex;
    return mutex;
  }
  // NAME -> (hub, shared?): a name is in-process or shared, never both in one process.
  static std::map<std::string, std::pair<std::weak_ptr<VirtualHub>, bool>>& Registry() {
    static std::map<std::string, std::pair<std::weak_ptr<VirtualHub>, bool>> registry;
    return registry;
  }

  std::vector<VirtualBus*> endpoints;
};

// A bus in POSIX shared memory: a ring of frames that any number of processes write to (each
// claims a sequence number with one fetch_add) and each endpoint reads at its own cursor. A slot
// is a seqlock: its sequence is odd while written, 2n+2 once frame n is in it, so a reader
// recognises a slot overwritten by a later lap and counts what it missed.
class SharedRing {
 public:
  static constexpr std::uint32_t kMagic = 0x504C4331;  // "PLC1"
  static constexpr std::uint32_t kVersion = 1;
  static constexpr std::uint64_t kSlots = 4096;

  struct Slot {
    std::atomic<std::uint64_t> sequence;
    std::atomic<std::uint64_t> sender;
    std::atomic<std::int64_t> deliver_ns;
    std::atomic<std::uint64_t> header;  // id | kind bits << 32 | dlc << 40
    std::atomic<std::uint64_t> data;
  };
  struct Layout {
    std::atomic<std::uint32_t> magic;
    std::atomic<std::uint32_t> version;
    std::atomic<std::uint64_t> head;  // the next frame's sequence number
    std::atomic<std::uint64_t> next_endpoint;
    std::atomic<std::uint32_t> attached;
    Slot slots[kSlots];
  };
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free,
                "shared-memory rings need address-free (lock-free) 64-bit atomics");

  static Result<std::unique_ptr<SharedRing>> Attach(const BusUrl& url, const std::string& name) {
    const std::string path = "/plexus-can-" + name;
    bool creator = true;
    int fd = shm_open(path.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
    if (fd < 0 && errno == EEXIST) {
      creator = false;
      fd = shm_open(path.c_str(), O_RDWR, 0600);
    }
    if (fd < 0) {
      return Status::Unavailable("CAN bus \"" + url.url() + "\": cannot open shared memory " +
                                 path + ": " + std::strerror(errno));
    }
    if (creator && ftruncate(fd, sizeof(Layout)) != 0) {
      const int error = errno;
      close(fd);
      shm_unlink(path.c_str());
      return Status::Unavailable("CAN bus \"" + url.url() + "\": cannot size shared memory " +
                                 path + ": " + std::strerror(error));
    }
    // A joiner may see the file before its creator sized it: wait a little for the size.
    struct stat info {};
    for (int i = 0; !creator && i < 1000; ++i) {
      if (fstat(fd, &info) == 0 && info.st_size >= static_cast<off_t>(sizeof(Layout))) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    void* memory = mmap(nullptr, sizeof(Layout), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    close(fd);
    if (memory == MAP_FAILED) {
      return Status::Unavailable("CAN bus \"" + url.url() + "\": cannot map shared memory " + path +
                                 ": " + std::strerror(errno));
    }
    auto* layout = static_cast<Layout*>(memory);
    if (creator) {
      layout->version.store(kVersion, std::memory_order_relaxed);
      layout->magic.store(kMagic, std::memory_order_release);
    }
    for (int i = 0; layout->magic.load(std::memory_order_acquire) != kMagic && i < 1000; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (layout->magic.load(std::memory_order_acquire) != kMagic ||
        layout->version.load(std::memory_order_relaxed) != kVersion) {
      munmap(memory, sizeof(Layout));
      return Status::FailedPrecondition(
          "CAN bus \"" + url.url() + "\": shared memory /dev/shm" + path +
          " is not a plexus CAN ring of version " + std::to_string(kVersion) +
          " (left by another build?); remove it when no process uses it");
    }
    layout->attached.fetch_add(1, std::memory_order_acq_rel);
    return std::unique_ptr<SharedRing>(new SharedRing(layout, path));
  }

  ~SharedRing() {
    if (layout_->attached.fetch_sub(1, std::memory_order_acq_rel) == 1) shm_unlink(path_.c_str());
    munmap(layout_, sizeof(Layout));
  }

  std::uint32_t attached() const { return layout_->attached.load(std::memory_order_acquire); }

  void Write(const Frame& frame) {
    const std::uint64_t n = layout_->head.fetch_add(1, std::memory_order_acq_rel);
    Slot& slot = layout_->slots[n % kSlots];
    slot.sequence.store(2 * n + 1, std::memory_order_relaxed);
    // A seqlock without fences: each payload store is a release, so the odd sequence number is
    // seen before any of them (and each payload load below an acquire, so the second sequence
    // read comes after them). On x86 these are plain moves, and ThreadSanitizer, which does not
    // model fences, sees the order.
    std::uint64_t data = 0;
    std::memcpy(&data, frame.data.data(), sizeof(data));
    const std::uint64_t kind = (frame.extended ? 1u : 0u) | (frame.remote ? 2u : 0u);
    slot.sender.store(endpoint_, std::memory_order_release);
    slot.deliver_ns.store(frame.timestamp_ns, std::memory_order_release);
    slot.header.store(frame.id | kind << 32 | std::uint64_t{frame.dlc} << 40,
                      std::memory_order_release);
    slot.data.store(data, std::memory_order_release);
    slot.sequence.store(2 * n + 2, std::memory_order_release);
  }

  // Hands every frame of other endpoints published since the last call to `deliver`; returns
  // how many were lost because writers lapped this reader.
  template <typename Deliver>
  std::uint64_t Read(Deliver&& deliver) {
    std::uint64_t lost = 0;
    while (true) {
      const std::uint64_t head = layout_->head.load(std::memory_order_acquire);
      if (cursor_ == head) break;
      if (head - cursor_ > kSlots) {  // lapped: the oldest kSlots frames are all that is left
        lost += head - kSlots - cursor_;
        cursor_ = head - kSlots;
        continue;
      }
      Slot& slot = layout_->slots[cursor_ % kSlots];
      const std::uint64_t expected = 2 * cursor_ + 2;
      const std::uint64_t before = slot.sequence.load(std::memory_order_acquire);
      if (before < expected) {
        // Claimed, not yet written. A writer that died here would stall the ring: skip its slot
        // once half a ring has been written after it.
        if (head - cursor_ < kSlots / 2) break;
        ++lost;
        ++cursor_;
        continue;
      }
      const std::uint64_t sender = slot.sender.load(std::memory_order_acquire);
      Frame frame;
      frame.timestamp_ns = slot.deliver_ns.load(std::memory_order_acquire);
      const std::uint64_t header = slot.header.load(std::memory_order_acquire);
      const std::uint64_t data = slot.data.load(std::memory_order_acquire);
      if (before != expected || slot.sequence.load(std::memory_order_relaxed) != expected) {
        ++lost;  // overwritten by a later lap while read
        ++cursor_;
        continue;
      }
      ++cursor_;
      if (sender == endpoint_) continue;
      frame.id = static_cast<std::uint32_t>(header & 0xFFFFFFFF);
      frame.extended = (header >> 32 & 1) != 0;
      frame.remote = (header >> 32 & 2) != 0;
      frame.dlc = static_cast<std::uint8_t>(std::min<std::uint64_t>(header >> 40 & 0xFF, 8));
      std::memcpy(frame.data.data(), &data, sizeof(data));
      deliver(frame);
    }
    return lost;
  }

 private:
  SharedRing(Layout* layout, std::string path)
      : layout_(layout),
        path_(std::move(path)),
        endpoint_(layout->next_endpoint.fetch_add(1, std::memory_order_acq_rel) + 1),
        cursor_(layout->head.load(std::memory_order_acquire)) {}

  Layout* layout_;
  std::string path_;
  std::uint64_t endpoint_;  // unique per bus among the endpoints ever attached
  std::uint64_t cursor_;
};

void VirtualBus::Queue::Push(const Frame& frame) {
  frames_[(head_ + size_) % frames_.size()] = frame;
  ++size_;
}

void VirtualBus::Queue::Pop() {
  head_ = (head_ + 1) % frames_.size();
  --size_;
}

Result<std::unique_ptr<VirtualBus>> VirtualBus::Open(std::string_view url,
                                                     const BusOptions& options) {
  PLEXUS_ASSIGN_OR_RETURN(BusUrl parsed, BusUrl::Parse(url));
  return Open(parsed, options);
}

Result<std::unique_ptr<VirtualBus>> VirtualBus::Open(const BusUrl& url, const BusOptions& options) {
  if (!ValidName(url.target())) {
    return url.Invalid(
        "needs a bus name of 1 to 64 letters, digits, '_', '-' or '.' after "
        "virtual: (e.g. virtual:neck), not \"" +
        url.target() + "\"");
  }
  PLEXUS_RETURN_IF_ERROR(url.CheckNames({"delay", "drop", "drop_count", "drop_at", "duplicate",
                                         "corrupt", "no_ack", "passive_at", "passive_for",
                                         "bus_off_at", "restart_after", "seed", "shared"}));
  for (std::string_view flag : {"no_ack", "shared"}) {
    const UrlOption* option = url.Find(flag);
    if (option && option->has_value) {
      return url.Invalid("option \"" + std::string(flag) + "\" is a flag and takes no value");
    }
  }
  constexpr double kMaxSeconds = 1e9;
  const auto seconds = [&url](std::string_view name) -> Result<std::optional<TimeNs>> {
    if (!url.Find(name)) return std::optional<TimeNs>();
    PLEXUS_ASSIGN_OR_RETURN(double value, url.Number(name, 0, 0, kMaxSeconds));
    return std::optional<TimeNs>(SecondsToNs(value));
  };
  VirtualFaults faults;
  PLEXUS_ASSIGN_OR_RETURN(std::optional<TimeNs> delay, seconds("delay"));
  faults.delay_ns = delay.value_or(0);
  PLEXUS_ASSIGN_OR_RETURN(faults.drop_probability, url.Number("drop", 0, 0, 1));
  PLEXUS_ASSIGN_OR_RETURN(faults.drop_count, url.Count("drop_count", 0));
  PLEXUS_ASSIGN_OR_RETURN(std::optional<TimeNs> drop_at, seconds("drop_at"));
  faults.drop_at_ns = drop_at.value_or(0);
  if (drop_at && faults.drop_count == 0) return url.Invalid("gives drop_at without drop_count");
  PLEXUS_ASSIGN_OR_RETURN(faults.duplicate_probability, url.Number("duplicate", 0, 0, 1));
  PLEXUS_ASSIGN_OR_RETURN(faults.corrupt_probability, url.Number("corrupt", 0, 0, 1));
  faults.no_ack = url.Flag("no_ack");
  PLEXUS_ASSIGN_OR_RETURN(faults.passive_at_ns, seconds("passive_at"));
  PLEXUS_ASSIGN_OR_RETURN(faults.passive_for_ns, seconds("passive_for"));
  if (faults.passive_for_ns && !faults.passive_at_ns) {
    return url.Invalid("gives passive_for without passive_at");
  }
  PLEXUS_ASSIGN_OR_RETURN(faults.bus_off_at_ns, seconds("bus_off_at"));
  PLEXUS_ASSIGN_OR_RETURN(faults.restart_after_ns, seconds("restart_after"));
  if (faults.restart_after_ns && !faults.bus_off_at_ns) {
    return url.Invalid("gives restart_after without bus_off_at");
  }
  PLEXUS_ASSIGN_OR_RETURN(faults.seed, url.Count("seed", 1));

  const bool shared = url.Flag("shared");
  std::unique_ptr<VirtualBus> bus(new VirtualBus(url, options, faults));
  std::lock_guard<std::mutex> lock(VirtualHub::Mutex());
  auto& entry = VirtualHub::Registry()[url.target()];
  std::shared_ptr<VirtualHub> hub = entry.first.lock();
  if (hub && entry.second != shared) {
    return Status::FailedPrecondition("CAN bus \"" + url.url() + "\": virtual:" + url.target() +
                                      " is already open in this " + "process " +
                                      (entry.second ? "with" : "without") +
                                      " ?shared; every endpoint of a bus must say the same");
  }
  if (!hub) {
    hub = std::make_shared<VirtualHub>();
    entry = {hub, shared};
  }
  if (shared) {
    PLEXUS_ASSIGN_OR_RETURN(bus->ring_, SharedRing::Attach(url, url.target()));
  }
  hub->endpoints.push_back(bus.get());
  bus->hub_ = std::move(hub);
  return bus;
}

VirtualBus::VirtualBus(const BusUrl& url, const BusOptions& options, const VirtualFaults& faults)
    : Bus(url.url()),
      faults_(faults),
      received_(options.rx_queue_frames),
      unacknowledged_(options.tx_queue_frames),
      random_state_(faults.seed) {}

VirtualBus::~VirtualBus() {
  std::lock_guard<std::mutex> lock(VirtualHub::Mutex());
  if (!hub_) return;
  std::erase(hub_->endpoints, this);
  ring_.reset();
}

SendResult VirtualBus::Send(const Frame& frame, TimeNs now) {
  Advance(now);
  if (!frame.Valid() || frame.error) return SendResult::kInvalid;
  if (state_ == BusState::kBusOff) {
    ++counters_.tx_dropped;
    return SendResult::kBusOff;
  }
  if (unacknowledged_.empty() && Acknowledged()) {
    Transmit(frame, now);
    return SendResult::kQueued;
  }
  if (unacknowledged_.full()) {
    ++counters_.tx_dropped;
    return SendResult::kQueueFull;
  }
  Frame pending = frame;
  pending.timestamp_ns = now;
  unacknowledged_.Push(pending);
  AttemptWithoutAck(now);
  return SendResult::kQueued;
}

std::optional<Frame> VirtualBus::Receive(TimeNs now) {
  Advance(now);
  if (ring_) {
    counters_.rx_dropped += ring_->Read([this](const Frame& frame) {
      if (state_ != BusState::kBusOff) Enqueue(frame);
    });
  }
  while (!received_.empty() && received_.front().timestamp_ns <= now) {
    const Frame frame = received_.front();
    received_.Pop();
    if (!PassesFilters(filters_, frame)) continue;
    ++(frame.error ? counters_.error_frames : counters_.rx_frames);
    return frame;
  }
  return std::nullopt;
}

Status VirtualBus::SetFilters(std::span<const Filter> filters) {
  filters_.assign(filters.begin(), filters.end());
  return Status::Ok();
}

BusCounters VirtualBus::counters() const {
  BusCounters counters = counters_;
  counters.tx_error_counter = tx_error_counter_;
  return counters;
}

Status VirtualBus::RequestRestart() {
  if (state_ != BusState::kBusOff) {
    return Status::FailedPrecondition("CAN bus \"" + url() + "\" is " + BusStateName(state_) +
                                      ", not bus-off: there is nothing to restart");
  }
  Restart(last_now_);
  return Status::Ok();
}

void VirtualBus::EnterErrorPassive(TimeNs now) {
  if (state_ == BusState::kBusOff) return;
  tx_error_counter_ = std::max(tx_error_counter_, kPassiveLimit);
  ReportErrors(now, 0);
}

void VirtualBus::LeaveErrorPassive(TimeNs now) {
  if (state_ == BusState::kBusOff) return;
  tx_error_counter_ = 0;
  ReportErrors(now, 0);
}

void VirtualBus::EnterBusOff(TimeNs now) {
  if (state_ == BusState::kBusOff) return;
  state_ = BusState::kBusOff;
  bus_off_since_ = now;
  tx_error_counter_ = 255;
  ++counters_.bus_off;
  // The controller's transmit queue goes with it.
  while (!unacknowledged_.empty()) {
    unacknowledged_.Pop();
    ++counters_.tx_dropped;
  }
  Enqueue(ErrorFrame(error_class::kBusOff, now));
}

void VirtualBus::Restart(TimeNs now) {
  state_ = BusState::kErrorActive;
  tx_error_counter_ = 0;
  ++counters_.restarts;
  Enqueue(ErrorFrame(error_class::kRestarted, now));
}

void VirtualBus::Advance(TimeNs now) {
  last_now_ = now;
  if (!origin_) origin_ = now;
  const TimeNs origin = *origin_;
  if (faults_.passive_at_ns && !passive_started_ && now >= origin + *faults_.passive_at_ns) {
    passive_started_ = true;
    EnterErrorPassive(origin + *faults_.passive_at_ns);
  }
  if (passive_started_ && !passive_ended_ && faults_.passive_for_ns &&
      now >= origin + *faults_.passive_at_ns + *faults_.passive_for_ns) {
    passive_ended_ = true;
    LeaveErrorPassive(origin + *faults_.passive_at_ns + *faults_.passive_for_ns);
  }
  if (faults_.bus_off_at_ns && !bus_off_done_ && now >= origin + *faults_.bus_off_at_ns) {
    bus_off_done_ = true;
    EnterBusOff(origin + *faults_.bus_off_at_ns);
  }
  if (state_ == BusState::kBusOff && faults_.restart_after_ns &&
      now >= bus_off_since_ + *faults_.restart_after_ns) {
    Restart(bus_off_since_ + *faults_.restart_after_ns);
  }
  if (unacknowledged_.empty()) return;
  if (!Acknowledged()) {
    AttemptWithoutAck(now);
    return;
  }
  while (!unacknowledged_.empty()) {
    const Frame frame = unacknowledged_.front();
    unacknowledged_.Pop();
    Transmit(frame, now);
  }
}

bool VirtualBus::Acknowledged() const {
  if (faults_.no_ack) return false;
  if (ring_) return ring_->attached() > 1;
  return std::any_of(hub_->endpoints.begin(), hub_->endpoints.end(), [this](VirtualBus* other) {
    return other != this && other->state_ != BusState::kBusOff;
  });
}

void VirtualBus::Transmit(const Frame& frame, TimeNs now) {
  ++counters_.tx_frames;
  if (tx_error_counter_ > 0) {
    --tx_error_counter_;
    ReportErrors(now, 0);
  }
  if (faults_.drop_count > 0 && now >= *origin_ + faults_.drop_at_ns) {
    --faults_.drop_count;
    return;
  }
  if (faults_.drop_probability > 0 && Uniform() < faults_.drop_probability) return;
  Frame sent = frame;
  sent.timestamp_ns = now + faults_.delay_ns;
  if (faults_.corrupt_probability > 0 && Uniform() < faults_.corrupt_probability && sent.dlc > 0 &&
      !sent.remote) {
    const auto bit = static_cast<std::uint32_t>(Uniform() * sent.dlc * 8);
    sent.data[bit / 8] ^= static_cast<std::uint8_t>(1u << bit % 8);
  }
  Deliver(sent);
  if (faults_.duplicate_probability > 0 && Uniform() < faults_.duplicate_probability) {
    Deliver(sent);
  }
}

void VirtualBus::Deliver(const Frame& frame) {
  if (ring_) {
    ring_->Write(frame);
    return;
  }
  for (VirtualBus* other : hub_->endpoints) {
    if (other != this && other->state_ != BusState::kBusOff) other->Enqueue(frame);
  }
}

void VirtualBus::Enqueue(const Frame& frame) {
  if (received_.full()) {
    received_.Pop();
    ++counters_.rx_dropped;
  }
  received_.Push(frame);
}

void VirtualBus::AttemptWithoutAck(TimeNs now) {
  // A controller retransmits an unacknowledged frame at once, again and again: one attempt per
  // distinct graph time keeps the error frames countable. An error-passive transmitter's counter
  // stops rising on ACK errors (ISO 11898-1, fault confinement rule 3, exception 1).
  if (last_attempt_ns_ && now <= *last_attempt_ns_) return;
  last_attempt_ns_ = now;
  if (tx_error_counter_ >= kPassiveLimit) return;
  tx_error_counter_ =
      static_cast<std::uint8_t>(std::min<int>(tx_error_counter_ + kNoAckStep, kPassiveLimit));
  ReportErrors(now, error_class::kTxTimeout | error_class::kNoAck);
}

void VirtualBus::ReportErrors(TimeNs now, std::uint32_t classes) {
  const BusState previous = state_;
  state_ = tx_error_counter_ >= kPassiveLimit   ? BusState::kErrorPassive
           : tx_error_counter_ >= kWarningLimit ? BusState::kErrorWarning
                                                : BusState::kErrorActive;
  std::uint8_t status = 0;
  if (state_ != previous) {
    classes |= error_class::kController;
    status = state_ == BusState::kErrorPassive   ? controller_status::kTxPassive
             : state_ == BusState::kErrorWarning ? controller_status::kTxWarning
                                                 : controller_status::kActive;
  }
  if (classes == 0) return;
  Frame frame = ErrorFrame(classes | error_class::kCounters, now);
  frame.data[1] = status;
  frame.data[6] = tx_error_counter_;
  frame.data[7] = 0;
  Enqueue(frame);
}

double VirtualBus::Uniform() {
  // splitmix64: the same numbers on every platform and standard library.
  std::uint64_t z = (random_state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace plexus::can
