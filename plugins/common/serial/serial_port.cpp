#include "common/serial/serial_port.h"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace plexus::serial {

Status SerialPort::Open(const std::string& device, speed_t speed) {
  Close();
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Status::Unavailable("cannot open " + device + ": " + std::strerror(errno));
  const auto fail = [&](const char* step) {
    Status failed = Status::Unavailable(device + ": " + step + " failed: " + std::strerror(errno));
    ::close(fd);
    return failed;
  };
  termios settings{};
  if (::tcgetattr(fd, &settings) != 0) return fail("tcgetattr (is it a serial device?)");
  if (::ioctl(fd, TIOCEXCL) != 0) return fail("TIOCEXCL");
  ::cfmakeraw(&settings);
  settings.c_cflag |= CLOCAL | CREAD;  // no modem control lines; receiver on
  settings.c_cflag &= ~(CSTOPB | CRTSCTS);
  // Reads never wait (O_NONBLOCK; the I/O thread waits in poll()). VMIN 1, not 0: with VMIN 0 a
  // tty read with nothing waiting returns 0, indistinguishable from the end of file, where
  // VMIN 1 gives EAGAIN and keeps 0 for a hang-up.
  settings.c_cc[VMIN] = 1;
  settings.c_cc[VTIME] = 0;
  if (::cfsetispeed(&settings, speed) != 0 || ::cfsetospeed(&settings, speed) != 0) {
    return fail("setting the baud rate");
  }
  if (::tcsetattr(fd, TCSANOW, &settings) != 0) return fail("tcsetattr");
  fd_ = fd;
  return Status::Ok();
}

void SerialPort::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace plexus::serial
