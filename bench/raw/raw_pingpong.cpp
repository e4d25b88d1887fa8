// The raw Fast DDS baseline of the ping-pong benchmark (docs/performance.md, items c, c' and the
// hop model): the same message (plexus::bench::Sample64, type name identical to Plexus'), the same
// topics and the same QoS as the Plexus DDS bridge (core/src/runtime/dds_bridge.cpp), without
// Plexus.
//
//   raw_pingpong --role echo --domain 202 [--transport udp|default]
//                [--hop listener|thread|thread_pub] [--duration S]
//   raw_pingpong --role ping --domain 202 [--transport udp|default]
//                [--hop listener|thread|thread_pub] [--rate HZ] [--count N] [--warmup N]
//                [--label L] [--output FILE]
//   both roles: [--reliability reliable|best_effort] (default reliable, as the bench/ graphs)
//
// --transport udp: UDPv4 as the only transport, as Plexus; default: Fast DDS' built-in
// transports (SHM + UDPv4). Data sharing is off in both, as in Plexus.
// --hop listener: the echo is written from the DataReader listener, and the ping's receiver
// stamps in the listener (the classic Fast DDS latency test). --hop thread: the listener queues
// the sample and wakes a second thread through an eventfd, which that thread waits for in
// epoll_wait (with a timerfd for the ping period) and which does the work: the receive side of a
// Plexus host's executor, without the rest of Plexus. --hop thread_pub: as thread, and that
// thread does not call write() itself but queues the sample for a publisher thread woken by a
// second eventfd, as the bridge's publisher thread (commit 5093e41): the whole Plexus structure.
//
// The ping side waits until both its endpoints matched the echo's, then sends warmup + count
// (+ 2 %) pings; common/round_trip.h ignores the first `warmup` pongs and measures the next
// `count`. Stamps are CLOCK_MONOTONIC, taken just before write() and at entry to the code that
// consumes the sample, as in the bench/ components. Prints (or appends to --output) the same
// summary lines as bench/RoundTripStats: <label>.rtt, <label>.a_to_b, <label>.b_to_a.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <signal.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <string>
#include <thread>

#include "bench.h"
#include "benchPubSubTypes.h"
#include "common/latency_stats.h"
#include "common/round_trip.h"

namespace {

namespace dds = eprosima::fastdds::dds;
using plexus::bench::MonotonicNs;
using plexus::bench::RoundTripRecorder;
using plexus::bench::Sample64;

struct Options {
  std::string role;
  int domain = 202;
  std::string transport = "udp";
  std::string hop = "listener";
  std::string reliability = "reliable";
  double rate_hz = 1000.0;
  long count = 20000;
  long warmup = 2000;
  double duration_s = 0.0;  // echo: 0 = until SIGINT/SIGTERM
  std::string label;
  std::string output;
};

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

[[noreturn]] void Usage(const char* message) {
  std::fprintf(stderr, "raw_pingpong: %s (see the comment at the top of raw_pingpong.cpp)\n",
               message);
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) Usage(("missing value after " + flag).c_str());
    const char* value = argv[++i];
    if (flag == "--role")
      options.role = value;
    else if (flag == "--domain")
      options.domain = std::atoi(value);
    else if (flag == "--transport")
      options.transport = value;
    else if (flag == "--hop")
      options.hop = value;
    else if (flag == "--reliability")
      options.reliability = value;
    else if (flag == "--rate")
      options.rate_hz = std::atof(value);
    else if (flag == "--count")
      options.count = std::atol(value);
    else if (flag == "--warmup")
      options.warmup = std::atol(value);
    else if (flag == "--duration")
      options.duration_s = std::atof(value);
    else if (flag == "--label")
      options.label = value;
    else if (flag == "--output")
      options.output = value;
    else
      Usage(("unknown option " + flag).c_str());
  }
  if (options.role != "ping" && options.role != "echo") Usage("--role must be ping or echo");
  if (options.transport != "udp" && options.transport != "default") {
    Usage("--transport must be udp or default");
  }
  if (options.hop != "listener" && options.hop != "thread" && options.hop != "thread_pub") {
    Usage("--hop must be listener, thread or thread_pub");
  }
  if (options.reliability != "reliable" && options.reliability != "best_effort") {
    Usage("--reliability must be reliable or best_effort");
  }
  if (options.rate_hz <= 0 || options.count <= 0 || options.warmup < 0)
    Usage("bad rate/count/warmup");
  if (options.label.empty()) options.label = "raw_" + options.transport + "_" + options.hop;
  return options;
}

