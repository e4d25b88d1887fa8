// File: hand/simulated_hand/simulated_hand.h
//
// hand/SimulatedHand: the pneumatic hand for running its stacks without the hand. Twelve chamber
// pressure setpoints go in (ChamberPressures, or one Scalar per DOF for open-loop runs); the
// measured pressures, an ImuSample per sensor (`imu_<sensor>`: ideal motion from the kinematic
// chain plus white noise and a constant bias), each sensor's true orientation (`truth_<sensor>`)
// and the twelve true joint angles come out. HandModel (hand_model.h) is the physics; README.md
// has the model, every parameter's default and why.
//
// Example (graph):
//   <component name="hand" type="hand/SimulatedHand" rate="1000">
//     <param name="placement" value="palm_down"/>
//     <input port="setpoints" topic="hand/setpoints"/>
//     <output port="imu_index_lower" topic="hand/imu/index_lower"/>
//     <output port="joint_angles" topic="hand/true_joint_angles"/>
//   </component>
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hand/simulated_hand/hand_model.h"
#include "plexus/component.h"
#include "plexus/msg/hand.h"
#include "plexus/msg/orientation.h"
#include "plexus/msg/signals.h"
#include "std/common/random.h"

namespace plexus::hand {

class SimulatedHand final : public Component {
 public:
  static constexpr double kDefaultRateHz = 1000.0;
  static constexpr int kNone = -1;  // no sensor or DOF chosen
  static constexpr int kAll = -2;   // every sensor (a silent hub)

  SimulatedHand();

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  void WriteSensors(TimeNs now_ns, double elapsed_s, bool imu_due);

  const Placement& placement_;
  const std::vector<double>& stiffness_;
  const std::vector<double>& stiffening_;
  const std::vector<double>& gain_;
  const double& damping_ratio_;
  const double& hysteresis_torque_;
  const double& segment_mass_;
  const double& pressure_time_constant_;
  const double& pressure_rate_limit_;
  const double& max_pressure_;
  const double& pressure_noise_;
  const double& imu_rate_;
  const double& gyro_noise_;
  const double& accel_noise_;
  const double& magnetometer_noise_;
  const double& gyro_bias_;
  const double& accel_bias_;
  const double& field_strength_;
  const double& dip_;
  const int& disturbance_sensor_;
  const std::vector<double>& disturbance_field_;
  const double& disturbance_start_;
  const double& disturbance_duration_;
  const int& silent_sensor_;
  const double& silent_start_;
  const double& silent_duration_;
  const int& stuck_sensor_;
  const double& stuck_start_;
  const double& stuck_duration_;
  const int& torque_dof_;
  const double& external_torque_;
  const double& torque_start_;
  const double& torque_duration_;
  const std::int64_t& noise_seed_;
  const double& max_substep_;
  Input<msg::ChamberPressures>& setpoints_;
  std::array<Input<msg::Scalar>*, kDofCount> dof_setpoints_{};
  Output<msg::ChamberPressures>& pressures_;
  std::array<Output<msg::ImuSample>*, kSensorCount> imu_{};
  std::array<Output<msg::OrientationEstimate>*, kSensorCount> truth_{};
  Output<msg::HandJointAngles>& joint_angles_;

  // From the parameters, at Configure().
  HandParameters hand_parameters_;
  std::uint64_t run_seed_ = 0;

  // State of a run.
  HandModel model_;
  std::array<Eigen::Vector3d, kSensorCount> gyro_bias_of_{}, accel_bias_of_{};
  DofArray setpoint_pa_{};
  // The stuck sensor's last reading before its fault (all zero for one stuck from the start).
  msg::ImuSample frozen_sample_;
  bool started_ = false;
  TimeNs started_at_ = 0;
  TimeNs next_imu_ns_ = 0;
  std_blocks::SeededRandom random_;
};

}  // namespace plexus::hand
