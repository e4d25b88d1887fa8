#include "common/serial/pseudo_terminal.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <string>

namespace plexus::serial {
namespace {

using namespace std::chrono_literals;

TEST(PseudoTerminal, CarriesBytesBothWaysAndSaysWhenTheHostReadThem) {
  PseudoTerminal pty("pty test");
  const int host = ::open(pty.slave_path().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(host, 0);
  pty.Write("123\n");
  EXPECT_FALSE(pty.WaitUntilHostRead(0ms));  // written, not read yet
  pollfd readable{.fd = host, .events = POLLIN, .revents = 0};
  ASSERT_EQ(::poll(&readable, 1, 5000), 1);
  char buffer[16];
  ASSERT_EQ(::read(host, buffer, sizeof buffer), 4);
  EXPECT_EQ(std::string(buffer, 4), "123\n");  // raw: no CR added, no echo
  EXPECT_TRUE(pty.WaitUntilHostRead(5s));

  ASSERT_EQ(::write(host, "i", 1), 1);
  pollfd from_host{.fd = pty.master_fd(), .events = POLLIN, .revents = 0};
  ASSERT_EQ(::poll(&from_host, 1, 5000), 1);
  ASSERT_EQ(::read(pty.master_fd(), buffer, sizeof buffer), 1);
  EXPECT_EQ(buffer[0], 'i');
  ::close(host);
}

TEST(PseudoTerminal, ClosingHangsUpOnTheHost) {
  PseudoTerminal pty("pty test");
  const int host = ::open(pty.slave_path().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(host, 0);
  pty.Close();
  EXPECT_EQ(pty.master_fd(), -1);
  EXPECT_FALSE(pty.WaitUntilHostRead(0ms));
  char byte;
  EXPECT_LE(::read(host, &byte, 1), 0);  // EIO or end of file, as a pulled USB cable
  ::close(host);
}

}  // namespace
}  // namespace plexus::serial
