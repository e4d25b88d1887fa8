// File: hand/bno055/simulated_bno055.h
//
// hand/SimulatedBno055: one simulated BNO055 in NDOF mode behind a simulated sensor, in lockstep.
// The true motion goes in (`motion`: an ImuSample of angular velocity, specific force and field in
// the chip's frame, e.g. hand/SimulatedHand's imu_<sensor> with its noise and bias at zero); the
// register model (bno055_model.h) samples it at 100 Hz with its own noise and bias, and what the
// host would read from the data burst comes out: `imu` (offset-compensated acc/gyr, the
// magnetometer held at 20 Hz with magnetic_field_new set when it changes, CALIB_STAT, all
// quantised to the chip's LSBs) and `fusion` (the chip's quaternion). The ports are
// hand/Bno055Uart's, so that a graph swaps a simulated chip for a real one. README.md,
// "hand/SimulatedBno055".
//
// Example (graph):
//   <component name="bno_index_lower" type="hand/SimulatedBno055">
//     <param name="sensor" value="index_lower"/>
//     <input port="motion" topic="hand/motion/index_lower"/>
//     <output port="fusion" topic="hand/bno/index_lower/fusion"/>
//   </component>
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "hand/bno055/bno055_model.h"
#include "plexus/component.h"
#include "plexus/msg/orientation.h"

namespace plexus::hand {

class SimulatedBno055 final : public Component {
 public:
  enum class Calibration { kRestored, kNone };

  SimulatedBno055();

  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

  const Input<msg::ImuSample>& motion() const { return motion_; }
  const Output<msg::ImuSample>& imu() const { return imu_; }
  const Output<msg::OrientationEstimate>& fusion() const { return fusion_; }
  // The chip, for tests (after Activate()).
  const bno055::Bno055Model& chip() const { return *chip_; }

 private:
  bool Process(const msg::ImuSample& motion);
  bool Start(bno055::Bno055Model::Time now);
  bool WriteNdof(bno055::Bno055Model::Time now);

  const int& sensor_;
  const Calibration& calibration_;
  const double& start_delay_;
  const double& acc_noise_;
  const double& gyr_noise_;
  const double& mag_noise_;
  const std::vector<double>& acc_bias_;
  const std::vector<double>& gyr_bias_;
  const std::vector<double>& mag_bias_;
  const std::int64_t& noise_seed_;
  Input<msg::ImuSample>& motion_;
  Output<msg::ImuSample>& imu_;
  Output<msg::OrientationEstimate>& fusion_;

  bno055::ModelOptions options_;
  bno055::Scales scales_;
  // State of a run.
  std::optional<bno055::Bno055Model> chip_;
  bool started_ = false;
  bno055::Bno055Model::Time ndof_at_{0};  // when the host writes OPR_MODE NDOF
  bool ndof_written_ = false;
  bno055::Bno055Model::Time next_tick_{0};  // the model's next 100 Hz sample
  bno055::Bno055Model::Time last_now_{0};
  std::array<double, 3> last_field_{};
};

}  // namespace plexus::hand
