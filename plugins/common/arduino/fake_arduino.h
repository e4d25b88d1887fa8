// File: common/arduino/fake_arduino.h
//
// The Arduino API as far as this repository's sketches use it, for building a sketch on the host
// and testing it with GoogleTest: a fake clock (millis(), micros(), delay() advance it), digital
// and analog pins, Serial with Arduino's Print formatting (floats to 2 decimals by default), and
// Wire with register-level I2C devices that a test plugs in at their addresses. Everything is in
// the global namespace, as the Arduino core's is; a test includes the sketch inside a namespace
// of its own, after this header, with include/ on its include path (its empty <Wire.h> stands for
// the core's).
//
// Example:
//   #include "common/arduino/fake_arduino.h"
//   namespace sketch {
//   #include "neck/imu_link/firmware/neck_imu/neck_imu.ino"
//   }
//   fake_arduino::Reset();
//   fake_arduino::i2c_devices[0x68] = &my_fake_sensor;
//   sketch::setup();
//   fake_arduino::received += "i";
//   sketch::loop();   // fake_arduino::sent holds the reply
#pragma once

#include <math.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

namespace fake_arduino {

// A device on the I2C bus, register by register as most sensors are: a write names a register
// and fills it and the ones after it; a read goes on from the last register named.
class RegisterDevice {
 public:
  virtual ~RegisterDevice() = default;
  void Write(const std::uint8_t* bytes, std::size_t count) {
    if (count == 0) return;
    pointer_ = bytes[0];
    for (std::size_t i = 1; i < count; ++i) {
      registers_[pointer_] = bytes[i];
      OnWrite(pointer_, bytes[i]);
      ++pointer_;
    }
  }
  std::uint8_t ReadNext() {
    const std::uint8_t value = OnRead(pointer_);
    ++pointer_;
    return value;
  }
  std::uint8_t reg(std::uint8_t address) const { return registers_[address]; }
  void set_reg(std::uint8_t address, std::uint8_t value) { registers_[address] = value; }

 protected:
  // After `value` was written to `address`.
  virtual void OnWrite(std::uint8_t, std::uint8_t) {}
  // The value a read of `address` gives (and whatever reading it does to the device).
  virtual std::uint8_t OnRead(std::uint8_t address) { return registers_[address]; }

 private:
  std::array<std::uint8_t, 256> registers_{};
  std::uint8_t pointer_ = 0;
};

inline unsigned long now_us = 0;
inline std::string received;  // host -> board, not yet read
inline std::string sent;      // board -> host
inline std::array<int, 70> digital{};
inline std::array<int, 70> analog{};
inline std::map<std::uint8_t, RegisterDevice*> i2c_devices;
inline unsigned long serial_baud = 0;

// Before each test: time 1 ms, nothing sent or received, every pin 0, no I2C device.
inline void Reset() {
  now_us = 1000;
  received.clear();
  sent.clear();
  digital.fill(0);
  analog.fill(0);
  i2c_devices.clear();
  serial_baud = 0;
}

}  // namespace fake_arduino

constexpr std::uint8_t A0 = 54;
constexpr std::uint8_t LOW = 0, HIGH = 1, INPUT = 0, OUTPUT = 1;
constexpr double PI = 3.14159265358979323846;
constexpr double DEG_TO_RAD = PI / 180.0;
constexpr double RAD_TO_DEG = 180.0 / PI;
inline std::uint8_t MCUSR = 0;
inline unsigned long millis() { return fake_arduino::now_us / 1000; }
inline unsigned long micros() { return fake_arduino::now_us; }
inline void delay(unsigned long ms) { fake_arduino::now_us += ms * 1000; }
inline void delayMicroseconds(unsigned int us) { fake_arduino::now_us += us; }
inline void pinMode(std::uint8_t, std::uint8_t) {}
inline void digitalWrite(std::uint8_t pin, std::uint8_t value) {
  fake_arduino::digital[pin] = value;
}
inline int digitalRead(std::uint8_t pin) { return fake_arduino::digital[pin]; }
inline int analogRead(std::uint8_t pin) { return fake_arduino::analog[pin]; }

