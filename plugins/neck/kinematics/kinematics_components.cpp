#include "neck/kinematics/kinematics_components.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "plexus/result.h"
#include "std/common/checks.h"

namespace plexus::neck {

namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
constexpr TimeNs kRefusalLogIntervalNs = 1'000'000'000;

msg::Scalar ScalarOf(double value) {
  msg::Scalar sample;
  sample.value(value);
  return sample;
}

msg::Flag FlagOf(bool value) {
  msg::Flag sample;
  sample.value(value);
  return sample;
}

}  // namespace

NeckGeometryComponent::NeckGeometryComponent()
    : base_radius_(DeclareReal("base_radius",
                               {.default_value = 0.04,
                                .min = 0.001,
                                .max = 1.0,
                                .unit = "m",
                                .doc = "radius of the circle of the cables' base anchors A_i (not "
                                       "in the paper: chosen)"})),
      platform_radius_(DeclareReal("platform_radius",
                                   {.default_value = 0.04,
                                    .min = 0.001,
                                    .max = 1.0,
                                    .unit = "m",
                                    .doc = "radius of the circle of the cables' platform anchors "
                                           "B_i (not in the paper: chosen)"})),
      spine_length_(DeclareReal(
          "spine_length", {.default_value = 0.1,
                           .min = 0.01,
                           .max = 1.0,
                           .unit = "m",
                           .doc = "arc length of the spring spine's centre line (Table 1's L0)"})),
      rest_length_(DeclareReal("rest_length", {.default_value = 0.1,
                                               .min = 0.01,
                                               .max = 1.0,
                                               .unit = "m",
                                               .doc = "cable length at motor angle 0"})),
      winch_radius_(DeclareReal("winch_radius", {.default_value = 0.01,
                                                 .min = 1e-4,
                                                 .max = 0.1,
                                                 .unit = "m",
                                                 .doc = "radius the cable winds on"})),
      first_cable_angle_(DeclareReal(
          "first_cable_angle",
          {.default_value = 0.0,
           .min = -180.0,
           .max = 180.0,
           .unit = "deg",
           .doc = "angle of cable 1 from the base x axis (orientation 0); cables 2 and 3 follow "
                  "at +120 and +240 deg, counter-clockwise seen from above"})) {}

Status NeckGeometryComponent::CheckParameters() const { return Status::Ok(); }

SpineGeometry NeckGeometryComponent::geometry() const {
  return {.base_radius = base_radius_,
          .platform_radius = platform_radius_,
          .spine_length = spine_length_,
          .rest_length = rest_length_,
          .winch_radius = winch_radius_,
          .first_cable_angle = first_cable_angle_ * kRadiansPerDegree};
}

bool RefusalLog::Due(TimeNs now_ns) {
  if (last_ns_ && now_ns - *last_ns_ < kRefusalLogIntervalNs) {
    ++skipped_;
    return false;
  }
  last_ns_ = now_ns;
  reported_skipped_ = skipped_;
  skipped_ = 0;
  return true;
}

