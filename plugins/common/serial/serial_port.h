// File: common/serial/serial_port.h
//
// A serial device opened the way a driver's I/O thread needs it: raw 8N1 bytes (no echo, no line
// editing, no CR/LF translation, no flow control), non-blocking, never the controlling terminal,
// and exclusive (a second opener gets EBUSY, so two drivers cannot fight over one board).
// The caller polls and reads the descriptor itself.
//
// Example:
//   SerialPort port;
//   if (Status opened = port.Open("/dev/ttyACM0", B115200); !opened.ok()) {
//     log().Warn("%s", opened.message().c_str());
//   }
//   ... poll(port.fd(), ...), read(port.fd(), ...)
#pragma once

#include <termios.h>

#include <string>
#include <vector>

#include "plexus/parameters.h"
#include "plexus/status.h"

namespace plexus::serial {

// The baud rates a driver can offer as an enum parameter (names as the graph writes them).
inline const std::vector<EnumChoice<speed_t>> kBaudRates{
    {"9600", B9600},       {"19200", B19200},     {"38400", B38400},   {"57600", B57600},
    {"115200", B115200},   {"230400", B230400},   {"460800", B460800}, {"500000", B500000},
    {"1000000", B1000000}, {"2000000", B2000000},
};

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { Close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens and configures `device`; kUnavailable naming the device and the failing step otherwise
  // ("cannot open /dev/ttyACM0: No such file or directory").
  Status Open(const std::string& device, speed_t speed);
  void Close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace plexus::serial
