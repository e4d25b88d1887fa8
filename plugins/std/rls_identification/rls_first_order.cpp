#include "std/rls_identification/rls_first_order.h"

#include <cmath>
#include <limits>

#include "std/common/checks.h"

namespace plexus::std_blocks {

RlsFirstOrder::RlsFirstOrder()
    : forgetting_factor_(DeclareReal(
          "forgetting_factor",
          {.default_value = 0.99,
           .min = 0.5,
           .max = 1.0,
           .doc = "weight of each older sample, lambda; 1: no forgetting, 0.99 at 40 Hz "
                  "remembers about 100 samples (2.5 s)"})),
      initial_covariance_(DeclareReal(
          "initial_covariance",
          {.default_value = 1000.0,
           .min = 1e-12,
           .doc = "P at activation, times the identity: large trusts the first samples"})),
      max_covariance_trace_(DeclareReal(
          "max_covariance_trace",
          {.default_value = 1.0e4,
           .min = 1e-12,
           .doc = "forgetting is suspended while trace(P) would exceed it (no wind-up without "
                  "excitation)"})),
      initial_gain_(
          DeclareReal("initial_gain", {.default_value = 1.0, .doc = "k before the first sample"})),
      initial_time_constant_(DeclareReal(
          "initial_time_constant",
          {.default_value = 1.0, .min = 1e-9, .unit = "s", .doc = "tau before the first sample"})),
      u_(DeclareInput<msg::Scalar>("u", {.doc = "plant input (the command)"})),
      y_(DeclareInput<msg::Scalar>("y", {.doc = "plant output (the measurement)"})),
      gain_(DeclareOutput<msg::Scalar>(
          "gain", {.doc = "estimated k = b / (1 - a); NaN while a is outside (0, 1)"})),
      time_constant_(DeclareOutput<msg::Scalar>(
          "time_constant",
          {.doc = "estimated tau = -Ts / ln a, s; NaN while a is outside (0, 1)"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status RlsFirstOrder::Configure(const ConfigureContext&) {
  rls_ =
      RecursiveLeastSquares({.forgetting = forgetting_factor_, .max_trace = max_covariance_trace_});
  return Status::Ok();
}

Status RlsFirstOrder::Activate() {
  has_previous_ = false;
  return Status::Ok();
}

StepResult RlsFirstOrder::Step(const StepContext& context) {
  if (!u_.HasValue() || !y_.HasValue()) return StepResult::kOk;  // nothing to identify yet
  const double u = u_.Latest().value();
  const double y = y_.Latest().value();
  if (!std::isfinite(u) || !std::isfinite(y)) {
    log().Error("input is not finite: u %g, y %g", u, y);
    return StepResult::kError;
  }
  const double period = NsToSeconds(context.period_ns);
  if (!has_previous_) {
    // The initial guess in the discrete model's terms, at the period the graph runs at.
    const double a = std::exp(-period / initial_time_constant_);
    rls_.Reset({a, initial_gain_ * (1.0 - a)}, initial_covariance_);
  } else {
    if (!CheckTimeAdvanced(log(), context)) return StepResult::kError;
    rls_.Update({previous_y_, previous_u_}, y);
  }
  previous_u_ = u;
  previous_y_ = y;
  has_previous_ = true;
  const double a = rls_.theta()[0];
  const double b = rls_.theta()[1];
  // Only 0 < a < 1 is a first-order lag: a >= 1 an integrator or an unstable pole, a <= 0 no
  // continuous-time pole at all (a sampled lag has a = exp(-Ts / tau) in (0, 1)).
  const bool valid = a > 0.0 && a < 1.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  msg::Scalar sample;
  sample.value(valid ? b / (1.0 - a) : nan);
  gain_.Write(sample);
  sample.value(valid ? -period / std::log(a) : nan);
  time_constant_.Write(sample);
  return StepResult::kOk;
}

}  // namespace plexus::std_blocks