KinematicsComponent::KinematicsComponent()
    : max_inclination_(DeclareReal(
          "max_inclination",
          {.default_value = 40.0,
           .min = 1.0,
           .max = 80.0,
           .unit = "deg",
           .doc = "largest inclination of the workspace; beyond it a target is refused"})),
      min_cable_length_(DeclareReal(
          "min_cable_length",
          {.default_value = 0.065,
           .min = 0.0,
           .unit = "m",
           .doc = "shortest cable the winches may wind to (the default: +200 deg of travel)"})),
      max_cable_length_(DeclareReal(
          "max_cable_length",
          {.default_value = 0.135,
           .min = 0.0,
           .unit = "m",
           .doc = "longest cable the winches may pay out (the default: -200 deg of travel)"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status KinematicsComponent::CheckParameters() const {
  PLEXUS_RETURN_IF_ERROR(NeckGeometryComponent::CheckParameters());
  PLEXUS_RETURN_IF_ERROR(std_blocks::RequireLess("min_cable_length", min_cable_length_,
                                                 "max_cable_length", max_cable_length_));
  // The straight neck must be inside, or nothing is.
  const CableTriple straight = CableLengths(geometry(), {});
  if (straight[0] < min_cable_length_ || straight[0] > max_cable_length_) {
    return Status::InvalidArgument("min_cable_length (" + FormatParameterValue(min_cable_length_) +
                                   ") and max_cable_length (" +
                                   FormatParameterValue(max_cable_length_) +
                                   ") must include the straight neck's cable length (" +
                                   FormatParameterValue(straight[0]) + " m)");
  }
  return Status::Ok();
}

bool KinematicsComponent::Refuse(Bend bend, const CableTriple& lengths, char* reason,
                                 std::size_t size) const {
  const double inclination = bend.inclination() / kRadiansPerDegree;
  const double orientation = bend.orientation() / kRadiansPerDegree;
  // The cables first: for motor angles they are what is measured, the inclination derived.
  for (int i = 0; i < 3; ++i) {
    if (lengths[i] < min_cable_length_ || lengths[i] > max_cable_length_) {
      const bool short_side = lengths[i] < min_cable_length_;
      std::snprintf(reason, size,
                    "cable %d length %.5f m (inclination %.3f deg, orientation %.3f deg) is %s "
                    "%s %g m",
                    i + 1, lengths[i], inclination, orientation, short_side ? "below" : "above",
                    short_side ? "min_cable_length" : "max_cable_length",
                    short_side ? min_cable_length_ : max_cable_length_);
      return true;
    }
  }
  if (inclination > max_inclination_) {
    std::snprintf(reason, size,
                  "inclination %.3f deg (orientation %.3f deg) is beyond max_inclination %g deg",
                  inclination, orientation, max_inclination_);
    return true;
  }
  return false;
}

InverseKinematics::InverseKinematics()
    : inclination_(DeclareInput<msg::Scalar>(
          "inclination", {.doc = "target inclination alpha, deg, in [0, max_inclination]"})),
      orientation_(DeclareInput<msg::Scalar>(
          "orientation",
          {.doc = "target orientation beta, deg, counter-clockwise from cable 1 seen from above"})),
      motor1_(DeclareOutput<msg::Scalar>("motor1", {.doc = "motor 1 output-shaft target, deg"})),
      motor2_(DeclareOutput<msg::Scalar>("motor2", {.doc = "motor 2 output-shaft target, deg"})),
      motor3_(DeclareOutput<msg::Scalar>("motor3", {.doc = "motor 3 output-shaft target, deg"})),
      in_workspace_(DeclareOutput<msg::Flag>(
          "in_workspace",
          {.doc = "false while the target is refused and the last valid targets are held"})) {}

Status InverseKinematics::Activate() {
  held_ = MotorAnglesOf(geometry(), CableLengths(geometry(), {}));
  refusals_.Clear();
  return Status::Ok();
}

StepResult InverseKinematics::Step(const StepContext& context) {
  bool valid = true;
  if (inclination_.HasValue() && orientation_.HasValue()) {
    const double inclination = inclination_.Latest().value();
    const double orientation = orientation_.Latest().value();
    char reason[200];
    const Bend bend =
        Bend::FromAngles(inclination * kRadiansPerDegree, orientation * kRadiansPerDegree);
    const CableTriple lengths = CableLengths(geometry(), bend);
    if (!std::isfinite(inclination) || !std::isfinite(orientation)) {
      std::snprintf(reason, sizeof reason,
                    "target inclination %g deg, orientation %g deg is not finite", inclination,
                    orientation);
      valid = false;
    } else if (inclination < 0.0) {
      std::snprintf(reason, sizeof reason,
                    "inclination %g deg is negative (the range is 0 to max_inclination %g deg; "
                    "turn the orientation by 180 deg instead)",
                    inclination, max_inclination_);
      valid = false;
    } else {
      valid = !Refuse(bend, lengths, reason, sizeof reason);
    }
    if (valid) {
      held_ = MotorAnglesOf(geometry(), lengths);
      refusals_.Clear();
    } else if (refusals_.Due(context.now_ns)) {
      log().Warn(
          "%s; holding the last valid motor targets (%llu more refused steps since the last "
          "line)",
          reason, static_cast<unsigned long long>(refusals_.skipped()));
    }
  }
  motor1_.Write(ScalarOf(held_[0]));
  motor2_.Write(ScalarOf(held_[1]));
  motor3_.Write(ScalarOf(held_[2]));
  in_workspace_.Write(FlagOf(valid));
  return StepResult::kOk;
}

ForwardKinematics::ForwardKinematics()
    : motor1_(DeclareInput<msg::Scalar>("motor1", {.doc = "motor 1 output-shaft angle, deg"})),
      motor2_(DeclareInput<msg::Scalar>("motor2", {.doc = "motor 2 output-shaft angle, deg"})),
      motor3_(DeclareInput<msg::Scalar>("motor3", {.doc = "motor 3 output-shaft angle, deg"})),
      inclination_(DeclareOutput<msg::Scalar>(
          "inclination", {.doc = "inclination alpha the cable lengths give, deg"})),
      orientation_(DeclareOutput<msg::Scalar>(
          "orientation",
          {.doc = "orientation beta, deg in [0, 360), counter-clockwise from cable 1; 0 at zero "
                  "inclination"})),
      in_workspace_(DeclareOutput<msg::Flag>(
          "in_workspace",
          {.doc = "false while the angles are refused and the last valid pose is held"})) {}

Status ForwardKinematics::Activate() {
  held_ = {};
  refusals_.Clear();
  return Status::Ok();
}

StepResult ForwardKinematics::Step(const StepContext& context) {
  bool valid = true;
  if (motor1_.HasValue() && motor2_.HasValue() && motor3_.HasValue()) {
    const CableTriple angles = {motor1_.Latest().value(), motor2_.Latest().value(),
                                motor3_.Latest().value()};
    char reason[200];
    if (!std::isfinite(angles[0]) || !std::isfinite(angles[1]) || !std::isfinite(angles[2])) {
      std::snprintf(reason, sizeof reason, "motor angles %g, %g, %g deg are not all finite",
                    angles[0], angles[1], angles[2]);
      valid = false;
    } else {
      const CableTriple lengths = CableLengthsOf(geometry(), angles);
      const ForwardSolution solution = SolveForward(geometry(), lengths);
      valid = !Refuse(solution.bend, lengths, reason, sizeof reason);
      if (valid) held_ = solution.bend;
    }
    if (valid) {
      refusals_.Clear();
    } else if (refusals_.Due(context.now_ns)) {
      log().Warn("%s; holding the last valid pose (%llu more refused steps since the last line)",
                 reason, static_cast<unsigned long long>(refusals_.skipped()));
    }
  }
  inclination_.Write(ScalarOf(held_.inclination() / kRadiansPerDegree));
  orientation_.Write(ScalarOf(held_.orientation() / kRadiansPerDegree));
  in_workspace_.Write(FlagOf(valid));
  return StepResult::kOk;
}

}  // namespace plexus::neck
