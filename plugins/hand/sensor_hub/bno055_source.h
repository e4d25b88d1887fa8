// File: hand/sensor_hub/bno055_source.h
//
// A SensorSource backed by the BNO055 register model (hand/bno055/bno055_model.h): the simulated
// hub reads what a real chip's registers hold, so hand_hub_sim streams register-true raw LSBs,
// CALIB_STAT as the chip evolves it and the chip's fusion quaternion. The chip sits flat with its
// x axis east and turns about up at `turn_rate` (0: at rest); it is brought up at the hub's boot
// as the firmware does (NDOF, UNIT_SEL m/s^2 and dps), with its own offsets restored, and again
// when the hub's clock goes back (a hub reset). README.md, "Simulated hub".
//
// A bend stimulus (set_stimulus, hand_hub_sim --stimulus) moves it about its own y axis, the
// bend axis of every phalanx (hand_layout.h), between two angles: every period a move up at the
// stimulus rate and, half a period later, the same move back, each with the gyroscope, the
// specific force and the field the motion gives, so that an estimator takes it as a real bend.
// The latency benchmark (bench/hand_latency.sh) stamps the frames that carry a move's start.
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

// The bend: from low_rad to low_rad + rate_rad_s * move_s at the start of every period, back
// at its middle; held between the moves. period_s 0: none.
struct BendStimulus {
  double period_s = 0.0;
  double low_rad = 0.0;
  double rate_rad_s = 4.0;  // under orientation/FingerMekf's max_gyr_jump_rad_s (5): not a spike
  double move_s = 0.05;
  // The bend angle and its rate at t.
  double Angle(double t) const;
  double Rate(double t) const;
};

// Finds the frames that carry the start of a move: the stimulated sensor's y rate beyond half
// the stimulus rate in a frame after one within it (the chip's data, not the schedule, so that
// the chip model's own sampling is on the frame's side of the stamp).
class BendStimulusDetector {
 public:
  BendStimulusDetector(std::size_t sensor_id, const BendStimulus& stimulus);
  // +1 a move up starts in `frame`, -1 a move back, 0 neither.
  int MoveStart(const ImuFrame& frame);

 private:
  std::size_t sensor_id_;
  double threshold_lsb_;
  int previous_ = 0;
};

class Bno055Source final : public SensorSource {
 public:
  // The chip's seed and unique id come from `sensor_id` and `seed`.
  explicit Bno055Source(std::size_t sensor_id, double turn_rate_rad_s = 0.0,
                        std::uint64_t seed = 1);
  void Read(double t, SensorEntry& entry) override;

  void set_stimulus(const BendStimulus& stimulus) { stimulus_ = stimulus; }

  // The sensor's true orientation (sensor to East-North-Up) at t s after the hub's boot.
  Eigen::Quaterniond Truth(double t) const;
  const bno055::Bno055Model& chip() const { return chip_; }

 private:
  void Boot(bno055::Bno055Model::Time now);

  bno055::Bno055Model chip_;
  double turn_rate_;
  BendStimulus stimulus_;
  bool booted_ = false;
  bno055::Bno055Model::Time last_{0};
  SensorEntry last_entry_{};
};

}  // namespace plexus::hand::hub
