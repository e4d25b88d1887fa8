#include "common/serial/serial_link.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "common/serial/pseudo_terminal.h"
#include "plexus/testing/captured_log.h"
#include "support/files.h"

namespace plexus::serial {
namespace {

using namespace std::chrono_literals;
using Clock = SerialLink::Clock;
using plexus::testing::CapturedLog;
using ::testing::Contains;
using ::testing::HasSubstr;

// Generous: the link thread shares two busy cores with other builds and tests.
constexpr auto kTimeout = 5s;

// Polls `done` every millisecond until it holds (true) or kTimeout passes (false).
bool WaitUntil(const std::function<bool()>& done) {
  const Clock::time_point deadline = Clock::now() + kTimeout;
  while (Clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

// What the board (the PTY's master) has received within kTimeout, until `expected` bytes came.
std::string ReadFromHost(const PseudoTerminal& pty, std::size_t expected) {
  std::string bytes;
  const Clock::time_point deadline = Clock::now() + kTimeout;
  while (bytes.size() < expected && Clock::now() < deadline) {
    pollfd readable{.fd = pty.master_fd(), .events = POLLIN, .revents = 0};
    if (::poll(&readable, 1, 100) != 1) continue;
    char buffer[64];
    const ssize_t count = ::read(pty.master_fd(), buffer, sizeof buffer);
    if (count > 0) bytes.append(buffer, static_cast<std::size_t>(count));
  }
  return bytes;
}

// Records the calls; greets the board once per connection and says goodbye when stopped.
class RecordingProtocol final : public SerialLink::Protocol {
 public:
  void Connected(Clock::time_point) override {
    std::lock_guard lock(mutex_);
    ++connected_;
    greeted_ = false;
  }
  void Received(std::string_view bytes, Clock::time_point) override {
    std::lock_guard lock(mutex_);
    received_.append(bytes);
  }
  void Lost(Clock::time_point) override {
    std::lock_guard lock(mutex_);
    ++lost_;
    open_when_lost_ = link->is_open();
  }
  Clock::time_point Serve(Clock::time_point now) override {
    if (!greeted_) link->Send("hello", "greeting", now);
    greeted_ = true;
    return SerialLink::kNever;
  }
  void Stopping(Clock::time_point now) override { link->Send("bye", "farewell", now); }

  int connected() {
    std::lock_guard lock(mutex_);
    return connected_;
  }
  int lost() {
    std::lock_guard lock(mutex_);
    return lost_;
  }
  bool open_when_lost() {
    std::lock_guard lock(mutex_);
    return open_when_lost_;
  }
  std::string received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

  SerialLink* link = nullptr;

 private:
  std::mutex mutex_;
  int connected_ = 0, lost_ = 0;
  bool open_when_lost_ = false;
  bool greeted_ = false;  // link thread only
  std::string received_;
};

SerialLink::Settings SettingsFor(const std::string& device) {
  return {.device = device,
          .baud = B115200,
          .baud_name = "115200",
          .reconnect_interval = 0.05,
          .connected_note = "; listening",
          .lost_note = "outputs stale"};
}

TEST(SerialLink, HandsTheProtocolTheBytesLetsItSendAndSaysGoodbyeOnStop) {
  PseudoTerminal pty("serial link test");
  CapturedLog log;
  Logger logger("link");
  RecordingProtocol protocol;
  SerialLink link(logger, protocol);
  protocol.link = &link;
  ASSERT_TRUE(link.Start(SettingsFor(pty.slave_path())).ok());
  EXPECT_EQ(ReadFromHost(pty, 5), "hello");  // Serve() once connected
  ASSERT_TRUE(WaitUntil([&] { return link.counters().connected.load(); }));
  EXPECT_EQ(protocol.connected(), 1);
  EXPECT_TRUE(link.stale());  // nothing has said the data is fresh
  pty.Write("abc");
  ASSERT_TRUE(WaitUntil([&] { return protocol.received() == "abc"; }));

  link.Stop();
  EXPECT_EQ(ReadFromHost(pty, 3), "bye");  // Stopping(), before the port closed
  EXPECT_FALSE(link.counters().connected.load());
  EXPECT_EQ(link.counters().frames_sent.load(), 2u);
  EXPECT_EQ(link.counters().connects.load(), 1u);
  EXPECT_EQ(protocol.lost(), 0);
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("connected to " + pty.slave_path() +
                                              " at 115200 baud; listening")));
}

TEST(SerialLink, ALostBoardIsReportedMarkedStaleAndReconnectedWhenItComesBack) {
  plexus::testing::TemporaryDirectory directory;
  const std::string device = directory / "ttyACM0";
  CapturedLog log;
  Logger logger("link");
  RecordingProtocol protocol;
  SerialLink link(logger, protocol);
  protocol.link = &link;
  ASSERT_TRUE(link.Start(SettingsFor(device)).ok());  // no board yet
  ASSERT_TRUE(WaitUntil(
      [&] { return log.FirstWallTimeOf("cannot open " + device + ": No such file").has_value(); }));

  auto first = std::make_unique<PseudoTerminal>("first board");
  std::filesystem::create_symlink(first->slave_path(), device);
  ASSERT_TRUE(WaitUntil([&] { return protocol.connected() == 1; }));
  link.SetStale(false);  // as a protocol does on valid data
  first->Close();        // the cable pulled
  ASSERT_TRUE(WaitUntil([&] { return link.counters().disconnects.load() == 1; }));
  EXPECT_EQ(protocol.lost(), 1);
  EXPECT_TRUE(protocol.open_when_lost());  // Lost() comes before the port closes
  EXPECT_TRUE(link.stale());
  EXPECT_EQ(link.counters().stale_events.load(), 1u);
  EXPECT_FALSE(link.counters().connected.load());

  PseudoTerminal second("second board");
  std::filesystem::remove(device);
  std::filesystem::create_symlink(second.slave_path(), device);
  ASSERT_TRUE(WaitUntil([&] { return protocol.connected() == 2; }));
  EXPECT_EQ(ReadFromHost(second, 5), "hello");
  link.Stop();
  EXPECT_EQ(link.counters().connects.load(), 2u);
  const std::vector<std::string> lines = log.Lines();
  EXPECT_THAT(lines, Contains(HasSubstr("lost " + device)));
  EXPECT_THAT(lines, Contains(HasSubstr("outputs stale; trying again every 0.05 s")));
}

TEST(SerialLink, CountsAReceiversFaultsAndTheSequenceTrackersVerdicts) {
  CapturedLog log;
  Logger logger("link");
  RecordingProtocol protocol;
  SerialLink link(logger, protocol);  // not started: the counting alone
  enum class Kind { kGarbage, kTruncated, kBadChecksum, kMalformed };
  struct Fault {
    Kind kind;
    std::uint64_t bytes;
    std::string message;
  };
  const Clock::time_point now = Clock::now();
  link.Fault(Fault{Kind::kGarbage, 4, "byte 0: garbage"}, now);
  link.Fault(Fault{Kind::kBadChecksum, 9, "byte 4: bad checksum"}, now);
  EXPECT_EQ(link.counters().bad_checksum.load(), 1u);
  EXPECT_EQ(link.counters().truncated.load(), 0u);
  EXPECT_EQ(link.counters().bytes_discarded.load(), 13u);

  SequenceTracker<std::uint16_t> sequence;
  const auto observe = [&](std::uint16_t seq) {
    return link.Sequence(sequence.Observe(seq), seq, 100u + seq, "sample", ": restarted", now);
  };
  EXPECT_TRUE(observe(2));
  EXPECT_TRUE(observe(5));   // 3 and 4 lost
  EXPECT_FALSE(observe(5));  // old data
  EXPECT_TRUE(observe(0));   // the device restarted
  EXPECT_EQ(link.counters().sequence_gaps.load(), 2u);
  EXPECT_EQ(link.counters().frames_missed.load(), 2u);
  EXPECT_EQ(link.counters().device_resets.load(), 1u);
  const std::vector<std::string> lines = log.Lines();
  EXPECT_THAT(lines, Contains(HasSubstr("byte 4: bad checksum")));
  EXPECT_THAT(lines, Contains(HasSubstr("byte 105: sample 5 follows sample 2 (2 missing)")));
  EXPECT_THAT(lines, Contains(HasSubstr("byte 105: sample 5 repeated; ignored as old data")));
  EXPECT_THAT(lines, Contains(HasSubstr("byte 100: sample 0 follows sample 5: restarted")));
}

}  // namespace
}  // namespace plexus::serial
