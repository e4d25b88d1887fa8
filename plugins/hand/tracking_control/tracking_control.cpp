#include "hand/tracking_control/tracking_control.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "hand/tracking_control/feedforward_curve.h"
#include "std/common/checks.h"
#include "std/pid/controller_parameters.h"

namespace plexus::hand {

namespace {

using std_blocks::PidLaw;

RealArrayParameter PerDof(double value, const char* unit, const char* doc) {
  return {.default_value = std::vector<double>(kDofCount, value),
          .min = 0.0,
          .min_size = kDofCount,
          .max_size = kDofCount,
          .unit = unit,
          .doc = doc};
}

}  // namespace

TrackingControl::TrackingControl()
    : kp_(DeclareRealArray("kp", PerDof(1e4, "Pa/rad",
                                        "proportional gain per DOF, layout order "
                                        "(thumb_upper's unused: feedforward alone)"))),
      ki_(DeclareRealArray("ki", PerDof(1e5, "Pa/(rad s)", "integral gain per DOF"))),
      kd_(DeclareRealArray("kd", PerDof(1e3, "Pa s/rad", "derivative gain per DOF"))),
      pressure_min_(
          DeclareReal("pressure_min",
                      {.default_value = 0.0, .unit = "Pa", .doc = "lowest setpoint p_min, gauge"})),
      pressure_max_(DeclareReal(
          "pressure_max",
          {.default_value = 2e5, .unit = "Pa", .doc = "highest setpoint p_max, gauge"})),
      derivative_filter_time_constant_(
          DeclareReal("derivative_filter_time_constant",
                      {.default_value = 0.01,
                       .min = 0.0,
                       .unit = "s",
                       .doc = "time constant of the derivative's low-pass filter; 0: unfiltered"})),
      anti_windup_(
          DeclareEnum<PidLaw::AntiWindup>("anti_windup", std_blocks::controller::AntiWindup())),
      back_calculation_gain_(
          DeclareReal("back_calculation_gain", std_blocks::controller::BackCalculationGain())),
      max_unmeasured_s_(DeclareReal(
          "max_unmeasured_s",
          {.default_value = 0.1,
           .min = 0.0,
           .unit = "s",
           .doc = "longest a DOF's estimate may be NaN (not measured: hand/JointAngles had no "
                  "estimate of its sensors for an instant) while the DOF holds its last setpoint "
                  "and its law; longer, or an infinite estimate, is a broken upstream: a fault"})),
      reference_(DeclareInput<msg::HandJointAngles>(
          "reference", {.doc = "reference angles th_ref, rad", .required = false})),
      estimate_(DeclareInput<msg::HandJointAngles>(
          "estimate", {.doc = "estimated joint angles th_hat, rad (thumb_upper's ignored)"})),
      safe_(DeclareInput<msg::Flag>(
          "safe", {.doc = "true: every channel vented at pressure_min and its law reset, held "
                          "while true (an interlock's tripped flag)",
                   .required = false})),
      setpoints_(DeclareOutput<msg::ChamberPressures>(
          "setpoints",
          {.doc = "chamber pressure setpoints, Pa gauge", .safe_value = msg::ChamberPressures{}})) {
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const std::string name(kDofs[dof].name);
    feedforward_angles_[dof] = &DeclareRealArray(
        "feedforward_angles_" + name,
        {.default_value = std::vector<double>{},
         .unit = "rad",
         .doc = "angles of this DOF's feedforward table, increasing; empty: no feedforward"});
    feedforward_pressures_[dof] = &DeclareRealArray(
        "feedforward_pressures_" + name,
        {.default_value = std::vector<double>{},
         .unit = "Pa",
         .doc = "the pressure holding each angle on a quasi-static sweep, not decreasing"});
    dof_references_[dof] = &DeclareInput<msg::Scalar>(
        "reference_" + name,
        {.doc = "this DOF's reference, rad, overriding `reference` once it has a sample",
         .required = false});
  }
  SetPeriodicTrigger(kDefaultRateHz);
}

