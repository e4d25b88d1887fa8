// File: orientation/finger_mekf/finger_mekf.h
//
// The hand paper's filter of one finger: the palm h, the lower phalanx f1 and the upper phalanx
// f2 (for the thumb: the palm, its base and its lower phalanx) in one MEKF with block-diagonal
// dynamics. The paper adds no measurement that couples the blocks, so its 9-state filter is
// exactly three 3-state MEKFs (mekf.h) on their own sensors; what joins them is the plausibility
// logic across the two phalanges:
//   - criterion (5): the accelerometers' norms of the two phalanges differ by more than a
//     threshold: the one whose norm is further from g is not used (Verdict::kNeighbourNorm);
//   - the gyroscope rule: a phalanx whose gyroscope criteria (1)-(3) reject integrates the other
//     phalanx's accepted rate, turned into its own frame by the estimated relative orientation;
//     both rejected: a zero rate (Mekf's own rule);
//   - not the paper's: a sensor whose gyroscope and accelerometer readings repeat bit for bit in
//     `stuck_samples` samples in a row is stuck (a chip whose registers stopped updating): its
//     gyroscope and accelerometer are not used (Verdict::kStuck), so the gyroscope rule takes
//     over. The paper's criteria pass such a sensor: its frozen rate has no spike and its frozen
//     specific force a plausible norm.
// The palm takes part in neither of the paper's rules (it is no phalanx), so every finger's palm
// block gives the same estimate from the same samples (the stuck check judges it on its own;
// run_palm: once per hand is enough). README.md, "FingerMekf", says why these choices.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "orientation/estimation/imu_sample.h"
#include "orientation/mekf/mekf.h"

namespace plexus::orientation {

// The segments of one finger's filter, in the order of every array here.
enum class Segment : std::uint8_t { kPalm, kLower, kUpper };
inline constexpr std::size_t kSegmentCount = 3;

struct FingerMekfOptions {
  // Each segment's filter (the same options for all three).
  MekfOptions mekf;
  // (5) | |y_a,lower| - |y_a,upper| | above this rejects the accelerometer further from g.
  double max_neighbour_acc_norm_difference_m_s2 = 0.5;
  // The standard deviation per axis of a rate taken from the other phalanx: it misses the rate
  // of the joint between them (1 rad/s: a finger closing in about 1.5 s).
  double substituted_gyr_std_rad_s = 1.0;
  // A sensor whose gyroscope and accelerometer readings are bit-identical in this many samples in
  // a row is stuck (README.md, "FingerMekf": 4 keeps a live BNO055's quantised noise from ever
  // looking stuck, and costs two stuck samples).
  int stuck_samples = 4;
  // false: the palm's filter is not run and Filter(kPalm) stays as constructed, for a hand whose
  // palm estimate another finger's filter gives. The phalanges' estimates are the same bit for
  // bit: neither rule reads the palm's filter.
  bool run_palm = true;
};

// Whether a sensor is stuck: its gyroscope and accelerometer readings bit-identical in
// stuck_samples samples in a row. A live sensor's noise changes some digit of six numbers at
// every sample; a chip that stopped updating returns the same bytes.
class StuckCheck {
 public:
  explicit StuckCheck(int stuck_samples) : stuck_samples_(stuck_samples) {}
  // Starts the count over from `first`.
  void Reset(const ImuSample& first);
  // Whether `sample` is the stuck_samples-th identical one in a row, or a later one.
  bool Check(const ImuSample& sample);

 private:
  int stuck_samples_;
  Eigen::Vector3d gyr_rad_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_m_s2_ = Eigen::Vector3d::Zero();
  int identical_ = 0;  // samples in a row with these readings
};

using FingerSamples = std::array<ImuSample, kSegmentCount>;

class FingerMekf {
 public:
  explicit FingerMekf(const FingerMekfOptions& options = {});

  // Starts every segment over from its own sample (QUEST or TRIAD, as mekf options say).
  void Initialize(const FingerSamples& samples);
  // Advances every segment by dt_s, the interval that ended with `samples` (taken together).
  void Update(const FingerSamples& samples, double dt_s);
  // The same when some segments have no sample of the instant (present false: a sensor that went
  // silent): their gyroscope and accelerometer are absent (Verdict::kNoValue), their sample is
  // not read, and the gyroscope rule gives them the other phalanx's rate, or zero.
  void Update(const FingerSamples& samples, const std::array<bool, kSegmentCount>& present,
              double dt_s);

  const Mekf& Filter(Segment segment) const { return filters_[static_cast<std::size_t>(segment)]; }
  const FingerMekfOptions& options() const { return options_; }
  // Whether the last update judged the segment stuck, and in how many updates since Initialize
  // it did (whatever verdicts the paper's criteria had given its readings).
  bool Stuck(Segment segment) const { return stuck_[static_cast<std::size_t>(segment)]; }
  std::uint64_t StuckUpdates(Segment segment) const {
    return stuck_updates_[static_cast<std::size_t>(segment)];
  }

 private:
  Mekf& Of(Segment segment) { return filters_[static_cast<std::size_t>(segment)]; }
  // The palm's index, or the lower phalanx's when the palm is not run.
  std::size_t FirstSegment() const {
    return static_cast<std::size_t>(options_.run_palm ? Segment::kPalm : Segment::kLower);
  }

  FingerMekfOptions options_;
  std::array<Mekf, kSegmentCount> filters_;
  std::array<StuckCheck, kSegmentCount> stuck_checks_;
  std::array<bool, kSegmentCount> stuck_{};
  std::array<std::uint64_t, kSegmentCount> stuck_updates_{};
};

// Criterion (5) on the two phalanges' verdicts: when both accelerometers have a norm and those
// differ by more than `max_difference`, the one still used whose norm is further from `gravity`
// becomes kNeighbourNorm.
void CheckNeighbourNorm(const Eigen::Vector3d& lower_acc, const Eigen::Vector3d& upper_acc,
                        double gravity, double max_difference, Verdict& lower, Verdict& upper);

}  // namespace plexus::orientation