struct FakeSerial {
  void begin(unsigned long baud) { fake_arduino::serial_baud = baud; }
  int available() const { return static_cast<int>(fake_arduino::received.size()); }
  int read() {
    if (fake_arduino::received.empty()) return -1;
    const char c = fake_arduino::received.front();
    fake_arduino::received.erase(0, 1);
    return static_cast<unsigned char>(c);
  }
  std::size_t write(char c) {
    fake_arduino::sent += c;
    return 1;
  }
  std::size_t write(std::uint8_t c) { return write(static_cast<char>(c)); }
  std::size_t write(const char* text) {
    fake_arduino::sent += text;
    return std::strlen(text);
  }
  std::size_t write(const std::uint8_t* bytes, std::size_t count) {
    fake_arduino::sent.append(reinterpret_cast<const char*>(bytes), count);
    return count;
  }
  std::size_t print(const char* text) { return write(text); }
  std::size_t print(char c) { return write(c); }
  std::size_t print(long value) { return write(std::to_string(value).c_str()); }
  std::size_t print(int value) { return print(static_cast<long>(value)); }
  std::size_t print(unsigned long value) { return write(std::to_string(value).c_str()); }
  std::size_t print(unsigned int value) { return print(static_cast<unsigned long>(value)); }
  // Arduino's Print::printFloat, in the AVR's single precision (its double is a float): "nan",
  // "inf", "ovf" beyond 32 bits, else rounded half up to `digits` decimals.
  std::size_t print(double number, int digits = 2) {
    if (isnan(number)) return write("nan");
    if (isinf(number)) return write("inf");
    if (number > 4294967040.0 || number < -4294967040.0) return write("ovf");
    std::size_t count = 0;
    float value = static_cast<float>(number);
    if (value < 0.0f) {
      count += write('-');
      value = -value;
    }
    float rounding = 0.5f;
    for (int i = 0; i < digits; ++i) rounding /= 10.0f;
    value += rounding;
    const auto whole = static_cast<unsigned long>(value);
    float remainder = value - static_cast<float>(whole);
    count += print(whole);
    if (digits > 0) count += write('.');
    while (digits-- > 0) {
      remainder *= 10.0f;
      const auto digit = static_cast<unsigned int>(remainder);
      count += print(digit);
      remainder -= static_cast<float>(digit);
    }
    return count;
  }
};
inline FakeSerial Serial;

// Each transfer takes its time on the bus (9 bits a byte, address included, at the clock set):
// a sketch that polls a sensor sees time pass while it polls, as on the board.
struct FakeWire {
  void begin() {}
  void setClock(unsigned long hz) { clock_hz_ = hz; }
  void beginTransmission(std::uint8_t address) {
    address_ = address;
    outgoing_.clear();
  }
  std::size_t write(std::uint8_t byte) {
    outgoing_.push_back(static_cast<char>(byte));
    return 1;
  }
  // 0 on success, 2 when no device answers at the address (as the AVR core's).
  std::uint8_t endTransmission(bool = true) {
    Spend(outgoing_.size() + 1);
    fake_arduino::RegisterDevice* device = Device(address_);
    if (device == nullptr) return 2;
    device->Write(reinterpret_cast<const std::uint8_t*>(outgoing_.data()), outgoing_.size());
    return 0;
  }
  std::uint8_t requestFrom(std::uint8_t address, std::uint8_t count) {
    incoming_.clear();
    Spend(count + 1u);
    fake_arduino::RegisterDevice* device = Device(address);
    if (device == nullptr) return 0;
    for (std::uint8_t i = 0; i < count; ++i)
      incoming_.push_back(static_cast<char>(device->ReadNext()));
    return count;
  }
  int available() const { return static_cast<int>(incoming_.size()); }
  int read() {
    if (incoming_.empty()) return -1;
    const auto byte = static_cast<std::uint8_t>(incoming_.front());
    incoming_.erase(0, 1);
    return byte;
  }

 private:
  static fake_arduino::RegisterDevice* Device(std::uint8_t address) {
    const auto found = fake_arduino::i2c_devices.find(address);
    return found == fake_arduino::i2c_devices.end() ? nullptr : found->second;
  }
  void Spend(std::size_t bytes) {
    nanoseconds_ += bytes * 9 * 1'000'000'000ull / clock_hz_;
    fake_arduino::now_us += nanoseconds_ / 1000;
    nanoseconds_ %= 1000;
  }
  unsigned long clock_hz_ = 100000;  // the AVR core's default
  unsigned long long nanoseconds_ = 0;
  std::uint8_t address_ = 0;
  std::string outgoing_;
  std::string incoming_;
};
inline FakeWire Wire;
