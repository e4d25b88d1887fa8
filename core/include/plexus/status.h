// File: plexus/status.h
//
// The result type of every non-real-time call in the component API (configure, activate, ...). A
// Status is either OK or carries one sentence that says what went wrong; the host prefixes it with
// the component's name, so components never repeat their own name in the message.
//
// Example:
//   plexus::Status Configure(const plexus::ConfigureContext&) override {
//     if (*max_ <= *min_) return plexus::Status::Error("max must exceed min");
//     return plexus::Status::Ok();
//   }
#pragma once

#include <string>
#include <utility>

namespace plexus {

class [[nodiscard]] Status {
 public:
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !failed_; }
  const std::string& message() const { return message_; }

 private:
  Status() = default;
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}

  bool failed_ = false;
  std::string message_;
};

// What Step() reports. kError moves the component to the Fault state: the host stops stepping it,
// writes the safe value of each output that declares one, and reports the fault on the diagnostics
// topic. A real-time step cannot build an error string, so it logs the reason (plexus/log.h) first.
// kFinished says the component's work is done and the run should end (a tuner that found its
// gains, a player at the end of its file): the host completes the current tick, then ends the run
// as if its duration had elapsed (deactivating and cleaning up every component as usual).
enum class StepResult { kOk, kError, kFinished };

}  // namespace plexus
