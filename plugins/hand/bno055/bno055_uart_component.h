// File: hand/bno055/bno055_uart_component.h
//
// hand/Bno055Uart: one BNO055 on a serial port (its UART interface, PS1 high): the driver
// (bno055_driver.h) on a thread of its own on the wall clock starts the chip, reads samples at
// `rate` and checks its health once a second, restarting it when it resets or goes quiet; Step()
// drains a bounded queue into `imu` (SI units, CALIB_STAT), `fusion` (the chip's quaternion) and
// `health`, and never blocks or allocates. README.md, "Component", lists the parameters.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "common/serial/link_health.h"
#include "common/serial/reading_queue.h"
#include "hand/bno055/bno055_driver.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/orientation.h"

namespace plexus::hand {

class Bno055Uart final : public Component {
 public:
  Bno055Uart();
  ~Bno055Uart() override;

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

 private:
  struct Sample {
    bno055::Reading reading;
    bool magnetic_field_new = false;
    std::int64_t host_ns = 0;  // steady clock, when the burst was read
  };

  void Run();
  void Stop();

  const std::string& device_;
  const bno055::OperatingMode& mode_;
  const std::int64_t& placement_;
  const std::string& calibration_dir_;
  const double& rate_;
  const double& stale_deadline_;
  const double& reconnect_interval_;
  Output<msg::ImuSample>& imu_;
  Output<msg::OrientationEstimate>& fusion_;
  Output<msg::LinkHealth>& health_;

  serial::LinkCounters counters_;
  // Driver thread -> Step(); 256: 2.5 s at 100 Hz.
  serial::ReadingQueue<Sample, 256> queue_;
  std::atomic<std::int64_t> last_sample_ns_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace plexus::hand
