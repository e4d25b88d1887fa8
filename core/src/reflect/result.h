// A value or the plexus::Status saying why there is none: what the reflection functions return,
// since their failures (a malformed payload, an unknown field) are expected and must be reported.
//
// Example:
//   reflect::Result<reflect::Value> sample = reflect::DecodeSample(*type, payload);
//   if (!sample.ok()) return sample.status();
//   Use(*sample);
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

#include "plexus/status.h"

namespace plexus::reflect {

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  // `error` must not be OK.
  Result(Status error) : error_(std::move(error)) { assert(!error_.ok()); }  // NOLINT

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return error_; }
  const std::string& message() const { return error_.message(); }

  // Only when ok().
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return *std::move(value_); }
  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }

 private:
  std::optional<T> value_;
  Status error_ = Status::Ok();
};

}  // namespace plexus::reflect
