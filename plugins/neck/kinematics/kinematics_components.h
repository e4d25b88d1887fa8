// File: neck/kinematics/kinematics_components.h
//
// The neck's kinematics as components (README.md):
//   neck/InverseKinematics: inclination, orientation (deg) -> motor1..3 target angles (deg);
//   neck/ForwardKinematics: motor1..3 angles (deg) -> inclination, orientation (deg).
// Both refuse what lies outside the workspace (max_inclination, the cable length limits): they
// hold their last valid output, say so on `in_workspace`, and log the value and the limit, once
// when the refusal starts and then at most once a second while it lasts.
//
// NeckGeometryComponent declares the geometry parameters every neck component shares, so the
// kinematics and the simulated neck read one set of names, defaults and ranges.
//
// Example (graph):
//   <component name="ik" type="neck/InverseKinematics" rate="100">
//     <input port="inclination" topic="neck/inclination_target"/>
//     <input port="orientation" topic="neck/orientation_target"/>
//     <output port="motor1" topic="drive1/target_deg"/>
//     ...
//   </component>
#pragma once

#include <optional>

#include "neck/kinematics/spine_kinematics.h"
#include "plexus/component.h"
#include "plexus/msg/signals.h"

namespace plexus::neck {

class NeckGeometryComponent : public Component {
 public:
  Status CheckParameters() const override;

 protected:
  NeckGeometryComponent();
  SpineGeometry geometry() const;

 private:
  const double& base_radius_;
  const double& platform_radius_;
  const double& spine_length_;
  const double& rest_length_;
  const double& winch_radius_;
  const double& first_cable_angle_;
};

// Rate-limits a refusal's log lines: the first refused step after a valid one, then one a second.
class RefusalLog {
 public:
  // Whether a refusal at `now_ns` gets a line; counts the ones that do not.
  bool Due(TimeNs now_ns);
  // The refused steps since the previous line (read after Due() returned true).
  std::uint64_t skipped() const { return reported_skipped_; }
  // A valid step: the next refusal is logged at once.
  void Clear() { last_ns_.reset(); }

 private:
  std::optional<TimeNs> last_ns_;
  std::uint64_t skipped_ = 0;
  std::uint64_t reported_skipped_ = 0;
};

// The workspace limits both kinematics components check.
class KinematicsComponent : public NeckGeometryComponent {
 public:
  static constexpr double kDefaultRateHz = 100.0;
  Status CheckParameters() const override;

 protected:
  KinematicsComponent();
  // Why `bend` with `lengths` is outside the workspace, written into `reason` (empty: inside).
  bool Refuse(Bend bend, const CableTriple& lengths, char* reason, std::size_t size) const;

  const double& max_inclination_;
  const double& min_cable_length_;
  const double& max_cable_length_;
  RefusalLog refusals_;
};

class InverseKinematics final : public KinematicsComponent {
 public:
  InverseKinematics();
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  Input<msg::Scalar>& inclination_;
  Input<msg::Scalar>& orientation_;
  Output<msg::Scalar>& motor1_;
  Output<msg::Scalar>& motor2_;
  Output<msg::Scalar>& motor3_;
  Output<msg::Flag>& in_workspace_;
  CableTriple held_{};
};

class ForwardKinematics final : public KinematicsComponent {
 public:
  ForwardKinematics();
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  Input<msg::Scalar>& motor1_;
  Input<msg::Scalar>& motor2_;
  Input<msg::Scalar>& motor3_;
  Output<msg::Scalar>& inclination_;
  Output<msg::Scalar>& orientation_;
  Output<msg::Flag>& in_workspace_;
  Bend held_;
};

}  // namespace plexus::neck
