// File: plexus/log.h
//
// The one logging facility. Every line carries a level and the component's name, goes to stderr
// and to the log topic (plexus::msg::LogEntry on "plexus/log"). Logging is real-time safe: a call
// formats into a preallocated slot of a lock-free queue (no allocation, no lock, no system call)
// and the host's log thread writes it out. When the queue is full the line is dropped and counted;
// the count is reported with the next line that gets through.
//
// Example (in a component):
//   log().Warn("measurement %s is stale (%.1f ms old)", input_name, age_ms);
#pragma once

#include <cstdarg>
#include <cstdint>
#include <string>

namespace plexus {

enum class LogLevel : std::uint8_t { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

const char* LogLevelName(LogLevel level);

class Logger {
 public:
  explicit Logger(std::string source) : source_(std::move(source)) {}

  void Debug(const char* format, ...) const __attribute__((format(printf, 2, 3)));
  void Info(const char* format, ...) const __attribute__((format(printf, 2, 3)));
  void Warn(const char* format, ...) const __attribute__((format(printf, 2, 3)));
  void Error(const char* format, ...) const __attribute__((format(printf, 2, 3)));
  void Log(LogLevel level, const char* format, va_list args) const;

  const std::string& source() const { return source_; }
  void set_source(std::string source) { source_ = std::move(source); }

 private:
  std::string source_;
};

}  // namespace plexus
