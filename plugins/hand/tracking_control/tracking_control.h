// File: hand/tracking_control/tracking_control.h
//
// hand/TrackingControl: the hand paper's decentralised 2-DOF tracking control, one independent
// channel per DOF of the layout: u = clamp(p_ff(th_ref) + PID(th_ref - th_hat), p_min, p_max),
// the PID std/Pid's law (std/pid/pid_law.h) with its anti-windup, p_ff the DOF's fitted
// angle-pressure table (feedforward_curve.h). The upper thumb phalanx, which carries no sensor,
// runs on feedforward alone. While `safe` is true (an interlock's tripped flag) every channel
// is vented at p_min and its law reset. README.md gives the equations and every choice.
//
// Example (graph; configs/hand/tracking_controller.xml is the fitted one):
//   <component name="controller" type="hand/TrackingControl" rate="100">
//     <param name="feedforward_angles_thumb_upper" value="0.1, 0.9, 1.4"/>
//     <param name="feedforward_pressures_thumb_upper" value="0, 5e4, 1e5"/>
//     <input port="reference" topic="hand/reference"/>
//     <input port="estimate" topic="hand/joint_angles"/>
//     <output port="setpoints" topic="hand/setpoints"/>
//   </component>
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "hand/layout/hand_layout.h"
#include "plexus/component.h"
#include "plexus/msg/hand.h"
#include "plexus/msg/signals.h"
#include "std/common/piecewise_linear.h"
#include "std/pid/pid_law.h"

namespace plexus::hand {

class TrackingControl final : public Component {
 public:
  static constexpr double kDefaultRateHz = 100.0;  // the IMUs' rate (BNO055 NDOF)
  // A DOF without a sensor on the segment it moves (the layout's thumb_upper) cannot be measured:
  // feedforward alone.
  static constexpr bool FeedforwardOnly(std::size_t dof) {
    return !kDofs[dof].child_sensor.has_value();
  }

  TrackingControl();

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

  // Since activation: the steps in which `dof`'s estimate was NaN and its setpoint held.
  std::uint64_t unmeasured_steps(std::size_t dof) const { return unmeasured_steps_[dof]; }

 private:
  struct Channel {
    std::optional<std_blocks::PiecewiseLinear> feedforward;  // none: p_ff = 0
    std_blocks::PidLaw::Gains gains;
  };
  // The one reading of the parameters, for CheckParameters() and Configure().
  Status ReadChannels(std::array<Channel, kDofCount>& channels,
                      std_blocks::PidLaw::Options& options) const;

  const std::vector<double>& kp_;
  const std::vector<double>& ki_;
  const std::vector<double>& kd_;
  const double& pressure_min_;
  const double& pressure_max_;
  const double& derivative_filter_time_constant_;
  const std_blocks::PidLaw::AntiWindup& anti_windup_;
  const double& back_calculation_gain_;
  const double& max_unmeasured_s_;
  std::array<const std::vector<double>*, kDofCount> feedforward_angles_{};
  std::array<const std::vector<double>*, kDofCount> feedforward_pressures_{};
  Input<msg::HandJointAngles>& reference_;
  std::array<Input<msg::Scalar>*, kDofCount> dof_references_{};
  Input<msg::HandJointAngles>& estimate_;
  Input<msg::Flag>& safe_;
  Output<msg::ChamberPressures>& setpoints_;

  std::array<Channel, kDofCount> channels_;
  std::array<std_blocks::PidLaw, kDofCount> laws_;
  // Each DOF's last setpoint, and since when its estimate has been NaN (kMeasured: it is not).
  static constexpr TimeNs kMeasured = -1;
  std::array<double, kDofCount> held_{};
  std::array<TimeNs, kDofCount> unmeasured_since_ns_{};
  std::array<std::uint64_t, kDofCount> unmeasured_steps_{};
};

}  // namespace plexus::hand