Status TrackingControl::ReadChannels(std::array<Channel, kDofCount>& channels,
                                     PidLaw::Options& options) const {
  if (Status s = std_blocks::controller::CheckSaturation(pressure_min_, pressure_max_, anti_windup_,
                                                         back_calculation_gain_, "pressure_min",
                                                         "pressure_max");
      !s.ok()) {
    return s;
  }
  options = {.limits = {.min = pressure_min_, .max = pressure_max_},
             .derivative_on = PidLaw::DerivativeOn::kMeasurement,
             .derivative_filter_time_constant = derivative_filter_time_constant_,
             .anti_windup = anti_windup_,
             .back_calculation_gain = back_calculation_gain_};
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const std::string_view name = kDofs[dof].name;
    Channel& channel = channels[dof];
    channel.gains = {.kp = kp_[dof], .ki = ki_[dof], .kd = kd_[dof]};
    channel.feedforward.reset();
    if (feedforward_angles_[dof]->empty() && feedforward_pressures_[dof]->empty()) {
      if (FeedforwardOnly(dof)) {
        return Status::InvalidArgument(
            "feedforward_angles_" + std::string(name) +
            " is empty: this DOF carries no sensor and runs on feedforward alone, so it needs "
            "its angle-pressure table (plexus_hand_fit writes one)");
      }
      continue;
    }
    Result<std_blocks::PiecewiseLinear> feedforward =
        MakeFeedforward(name, *feedforward_angles_[dof], *feedforward_pressures_[dof]);
    if (!feedforward.ok()) return Status(feedforward.code(), feedforward.message());
    channel.feedforward = std::move(feedforward).value();
  }
  return Status::Ok();
}

Status TrackingControl::CheckParameters() const {
  std::array<Channel, kDofCount> channels;
  PidLaw::Options options;
  return ReadChannels(channels, options);
}

Status TrackingControl::Configure(const ConfigureContext&) {
  PidLaw::Options options;
  if (Status s = ReadChannels(channels_, options); !s.ok()) return s;
  for (PidLaw& law : laws_) law = PidLaw(options);
  return Status::Ok();
}

Status TrackingControl::Activate() {
  for (PidLaw& law : laws_) law.Reset();
  held_.fill(pressure_min_);
  unmeasured_since_ns_.fill(kMeasured);
  unmeasured_steps_.fill(0);
  return Status::Ok();
}

StepResult TrackingControl::Step(const StepContext& context) {
  if (!std_blocks::CheckTimeAdvanced(log(), context)) return StepResult::kError;
  const double dt = NsToSeconds(context.dt_ns);
  msg::ChamberPressures out;
  if (safe_.HasValue() && safe_.Latest().value()) {
    // Reset, so that a cleared trip starts each channel afresh rather than on an integral that
    // wound up against a hand that was not following.
    for (PidLaw& law : laws_) law.Reset();
    for (double& u : out.gauge_pa()) u = pressure_min_;
    held_.fill(pressure_min_);
    unmeasured_since_ns_.fill(kMeasured);
    setpoints_.Write(out);
    return StepResult::kOk;
  }
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const char* name = kDofs[dof].name.data();
    double& u = out.gauge_pa()[dof];
    std::optional<double> reference;
    if (dof_references_[dof]->HasValue()) {
      reference = dof_references_[dof]->Latest().value();
    } else if (reference_.HasValue()) {
      reference = reference_.Latest().rad()[dof];
    }
    if (!reference) {
      u = pressure_min_;  // nothing to track: vented
      continue;
    }
    if (!std::isfinite(*reference)) {
      log().Error("reference of %s is %g rad, not a finite number", name, *reference);
      return StepResult::kError;
    }
    const Channel& channel = channels_[dof];
    const double feedforward = channel.feedforward ? (*channel.feedforward)(*reference) : 0.0;
    if (FeedforwardOnly(dof) || !estimate_.HasValue()) {
      // No feedback without a measurement: the feedforward alone, as the paper drives the
      // upper thumb phalanx.
      u = std::clamp(feedforward, pressure_min_, pressure_max_);
      continue;
    }
    const double estimate = estimate_.Latest().rad()[dof];
    if (std::isnan(estimate)) {
      // Not measured at this instant: as ros2_controllers' PidController, which leaves a DOF
      // without a finite state uncomputed and its command as it was, the setpoint and the law
      // are held, for up to max_unmeasured_s.
      TimeNs& since = unmeasured_since_ns_[dof];
      if (since == kMeasured) since = context.now_ns;
      ++unmeasured_steps_[dof];
      if (context.now_ns - since > SecondsToNs(max_unmeasured_s_)) {
        log().Error(
            "estimate of %s has been NaN (not measured) for %g s, more than "
            "max_unmeasured_s %g s",
            name, NsToSeconds(context.now_ns - since), max_unmeasured_s_);
        return StepResult::kError;
      }
      u = held_[dof];
      continue;
    }
    if (!std::isfinite(estimate)) {
      log().Error("estimate of %s is %g rad, not a finite number", name, estimate);
      return StepResult::kError;
    }
    unmeasured_since_ns_[dof] = kMeasured;
    u = laws_[dof].Step(*reference, estimate, dt, channel.gains, feedforward);
  }
  held_ = out.gauge_pa();
  setpoints_.Write(out);
  return StepResult::kOk;
}

}  // namespace plexus::hand