// The QoS of core/src/runtime/dds_bridge.cpp for a topic declared with this reliability, depth 1.
template <typename Qos>
void ApplyPlexusQos(Qos& qos, const std::string& reliability) {
  qos.reliability().kind =
      reliability == "reliable" ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.data_sharing().off();
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

// Listener thread -> consumer thread, as the bridge's ReceiveQueue: the producer side under a
// mutex, the consumer side lock-free, an eventfd to wake the consumer.
class HopQueue {
 public:
  HopQueue() : wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {}
  ~HopQueue() { close(wake_fd_); }
  int wake_fd() const { return wake_fd_; }

  // Listener thread: takes every available sample into the ring, then wakes the consumer.
  void TakeAll(dds::DataReader* reader) {
    bool any = false;
    {
      std::lock_guard lock(mutex_);
      dds::SampleInfo info;
      for (;;) {
        const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
        Sample64* slot = tail - head_.load(std::memory_order_acquire) >= slots_.size()
                             ? &scratch_
                             : &slots_[tail % slots_.size()];
        if (reader->take_next_sample(slot, &info) != ReturnCode_t::RETCODE_OK) break;
        if (!info.valid_data || slot == &scratch_) continue;
        tail_.store(tail + 1, std::memory_order_release);
        any = true;
      }
    }
    if (any) {
      const std::uint64_t one = 1;
      [[maybe_unused]] const ssize_t written = write(wake_fd_, &one, sizeof one);
    }
  }

  // Consumer thread.
  template <typename Sink>
  void Drain(Sink&& sink) {
    std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    for (; head != tail; ++head) sink(slots_[head % slots_.size()]);
    head_.store(head, std::memory_order_release);
  }

 private:
  int wake_fd_;
  std::mutex mutex_;
  std::array<Sample64, 64> slots_;
  Sample64 scratch_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

// Writes a sample: directly, or through a publisher thread as the bridge does it (a queue the
// caller fills, one eventfd write per batch when the thread is not already signalled, the thread
// blocked in read() on the eventfd).
class Sender {
 public:
  Sender(dds::DataWriter* writer, bool publisher_thread) : writer_(writer) {
    if (!publisher_thread) return;
    fd_ = eventfd(0, EFD_CLOEXEC);
    thread_ = std::thread([this] { Loop(); });
  }
  ~Sender() {
    if (!thread_.joinable()) return;
    stopping_.store(true);
    Signal();
    thread_.join();
    close(fd_);
  }
  void Send(const Sample64& sample) {
    if (!thread_.joinable()) {
      writer_->write(const_cast<Sample64*>(&sample));
      return;
    }
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= slots_.size()) return;  // full: drop
    slots_[tail % slots_.size()] = sample;
    tail_.store(tail + 1, std::memory_order_release);
    if (!signalled_.exchange(true, std::memory_order_acq_rel)) Signal();
  }

 private:
  void Signal() {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t written = write(fd_, &one, sizeof one);
  }
  void Loop() {
    while (!stopping_.load()) {
      std::uint64_t count = 0;
      [[maybe_unused]] const ssize_t got = read(fd_, &count, sizeof count);  // blocks
      signalled_.store(false, std::memory_order_release);
      std::uint64_t head = head_.load(std::memory_order_relaxed);
      for (; head != tail_.load(std::memory_order_acquire); ++head) {
        writer_->write(&slots_[head % slots_.size()]);
        head_.store(head + 1, std::memory_order_release);
      }
    }
  }

  dds::DataWriter* writer_;
  int fd_ = -1;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> signalled_{false};
  std::array<Sample64, 64> slots_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

struct Endpoints {
  dds::DomainParticipant* participant = nullptr;
  dds::DataWriter* writer = nullptr;
  dds::DataReader* reader = nullptr;
};

Endpoints Create(const Options& options, const char* write_topic, const char* read_topic) {
  Endpoints endpoints;
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name("raw_pingpong/" + options.role);
  if (options.transport == "udp") {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  endpoints.participant =
      dds::DomainParticipantFactory::get_instance()->create_participant(options.domain, qos);
  if (endpoints.participant == nullptr) Usage("cannot create the participant");
  dds::TypeSupport type(new plexus::bench::Sample64PubSubType());
  type.register_type(endpoints.participant);
  dds::Topic* out = endpoints.participant->create_topic(write_topic, type.get_type_name(),
                                                        dds::TOPIC_QOS_DEFAULT);
  dds::Topic* in =
      endpoints.participant->create_topic(read_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  dds::Publisher* publisher = endpoints.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  dds::Subscriber* subscriber =
      endpoints.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  dds::DataWriterQos writer_qos = dds::DATAWRITER_QOS_DEFAULT;
  ApplyPlexusQos(writer_qos, options.reliability);
  endpoints.writer = publisher->create_datawriter(out, writer_qos);
  dds::DataReaderQos reader_qos = dds::DATAREADER_QOS_DEFAULT;
  ApplyPlexusQos(reader_qos, options.reliability);
  endpoints.reader =
      subscriber->create_datareader(in, reader_qos, nullptr, dds::StatusMask::none());
  if (endpoints.writer == nullptr || endpoints.reader == nullptr) Usage("cannot create endpoints");
  return endpoints;
}

void Destroy(Endpoints& endpoints) {
  endpoints.reader->set_listener(nullptr);
  endpoints.participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(endpoints.participant);
}

// ---- echo ----

class EchoListener final : public dds::DataReaderListener {
 public:
  EchoListener(dds::DataWriter* writer, HopQueue* queue) : writer_(writer), queue_(queue) {}
  void on_data_available(dds::DataReader* reader) override {
    if (queue_ != nullptr) {
      queue_->TakeAll(reader);
      return;
    }
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      sample_.echo_ns(static_cast<std::uint64_t>(MonotonicNs()));
      writer_->write(&sample_);
      ++echoed;
    }
  }
  std::uint64_t echoed = 0;

 private:
  dds::DataWriter* writer_;
  HopQueue* queue_;
  Sample64 sample_;
};

int RunEcho(const Options& options) {
  Endpoints endpoints = Create(options, "bench/pong", "bench/ping");
  HopQueue queue;
  const bool hop = options.hop != "listener";
  EchoListener listener(endpoints.writer, hop ? &queue : nullptr);
  endpoints.reader->set_listener(&listener, dds::StatusMask::data_available());
  const std::int64_t end_ns =
      options.duration_s > 0 ? MonotonicNs() + static_cast<std::int64_t>(options.duration_s * 1e9)
                             : INT64_MAX;
  if (hop) {
    auto sender = std::make_unique<Sender>(endpoints.writer, options.hop == "thread_pub");
    const int epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.fd = queue.wake_fd();
    epoll_ctl(epoll_fd, EPOLL_CTL_ADD, queue.wake_fd(), &event);
    Sample64 reply;
    while (!g_stop.load() && MonotonicNs() < end_ns) {
      epoll_event events[4];
      if (epoll_wait(epoll_fd, events, 4, 100) <= 0) continue;
      std::uint64_t value;
      [[maybe_unused]] const ssize_t drained = read(queue.wake_fd(), &value, sizeof value);
      queue.Drain([&](const Sample64& ping) {
        reply = ping;
        reply.echo_ns(static_cast<std::uint64_t>(MonotonicNs()));
        sender->Send(reply);
        ++listener.echoed;
      });
    }
    close(epoll_fd);
  } else {
    while (!g_stop.load() && MonotonicNs() < end_ns) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  Destroy(endpoints);
  std::fprintf(stderr, "raw_pingpong: echoed %llu samples\n",
               static_cast<unsigned long long>(listener.echoed));
  return 0;
}

// ---- ping ----

void Take(RoundTripRecorder& stats, const Sample64& pong, std::int64_t now) {
  stats.Take(pong.origin_seq(), static_cast<std::int64_t>(pong.origin_ns()),
             static_cast<std::int64_t>(pong.echo_ns()), now);
}

// Waits until the ping writer and the pong reader have matched the echo's endpoints.
bool WaitForMatch(const Endpoints& endpoints, double timeout_s) {
  const std::int64_t end_ns = MonotonicNs() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (MonotonicNs() < end_ns && !g_stop.load()) {
    dds::PublicationMatchedStatus published;
    dds::SubscriptionMatchedStatus subscribed;
    endpoints.writer->get_publication_matched_status(published);
    endpoints.reader->get_subscription_matched_status(subscribed);
    if (published.current_count > 0 && subscribed.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

class PongListener final : public dds::DataReaderListener {
 public:
  PongListener(RoundTripRecorder* stats, HopQueue* queue) : stats_(stats), queue_(queue) {}
  void on_data_available(dds::DataReader* reader) override {
    if (queue_ != nullptr) {
      queue_->TakeAll(reader);
      return;
    }
    const std::int64_t now = MonotonicNs();
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) Take(*stats_, sample_, now);
    }
  }

 private:
  RoundTripRecorder* stats_;
  HopQueue* queue_;
  Sample64 sample_;
};

int RunPing(const Options& options) {
  Endpoints endpoints = Create(options, "bench/ping", "bench/pong");
  RoundTripRecorder stats;
  stats.Reserve(static_cast<std::uint64_t>(options.warmup),
                static_cast<std::uint64_t>(options.count));
  // A few more pings than needed, so that a lost one does not leave the measurement short.
  const auto total =
      static_cast<std::uint64_t>(options.count + options.warmup + options.count / 50);
  HopQueue queue;
  const bool hop = options.hop != "listener";
  PongListener listener(&stats, hop ? &queue : nullptr);
  auto sender = std::make_unique<Sender>(endpoints.writer, options.hop == "thread_pub");
  endpoints.reader->set_listener(&listener, dds::StatusMask::data_available());

  const std::int64_t match_start_ns = MonotonicNs();
  if (!WaitForMatch(endpoints, 20.0)) Usage("the echo side did not match within 20 s");
  const double match_ms = (MonotonicNs() - match_start_ns) / 1e6;
  const auto period_ns = static_cast<std::int64_t>(1e9 / options.rate_hz);
  const std::int64_t start_ns = MonotonicNs();
  Sample64 ping;
  // Activation k is due at start + k * period; missed ones are skipped, as the executor does.
  auto due = [&](std::uint64_t activation) {
    return start_ns + static_cast<std::int64_t>(activation) * period_ns;
  };
  auto NextActivation = [&](std::uint64_t activation, std::int64_t now) {
    do {
      ++activation;
    } while (due(activation) <= now);
    return activation;
  };
  auto send = [&](std::uint64_t seq) {
    ping.origin_seq(seq);
    ping.origin_ns(static_cast<std::uint64_t>(MonotonicNs()));
    sender->Send(ping);
  };
  if (hop) {
    // One thread: a timerfd for the period and the queue's eventfd, in one epoll set, as the
    // Plexus executor waits.
    const int timer_fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    const int epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    for (int fd : {timer_fd, queue.wake_fd()}) {
      epoll_event event{};
      event.events = EPOLLIN;
      event.data.fd = fd;
      epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &event);
    }
    std::uint64_t sent = 0;
    std::uint64_t activation = 0;
    std::int64_t end_ns = INT64_MAX;  // set after the last ping: time for its pong to come
    while (!g_stop.load()) {
      const std::int64_t now = MonotonicNs();
      if (sent < total && now >= due(activation)) {
        send(++sent);
        activation = NextActivation(activation, now);
        if (sent == total) end_ns = now + 200 * period_ns;
        continue;
      }
      if (now >= end_ns) break;
      const std::int64_t deadline = sent < total ? due(activation) : end_ns;
      itimerspec timer{};
      timer.it_value.tv_sec = deadline / 1'000'000'000;
      timer.it_value.tv_nsec = deadline % 1'000'000'000;
      timerfd_settime(timer_fd, TFD_TIMER_ABSTIME, &timer, nullptr);
      epoll_event events[4];
      const int count = epoll_wait(epoll_fd, events, 4, -1);
      for (int i = 0; i < count; ++i) {
        std::uint64_t value;
        [[maybe_unused]] const ssize_t drained = read(events[i].data.fd, &value, sizeof value);
        if (events[i].data.fd == queue.wake_fd()) {
          const std::int64_t received_ns = MonotonicNs();
          queue.Drain([&](const Sample64& pong) { Take(stats, pong, received_ns); });
        }
      }
    }
    close(epoll_fd);
    close(timer_fd);
  } else {
    std::uint64_t activation = 0;
    for (std::uint64_t sent = 1; sent <= total && !g_stop.load(); ++sent) {
      const std::int64_t wake_ns = due(activation);
      const timespec wake{static_cast<time_t>(wake_ns / 1'000'000'000), wake_ns % 1'000'000'000};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
      send(sent);
      activation = NextActivation(activation, MonotonicNs());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  sender.reset();
  Destroy(endpoints);  // no listener runs after this

  char extra[64];
  std::snprintf(extra, sizeof extra, " match_ms=%.1f", match_ms);
  const std::vector<std::string> lines = stats.Summarize(options.label, extra);
  if (!plexus::bench::AppendLines(options.output, lines)) Usage("cannot write --output");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = Parse(argc, argv);
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  static_assert(sizeof(Sample64) == 64, "the benchmark message must stay 64 bytes");
  if (Sample64::getCdrSerializedSize(Sample64()) != 64) {
    std::fprintf(stderr, "raw_pingpong: Sample64 serializes to %zu bytes, not 64\n",
                 Sample64::getCdrSerializedSize(Sample64()));
    return 1;
  }
  return options.role == "ping" ? RunPing(options) : RunEcho(options);
}
