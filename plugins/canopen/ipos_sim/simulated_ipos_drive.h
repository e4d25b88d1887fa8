// File: canopen/ipos_sim/simulated_ipos_drive.h
//
// canopen/SimulatedIposDrive: a simulated Technosoft iPOS4808 drive (simulated_ipos.h) on a CAN
// bus a graph names by URL. It opens an endpoint (plexus/can/open.h; the simulators of one process
// on one URL share it, as plexus_ipos_sim's nodes do), steps periodically
// (by default at its slow-loop rate; any rate works, since the drive catches up on the samples
// due), processes the frames that arrived by the step's graph time and sends what the drive
// answers. In lockstep on `virtual:NAME` it runs in the same graph as the CANopen master,
// deterministic and faster than real time. The true output-shaft position and velocity are
// outputs for tests; parameters inject faults (times from the first step). README.md has the
// model, the units and the list of objects.
//
// Example (graph):
//   <component name="drive1" type="canopen/SimulatedIposDrive" rate="1000">
//     <param name="bus" value="virtual:neck"/>
//     <param name="node" value="1"/>
//     <output port="position" topic="drive1/true_position"/>
//   </component>
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canopen/ipos_sim/simulated_ipos.h"
#include "plexus/can/bus.h"
#include "plexus/component.h"
#include "plexus/msg/signals.h"

namespace plexus::ipos_sim {

class SimulatedIposDrive final : public Component {
 public:
  static constexpr double kDefaultRateHz = 1000.0;

  SimulatedIposDrive();

  Status CheckParameters() const override;
  // "simulated CAN node N on BUS": one simulator per node; a drive on that node is its pair.
  std::vector<Claim> Claims() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Cleanup() override;

  // For tests: the drive of the present activation (after the first step).
  const SimulatedIpos* drive() const { return drive_.get(); }

 private:
  class SharedEndpoint;  // simulated_ipos_drive.cpp

  SimulatedIposConfig DriveConfig() const;
  Status ScheduleFaults(TimeNs origin);
  // Powers the drive on at the first step or the first frame for it, whichever comes first.
  void PowerOnOnce(TimeNs now);
  // A frame the shared endpoint received, for this drive once it is activated.
  void Deliver(const can::Frame& frame, TimeNs now);
  void ReportNewErrors();

  const std::string& bus_url_;
  const std::int64_t& node_;
  const double& slow_loop_period_;
  const double& encoder_lines_;
  const double& gear_ratio_;
  const double& motor_pole_;
  const double& position_gain_;
  const std::int64_t& heartbeat_ms_;
  const double& fault_at_;
  const std::int64_t& fault_code_;
  const double& fault_cause_for_;
  const double& emcy_at_;
  const std::int64_t& emcy_code_;
  const double& silent_at_;
  const double& silent_for_;
  const double& drop_sdo_at_;
  const std::int64_t& drop_sdo_count_;
  Output<msg::Scalar>& position_;
  Output<msg::Scalar>& velocity_;

  std::shared_ptr<SharedEndpoint> endpoint_;
  std::unique_ptr<SimulatedIpos> drive_;
  bool powered_ = false;
  std::uint64_t errors_reported_ = 0;
  std::uint64_t overflows_reported_ = 0;
  std::uint64_t send_failures_ = 0;
};

}  // namespace plexus::ipos_sim
