#include "common/serial/serial_port.h"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "common/serial/pseudo_terminal.h"

namespace plexus::serial {
namespace {

using ::testing::HasSubstr;

TEST(SerialPort, SetsTheDeviceRawAtTheChosenSpeed) {
  PseudoTerminal board("serial port test");
  // Undo what the board did, so the port has to do it all: a PTY starts cooked, with echo.
  int cooked_fd = ::open(board.slave_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(cooked_fd, 0);
  termios cooked{};
  ASSERT_EQ(::tcgetattr(cooked_fd, &cooked), 0);
  cooked.c_lflag |= ICANON | ECHO | ISIG;
  cooked.c_oflag |= OPOST | ONLCR;
  cooked.c_iflag |= ICRNL | IXON;
  ::cfsetspeed(&cooked, B9600);
  ASSERT_EQ(::tcsetattr(cooked_fd, TCSANOW, &cooked), 0);
  ::close(cooked_fd);

  SerialPort port;
  const Status opened = port.Open(board.slave_path(), B57600);
  ASSERT_TRUE(opened.ok()) << opened.message();
  termios settings{};
  ASSERT_EQ(::tcgetattr(port.fd(), &settings), 0);
  EXPECT_EQ(::cfgetispeed(&settings), static_cast<speed_t>(B57600));
  EXPECT_EQ(::cfgetospeed(&settings), static_cast<speed_t>(B57600));
  EXPECT_EQ(settings.c_lflag & (ICANON | ECHO | ISIG), 0u);
  EXPECT_EQ(settings.c_oflag & OPOST, 0u);
  EXPECT_EQ(settings.c_iflag & (ICRNL | IXON), 0u);
  EXPECT_EQ(settings.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(settings.c_cflag & (CSTOPB | PARENB | CRTSCTS), 0u);
  EXPECT_NE(settings.c_cflag & CLOCAL, 0u);
  EXPECT_EQ(settings.c_cc[VMIN], 1);  // EAGAIN, not 0, when nothing is waiting
  EXPECT_EQ(settings.c_cc[VTIME], 0);
  EXPECT_NE(::fcntl(port.fd(), F_GETFL) & O_NONBLOCK, 0);
}

TEST(SerialPort, KeepsOthersOffTheDeviceWhileOpen) {
  PseudoTerminal board("serial port test");
  SerialPort port;
  const Status opened = port.Open(board.slave_path(), B115200);
  ASSERT_TRUE(opened.ok()) << opened.message();
  int exclusive = 0;
  ASSERT_EQ(::ioctl(port.fd(), TIOCGEXCL, &exclusive), 0);
  EXPECT_EQ(exclusive, 1);
  if (::geteuid() != 0) {  // root may open an exclusive tty anyway
    SerialPort second;
    const Status busy = second.Open(board.slave_path(), B115200);
    EXPECT_EQ(busy.code(), StatusCode::kUnavailable);
    EXPECT_EQ(busy.message(), "cannot open " + board.slave_path() + ": Device or resource busy");
  }
}

TEST(SerialPort, SaysWhichDeviceCouldNotBeOpenedAndWhy) {
  SerialPort port;
  const Status absent = port.Open("/dev/no_such_board", B115200);
  EXPECT_EQ(absent.code(), StatusCode::kUnavailable);
  EXPECT_EQ(absent.message(), "cannot open /dev/no_such_board: No such file or directory");
  EXPECT_THAT(port.Open("/dev/null", B115200).message(),
              HasSubstr("/dev/null: tcgetattr (is it a serial device?) failed: "));
  EXPECT_FALSE(port.is_open());
}

}  // namespace
}  // namespace plexus::serial
