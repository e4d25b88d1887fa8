// File: hand/sensor_hub/bno055_source.h
//
// A SensorSource backed by the BNO055 register model (hand/bno055/bno055_model.h): the simulated
// hub reads what a real chip's registers hold, so hand_hub_sim streams register-true raw LSBs,
// CALIB_STAT as the chip evolves it and the chip's fusion quaternion. The chip sits flat with its
// x axis east and turns about up at `turn_rate` (0: at rest); it is brought up at the hub's boot
// as the firmware does (NDOF, UNIT_SEL m/s^2 and dps), with its own offsets restored, and again
// when the hub's clock goes back (a hub reset). README.md, "Simulated hub".
//
// Example:
//   hub.set_source(id, std::make_unique<Bno055Source>(id, /*turn_rate_rad_s=*/0.5));
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>

#include "hand/bno055/bno055_model.h"
#include "hand/sensor_hub/simulated_hub.h"

namespace plexus::hand::hub {

class Bno055Source final : public SensorSource {
 public:
  // The chip's seed and unique id come from `sensor_id` and `seed`.
  explicit Bno055Source(std::size_t sensor_id, double turn_rate_rad_s = 0.0,
                        std::uint64_t seed = 1);
  void Read(double t, SensorEntry& entry) override;

  // The sensor's true orientation (sensor to East-North-Up) at t s after the hub's boot.
  Eigen::Quaterniond Truth(double t) const;
  const bno055::Bno055Model& chip() const { return chip_; }

 private:
  void Boot(bno055::Bno055Model::Time now);

  bno055::Bno055Model chip_;
  double turn_rate_;
  bool booted_ = false;
  bno055::Bno055Model::Time last_{0};
  SensorEntry last_entry_{};
};

}  // namespace plexus::hand::hub
