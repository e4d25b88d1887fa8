#include "hand/joint_angles/joint_angles.h"

#include <limits>
#include <optional>
#include <string>

#include "orientation/estimator_component/message_conversion.h"
#include "orientation/estimator_component/stamp_window.h"

namespace plexus::hand {

namespace {

std::optional<Eigen::Quaterniond> Mounting(const std::vector<double>& wxyz) {
  return orientation::UnitOrNothing(Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]));
}

}  // namespace

JointAngles::JointAngles()
    : zero_angles_rad_(DeclareRealArray(
          "zero_angles_rad",
          {.default_value = std::vector<double>(kDofCount, 0.0),
           .min_size = kDofCount,
           .max_size = kDofCount,
           .unit = "rad",
           .doc = "each DOF's angle (layout order) in the hand's zero pose, subtracted; for the "
                  "simulated hand 1.0471975511965976 (60 deg) on thumb_swivel, 0 elsewhere"})),
      max_stamp_skew_s_(DeclareReal("max_stamp_skew_s", orientation::stamp_window::MaxStampSkew())),
      frame_span_s_(DeclareReal("frame_span_s", orientation::stamp_window::FrameSpan())),
      joint_angles_(DeclareOutput<msg::HandJointAngles>(
          "joint_angles",
          {.doc = "the twelve joint angles, rad, layout order, NaN for thumb_upper; stamped with "
                  "the palm estimate's stamp"})) {
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    const std::string name(kSensorNames[id]);
    mountings_[id] = &DeclareRealArray(
        "mounting_" + name,
        {.default_value = std::vector<double>{1.0, 0.0, 0.0, 0.0},
         .min_size = 4,
         .max_size = 4,
         .doc = "unit quaternion w, x, y, z from the " + name +
                " segment's frame to its board's (q_sensor_segment); identity when their axes "
                "agree"});
    estimates_[id] = &DeclareInput<msg::OrientationEstimate>(
        "estimate_" + name, {.doc = "the " + name +
                                    " sensor's orientation, sensor to earth; "
                                    "the eleven newest of one stamp give the angles"});
  }
  // The palm's estimate comes from one of the five finger filters; in one graph the
  // data-dependency order runs this component after all of them in the tick, and over DDS
  // estimates that come after the palm's are paired at its next one (or are missing from it).
  SetInputTrigger(*estimates_[0]);
}

Status JointAngles::CheckParameters() const {
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    if (!Mounting(*mountings_[id])) {
      return Status::InvalidArgument("mounting_" + std::string(kSensorNames[id]) +
                                     ": not a unit quaternion (w, x, y, z)");
    }
  }
  return orientation::stamp_window::Check(max_stamp_skew_s_, frame_span_s_);
}

Status JointAngles::Configure(const ConfigureContext&) {
  PLEXUS_RETURN_IF_ERROR(CheckParameters());
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    calibration_.sensor_to_segment[id] = *Mounting(*mountings_[id]);
  }
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    calibration_.zero_angle_rad[dof] = zero_angles_rad_[dof];
  }
  orientation::stamp_window::Apply(max_stamp_skew_s_, frame_span_s_, matcher_);
  return Status::Ok();
}

Status JointAngles::Activate() {
  matcher_.Clear();
  invalid_estimates_ = 0;
  return Status::Ok();
}

StepResult JointAngles::Step(const StepContext&) {
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    estimates_[id]->ForEachNew(
        [this, id](const msg::OrientationEstimate& estimate) { matcher_.Push(id, estimate); });
  }
  while (matcher_.Pop(matched_, present_)) Process(matched_, present_);
  return StepResult::kOk;
}

void JointAngles::Process(const std::array<msg::OrientationEstimate, kSensorCount>& estimates,
                          const std::array<bool, kSensorCount>& present) {
  std::array<Eigen::Quaterniond, kSensorCount> q_earth_sensor;
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    if (!present[id]) {
      // NaN makes every angle of the sensor's DOF NaN, and no other.
      q_earth_sensor[id].coeffs().setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const std::optional<Eigen::Quaterniond> q =
        orientation::UnitOrNothing(orientation::FromMessage(estimates[id].orientation()));
    if (!q) {
      if (invalid_estimates_++ == 0) {
        log().Warn("estimate_%.*s: not a unit quaternion, no angles (later ones are counted)",
                   static_cast<int>(kSensorNames[id].size()), kSensorNames[id].data());
      }
      return;
    }
    q_earth_sensor[id] = *q;
  }
  const std::array<double, kDofCount> angles = JointAnglesFrom(q_earth_sensor, calibration_);
  msg::HandJointAngles message;
  message.header().stamp_ns(estimates[0].header().stamp_ns());
  for (std::size_t dof = 0; dof < kDofCount; ++dof) message.rad()[dof] = angles[dof];
  joint_angles_.Write(message);
}

}  // namespace plexus::hand
