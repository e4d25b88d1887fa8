// File: common/serial/pseudo_terminal.h
//
// A pseudo-terminal standing in for a USB serial board in tests and simulators: the driver under
// test opens slave_path() as it would /dev/ttyACM0, with real termios, and the simulated board
// reads and writes the master. The slave is held open as well, so that the master does not hang
// up between two openings by the host, and set raw, as a USB serial line is (no echo, no line
// editing) until the host sets it up itself.
//
// Example:
//   PseudoTerminal pty("simulated board");
//   harness.Set("device", pty.slave_path());
//   pty.Write("123\n");
//   pty.WaitUntilHostRead(std::chrono::seconds(1));
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <string_view>

namespace plexus::serial {

class PseudoTerminal {
 public:
  // Opens a fresh PTY; throws std::runtime_error starting with `owner` and naming the failing
  // step when the system has none to give.
  explicit PseudoTerminal(const std::string& owner);
  ~PseudoTerminal() { Close(); }
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  // The serial device the host opens (/dev/pts/N).
  const std::string& slave_path() const { return slave_path_; }
  // The master, non-blocking, for the board's own thread to poll() and read(); -1 once closed.
  // That thread must have stopped before Close().
  int master_fd() const { return master_fd_; }

  // Board -> host. A full buffer (nobody reading) loses the bytes, as a UART's does.
  void Write(std::string_view bytes);
  // Waits up to `timeout` until the host has read every byte written so far (true), or gives up
  // (false; also once closed): bytes still unread when the master closes are lost with it.
  bool WaitUntilHostRead(std::chrono::milliseconds timeout) const;
  // Closes both ends: the host's reads fail as when a USB cable is pulled.
  void Close();

 private:
  mutable std::mutex mutex_;  // around the descriptors: Write and Close come from any thread
  int master_fd_ = -1;
  int slave_fd_ = -1;
  std::string slave_path_;
};

}  // namespace plexus::serial
