#include "common/serial/pseudo_terminal.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace plexus::serial {

PseudoTerminal::PseudoTerminal(const std::string& owner) {
  const auto fail = [&](const char* step) {
    const std::string message = owner + ": " + step + ": " + std::strerror(errno);
    Close();
    throw std::runtime_error(message);
  };
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_fd_ < 0) fail("posix_openpt");
  if (::grantpt(master_fd_) != 0) fail("grantpt");
  if (::unlockpt(master_fd_) != 0) fail("unlockpt");
  char name[128];
  if (::ptsname_r(master_fd_, name, sizeof name) != 0) fail("ptsname_r");
  slave_path_ = name;
  slave_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_fd_ < 0) fail("opening the slave");
  termios settings{};
  if (::tcgetattr(slave_fd_, &settings) != 0) fail("tcgetattr");
  ::cfmakeraw(&settings);
  if (::tcsetattr(slave_fd_, TCSANOW, &settings) != 0) fail("tcsetattr");
  if (::fcntl(master_fd_, F_SETFL, O_NONBLOCK) != 0) fail("fcntl");
}

void PseudoTerminal::Write(std::string_view bytes) {
  std::lock_guard lock(mutex_);
  if (master_fd_ >= 0) (void)!::write(master_fd_, bytes.data(), bytes.size());
}

bool PseudoTerminal::WaitUntilHostRead(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (slave_fd_ < 0) return false;
      // The held slave descriptor shares the host's input queue. poll() first moves what the
      // master's write left in the tty's flip buffer into that queue, so a byte written and not
      // yet read always shows as POLLIN.
      pollfd unread{.fd = slave_fd_, .events = POLLIN, .revents = 0};
      if (::poll(&unread, 1, 0) == 0) return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void PseudoTerminal::Close() {
  std::lock_guard lock(mutex_);
  if (master_fd_ >= 0) ::close(master_fd_);
  if (slave_fd_ >= 0) ::close(slave_fd_);
  master_fd_ = slave_fd_ = -1;
}

}  // namespace plexus::serial
