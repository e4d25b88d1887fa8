#include "orientation/finger_mekf/finger_mekf.h"

#include <cmath>
#include <optional>

namespace plexus::orientation {

FingerMekf::FingerMekf(const FingerMekfOptions& options)
    : options_(options),
      filters_{Mekf(options.mekf), Mekf(options.mekf), Mekf(options.mekf)},
      stuck_checks_{StuckCheck(options.stuck_samples), StuckCheck(options.stuck_samples),
                    StuckCheck(options.stuck_samples)} {}

void FingerMekf::Initialize(const FingerSamples& samples) {
  for (std::size_t s = FirstSegment(); s < kSegmentCount; ++s) {
    filters_[s].Initialize(samples[s]);
    stuck_checks_[s].Reset(samples[s]);
  }
  stuck_ = {};
  stuck_updates_ = {};
}

void StuckCheck::Reset(const ImuSample& first) {
  gyr_rad_s_ = first.gyr_rad_s;
  acc_m_s2_ = first.acc_m_s2;
  identical_ = 1;
}

bool StuckCheck::Check(const ImuSample& sample) {
  // Exact comparison on purpose: the same bytes, not a similar reading. NaN never repeats.
  if (sample.gyr_rad_s == gyr_rad_s_ && sample.acc_m_s2 == acc_m_s2_) {
    if (identical_ < stuck_samples_) ++identical_;
  } else {
    gyr_rad_s_ = sample.gyr_rad_s;
    acc_m_s2_ = sample.acc_m_s2;
    identical_ = 1;
  }
  return identical_ >= stuck_samples_;
}

void CheckNeighbourNorm(const Eigen::Vector3d& lower_acc, const Eigen::Vector3d& upper_acc,
                        double gravity, double max_difference, Verdict& lower, Verdict& upper) {
  const double lower_norm = lower_acc.stableNorm();
  const double upper_norm = upper_acc.stableNorm();
  // Written so that NaN fails: a norm that is not finite compares nothing.
  if (!(std::isfinite(lower_norm) && std::isfinite(upper_norm) && lower_norm > 0.0 &&
        upper_norm > 0.0 && std::abs(lower_norm - upper_norm) > max_difference)) {
    return;
  }
  Verdict& further =
      std::abs(lower_norm - gravity) > std::abs(upper_norm - gravity) ? lower : upper;
  if (further == Verdict::kUsed) further = Verdict::kNeighbourNorm;
}

void FingerMekf::Update(const FingerSamples& samples, double dt_s) {
  Update(samples, {true, true, true}, dt_s);
}

void FingerMekf::Update(const FingerSamples& given, const std::array<bool, kSegmentCount>& present,
                        double dt_s) {
  // A segment without a sample updates on one with nothing in it, judged absent.
  FingerSamples samples;
  std::array<SampleVerdicts, kSegmentCount> verdicts;
  for (std::size_t s = FirstSegment(); s < kSegmentCount; ++s) {
    stuck_[s] = false;
    if (present[s]) {
      samples[s] = given[s];
      verdicts[s] = filters_[s].Judge(samples[s]);
      // Like criterion (5), the check only adds refusals: a reading refused already keeps the
      // paper's reason.
      if (stuck_checks_[s].Check(samples[s])) {
        stuck_[s] = true;
        ++stuck_updates_[s];
        for (Verdict* verdict : {&verdicts[s].gyroscope, &verdicts[s].accelerometer}) {
          if (*verdict == Verdict::kUsed) *verdict = Verdict::kStuck;
        }
      }
    } else {
      verdicts[s] = {.gyroscope = Verdict::kNoValue, .accelerometer = Verdict::kNoValue};
    }
  }

  constexpr auto kLower = static_cast<std::size_t>(Segment::kLower);
  constexpr auto kUpper = static_cast<std::size_t>(Segment::kUpper);
  CheckNeighbourNorm(samples[kLower].acc_m_s2, samples[kUpper].acc_m_s2,
                     options_.mekf.plausibility.gravity_m_s2,
                     options_.max_neighbour_acc_norm_difference_m_s2,
                     verdicts[kLower].accelerometer, verdicts[kUpper].accelerometer);

  // The gyroscope rule, from the orientations before this update: w_self = R_self^T R_other
  // w_other, the other phalanx's rate as this one would read it if the joint did not move.
  std::array<std::optional<RateSubstitute>, kSegmentCount> substitutes;
  for (const auto [self, other] : {std::array{kLower, kUpper}, std::array{kUpper, kLower}}) {
    if (verdicts[self].gyroscope == Verdict::kUsed || verdicts[other].gyroscope != Verdict::kUsed) {
      continue;
    }
    const Eigen::Quaterniond self_from_other =
        filters_[self].Orientation().conjugate() * filters_[other].Orientation();
    substitutes[self] = RateSubstitute{.rate_rad_s = self_from_other * samples[other].gyr_rad_s,
                                       .std_rad_s = options_.substituted_gyr_std_rad_s};
  }
  for (std::size_t s = FirstSegment(); s < kSegmentCount; ++s) {
    filters_[s].UpdateJudged(samples[s], dt_s, verdicts[s], substitutes[s]);
  }
}

}  // namespace plexus::orientation
