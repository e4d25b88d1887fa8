#include "orientation/finger_mekf/finger_mekf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "orientation/estimation/rotation.h"
#include "plexus/testing/allocation_counter.h"

namespace plexus::orientation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;
constexpr double kGravity = 9.81;
constexpr double kDip = 60 * kDeg;
const Eigen::Vector3d kFieldEnu = 50.0 * Eigen::Vector3d(0, std::cos(kDip), -std::sin(kDip));

constexpr auto kPalm = static_cast<std::size_t>(Segment::kPalm);
constexpr auto kLower = static_cast<std::size_t>(Segment::kLower);
constexpr auto kUpper = static_cast<std::size_t>(Segment::kUpper);

// A palm tilted, a lower phalanx bent 40 deg from it and an upper one 70 deg (about the palm's
// y), each sensor to East-North-Up.
const Eigen::Quaterniond kPalmPose(Eigen::AngleAxisd(0.5,
                                                     Eigen::Vector3d(1, -2, 0.5).normalized()));
const std::array<Eigen::Quaterniond, kSegmentCount> kPoses = {
    kPalmPose, kPalmPose* Eigen::AngleAxisd(40 * kDeg, Eigen::Vector3d::UnitY()),
    kPalmPose* Eigen::AngleAxisd(70 * kDeg, Eigen::Vector3d::UnitY())};

// What a noise-free sensor with orientation q turning at `rate` (sensor frame) reads, with a
// field that differs by a trifle per step so that it is always new (plausibility.h), and a rate
// likewise, as a live sensor's noise makes it (a sensor that repeats its readings is stuck).
ImuSample SampleAt(const Eigen::Quaterniond& q, int step,
                   const Eigen::Vector3d& rate = Eigen::Vector3d::Zero()) {
  ImuSample sample;
  sample.gyr_rad_s = rate + Eigen::Vector3d::Constant(1e-12 * (step + 1));
  sample.acc_m_s2 = q.conjugate() * Eigen::Vector3d(0, 0, kGravity);
  sample.mag = (1.0 + 1e-9 * (step + 1)) * (q.conjugate() * kFieldEnu);
  sample.has_mag = true;
  return sample;
}

FingerSamples AtRest(int step) {
  return {SampleAt(kPoses[0], step), SampleAt(kPoses[1], step), SampleAt(kPoses[2], step)};
}

TEST(FingerMekf, QuestStartsEverySegmentFromItsOwnSample) {
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    EXPECT_LT(AngleBetween(finger.Filter(static_cast<Segment>(s)).Orientation(), kPoses[s]), 1e-12)
        << s;
    EXPECT_NEAR(finger.Filter(static_cast<Segment>(s)).FieldDip(), kDip, 1e-12);
  }
  // At rest every measurement is used, and the estimates stay.
  for (int step = 1; step <= 50; ++step) finger.Update(AtRest(step), kDt);
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    const Mekf& filter = finger.Filter(static_cast<Segment>(s));
    EXPECT_LT(AngleBetween(filter.Orientation(), kPoses[s]), 1e-9) << s;
    EXPECT_EQ(filter.Diagnostics().Count(Sensor::kAccelerometer, Verdict::kUsed), 50u);
    EXPECT_EQ(filter.Diagnostics().Count(Sensor::kGyroscope, Verdict::kUsed), 50u);
  }
}

TEST(FingerMekf, CriterionFiveRejectsTheAcceleratingPhalanx) {
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  FingerSamples samples = AtRest(1);
  // The upper phalanx accelerates along its x: its norm stays within criterion (4)'s 0.5 m/s^2
  // of g (9.81 -> 10.21), but moves 0.46 from the lower's 9.75; at 9.70 the two are 0.51 apart.
  samples[kLower].acc_m_s2 *= 9.75 / kGravity;
  samples[kUpper].acc_m_s2 *= 10.21 / kGravity;
  finger.Update(samples, kDt);
  EXPECT_EQ(finger.Filter(Segment::kUpper).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kUsed);  // 0.46 apart: within the threshold
  samples = AtRest(2);
  samples[kLower].acc_m_s2 *= 9.70 / kGravity;
  samples[kUpper].acc_m_s2 *= 10.21 / kGravity;
  finger.Update(samples, kDt);
  EXPECT_EQ(finger.Filter(Segment::kUpper).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kNeighbourNorm);
  EXPECT_EQ(finger.Filter(Segment::kLower).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kUsed);
  EXPECT_EQ(finger.Filter(Segment::kPalm).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kUsed);
  EXPECT_EQ(finger.Filter(Segment::kUpper)
                .Diagnostics()
                .Count(Sensor::kAccelerometer, Verdict::kNeighbourNorm),
            1u);
}

TEST(FingerMekf, CriterionFiveJudgesTheNormFurtherFromGravity) {
  Verdict lower = Verdict::kUsed, upper = Verdict::kUsed;
  // The lower phalanx is the one off g here.
  CheckNeighbourNorm(Eigen::Vector3d(0, 0, 9.0), Eigen::Vector3d(0, 9.8, 0), kGravity, 0.5, lower,
                     upper);
  EXPECT_EQ(lower, Verdict::kNeighbourNorm);
  EXPECT_EQ(upper, Verdict::kUsed);
  // A verdict already against the measurement stays; the other is kept.
  lower = Verdict::kAccelerationNorm;
  upper = Verdict::kUsed;
  CheckNeighbourNorm(Eigen::Vector3d(0, 0, 12.0), Eigen::Vector3d(0, 0, 9.8), kGravity, 0.5, lower,
                     upper);
  EXPECT_EQ(lower, Verdict::kAccelerationNorm);
  EXPECT_EQ(upper, Verdict::kUsed);
  // Nothing to compare without a norm.
  lower = Verdict::kNotFinite;
  upper = Verdict::kUsed;
  CheckNeighbourNorm(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d(0, 0, 5.0), kGravity, 0.5, lower,
                     upper);
  EXPECT_EQ(upper, Verdict::kUsed);
}

TEST(FingerMekf, ARejectedGyroscopeTakesTheOtherPhalanxsRate) {
  // The whole finger turns rigidly about the palm's z at 0.5 rad/s; each sensor reads that rate
  // in its own frame. The lower phalanx's gyroscope is uncalibrated (criterion (1)). The field
  // sets the start (QUEST, exact) and then has no new value: the heading is the gyroscopes'.
  const Eigen::Vector3d rate_palm(0, 0, 0.5);
  FingerMekf finger;
  FingerMekf zero_rule;  // the same with the upper's gyroscope rejected too
  finger.Initialize(AtRest(0));
  zero_rule.Initialize(AtRest(0));
  std::array<Eigen::Quaterniond, kSegmentCount> truth = kPoses;
  for (int step = 1; step <= 100; ++step) {
    const Eigen::Quaterniond turn = QuaternionFromRotationVector(kDt * (kPalmPose * rate_palm));
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      // The rate over the interval, in the sensor's frame (the same before and after the turn).
      samples[s] = SampleAt(turn * truth[s], step, truth[s].conjugate() * (kPalmPose * rate_palm));
      samples[s].has_mag = false;
      truth[s] = turn * truth[s];
    }
    samples[kLower].calibration.gyroscope = 0;
    finger.Update(samples, kDt);
    samples[kUpper].calibration.gyroscope = 0;
    zero_rule.Update(samples, kDt);
  }
  const MekfDiagnostics& lower = finger.Filter(Segment::kLower).Diagnostics();
  EXPECT_EQ(lower.Count(Sensor::kGyroscope, Verdict::kUncalibrated), 100u);
  EXPECT_EQ(lower.substituted_rates, 100u);
  EXPECT_TRUE(lower.rate_substituted);
  EXPECT_EQ(finger.Filter(Segment::kUpper).Diagnostics().substituted_rates, 0u);
  // The substituted rate is the right one in the lower's frame: the heading follows the 50 deg
  // turn.
  EXPECT_LT(AngleBetween(finger.Filter(Segment::kLower).Orientation(), truth[kLower]), 1e-6);
  // Both rejected: zero rate; the accelerometer brings the inclination back, not the heading,
  // which stays behind by most of the turn (measured 25 deg of the 50).
  EXPECT_EQ(zero_rule.Filter(Segment::kLower).Diagnostics().substituted_rates, 0u);
  EXPECT_EQ(zero_rule.Filter(Segment::kUpper).Diagnostics().substituted_rates, 0u);
  EXPECT_GT(AngleBetween(zero_rule.Filter(Segment::kLower).Orientation(), truth[kLower]),
            20 * kDeg);
  EXPECT_LT(AngleBetween(zero_rule.Filter(Segment::kPalm).Orientation(), truth[kPalm]), 1e-6);
}

TEST(FingerMekf, ASilentPhalanxTakesTheOtherPhalanxsRate) {
  // The finger turns rigidly as above; the upper phalanx's sensor gives nothing from the start.
  const Eigen::Vector3d rate_palm(0, 0, 0.5);
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  std::array<Eigen::Quaterniond, kSegmentCount> truth = kPoses;
  for (int step = 1; step <= 100; ++step) {
    const Eigen::Quaterniond turn = QuaternionFromRotationVector(kDt * (kPalmPose * rate_palm));
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      samples[s] = SampleAt(turn * truth[s], step, truth[s].conjugate() * (kPalmPose * rate_palm));
      truth[s] = turn * truth[s];
    }
    samples[kUpper].gyr_rad_s.setConstant(NAN);  // never read: the sample is absent
    finger.Update(samples, {true, true, false}, kDt);
  }
  const MekfDiagnostics& upper = finger.Filter(Segment::kUpper).Diagnostics();
  EXPECT_EQ(upper.Count(Sensor::kGyroscope, Verdict::kNoValue), 100u);
  EXPECT_EQ(upper.Count(Sensor::kAccelerometer, Verdict::kNoValue), 100u);
  EXPECT_EQ(upper.Count(Sensor::kMagnetometer, Verdict::kNoValue), 100u);
  EXPECT_EQ(upper.substituted_rates, 100u);
  EXPECT_LT(AngleBetween(finger.Filter(Segment::kUpper).Orientation(), truth[kUpper]), 1e-6);
  EXPECT_EQ(finger.Filter(Segment::kLower).Diagnostics().Count(Sensor::kGyroscope, Verdict::kUsed),
            100u);
}

TEST(FingerMekf, StuckCheckCountsBitIdenticalReadingsInARow) {
  StuckCheck check(4);
  ImuSample sample = SampleAt(kPoses[0], 0);
  check.Reset(sample);  // the first of a run
  EXPECT_FALSE(check.Check(sample));
  EXPECT_FALSE(check.Check(sample));
  EXPECT_TRUE(check.Check(sample));  // the fourth identical one
  EXPECT_TRUE(check.Check(sample));
  // One bit of one axis differs: a new reading, and the run starts over from it.
  ImuSample next = sample;
  next.acc_m_s2.x() = std::nextafter(next.acc_m_s2.x(), 0.0);
  EXPECT_FALSE(check.Check(next));
  EXPECT_FALSE(check.Check(next));
  next.gyr_rad_s.z() = std::nextafter(next.gyr_rad_s.z(), 1.0);
  EXPECT_FALSE(check.Check(next));
  EXPECT_FALSE(check.Check(next));
  EXPECT_FALSE(check.Check(next));
  EXPECT_TRUE(check.Check(next));
  // The field is not compared: a BNO055 in fusion repeats it at 100 Hz while alive.
  next.mag *= 2.0;
  EXPECT_TRUE(check.Check(next));
  // NaN equals nothing, not even itself: never stuck (the paper's checks refuse it already).
  ImuSample nan = sample;
  nan.gyr_rad_s.x() = NAN;
  check.Reset(nan);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(check.Check(nan));
}

TEST(FingerMekf, AStuckPhalanxIsRefusedAndFollowsTheOtherPhalanx) {
  // The whole finger turns rigidly about the palm's z at 0.8 rad/s for 0.5 s, then rests. The
  // upper phalanx's sensor sticks at its reading of step 30 from step 31 to 199 (a chip that
  // stopped updating: the same bytes, turning at 0.8 rad/s while the finger rests), then reads
  // again. The paper's criteria pass all of it: the frozen rate has no jump and is in range,
  // the frozen specific force has g's norm and comes with a rate below criterion (4)'s 1 rad/s.
  const Eigen::Vector3d rate_palm(0, 0, 0.8);
  FingerMekf finger;
  FingerMekf paper(FingerMekfOptions{.stuck_samples = 100000});  // the check off
  finger.Initialize(AtRest(0));
  paper.Initialize(AtRest(0));
  std::array<Eigen::Quaterniond, kSegmentCount> truth = kPoses;
  ImuSample frozen;
  double error_when_refused = 0.0;
  double paper_error_stuck = 0.0;
  for (int step = 1; step <= 300; ++step) {
    const bool turning = step <= 50;
    const Eigen::Vector3d rate_earth =
        turning ? Eigen::Vector3d(kPalmPose * rate_palm) : Eigen::Vector3d::Zero();
    const Eigen::Quaterniond turn = QuaternionFromRotationVector(kDt * rate_earth);
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      samples[s] = SampleAt(turn * truth[s], step, truth[s].conjugate() * rate_earth);
      truth[s] = turn * truth[s];
    }
    if (step == 30) frozen = samples[kUpper];
    if (step > 30 && step < 200) samples[kUpper] = frozen;
    finger.Update(samples, kDt);
    paper.Update(samples, kDt);
    const Mekf& upper = finger.Filter(Segment::kUpper);
    // The first two stuck samples (runs of 2 and 3) pass; from the third on both are refused.
    const bool refused = step >= 33 && step < 200;
    ASSERT_EQ(finger.Stuck(Segment::kUpper), refused) << step;
    ASSERT_EQ(upper.Diagnostics().VerdictOf(Sensor::kGyroscope) == Verdict::kStuck, refused)
        << step;
    ASSERT_EQ(upper.Diagnostics().rate_substituted, refused) << step;
    // The two stuck samples that pass pull the estimate toward a gravity 2 steps old, less
    // than the turn since (2 kDt 0.8 rad/s). From then on the lower phalanx's rate carries it:
    // the joint does not move, so that rate is the truth, and the error stays.
    const double error = AngleBetween(upper.Orientation(), truth[kUpper]);
    if (step == 33) {
      error_when_refused = error;
      ASSERT_LT(error, 2 * kDt * 0.8);
    }
    if (step > 33 && step < 200) {
      ASSERT_LT(error, error_when_refused + 1e-9) << step;
    }
    if (step == 199) {
      paper_error_stuck = AngleBetween(paper.Filter(Segment::kUpper).Orientation(), truth[kUpper]);
    }
    ASSERT_FALSE(finger.Stuck(Segment::kLower)) << step;
    ASSERT_FALSE(finger.Stuck(Segment::kPalm)) << step;
  }
  EXPECT_EQ(finger.StuckUpdates(Segment::kUpper), 167u);  // steps 33 to 199
  EXPECT_EQ(
      finger.Filter(Segment::kUpper).Diagnostics().Count(Sensor::kAccelerometer, Verdict::kStuck),
      167u);
  EXPECT_EQ(finger.StuckUpdates(Segment::kLower), 0u);
  // Without the check the frozen 0.8 rad/s is integrated for 1.7 s while the finger rests (the
  // frozen accelerometer holds some of the inclination, nothing the heading: measured 50 deg),
  // and 1 s after the sensor is back the estimate is still 17 deg off; with the check it stayed
  // within the two samples' error (0.022 deg), which the sensor's return corrects (0.0002).
  EXPECT_EQ(paper.StuckUpdates(Segment::kUpper), 0u);
  EXPECT_EQ(paper.Filter(Segment::kUpper).Diagnostics().Count(Sensor::kGyroscope, Verdict::kUsed),
            300u);
  EXPECT_GT(paper_error_stuck, 40 * kDeg);
  EXPECT_GT(AngleBetween(paper.Filter(Segment::kUpper).Orientation(), truth[kUpper]), 10 * kDeg);
  EXPECT_LT(AngleBetween(finger.Filter(Segment::kUpper).Orientation(), truth[kUpper]),
            0.5 * error_when_refused);
}

// The palm is in neither rule: a finger that does not run it gives the phalanges' estimates of
// one that does, bit for bit, through criterion (5), the gyroscope rule and a silent phalanx.
TEST(FingerMekf, WithoutThePalmThePhalangesAreTheSameBitForBit) {
  FingerMekf with_palm;
  FingerMekf without_palm(FingerMekfOptions{.run_palm = false});
  with_palm.Initialize(AtRest(0));
  without_palm.Initialize(AtRest(0));
  const Eigen::Vector3d rate_palm(0.1, -0.2, 0.5);
  std::array<Eigen::Quaterniond, kSegmentCount> truth = kPoses;
  for (int step = 1; step <= 120; ++step) {
    const Eigen::Quaterniond turn = QuaternionFromRotationVector(kDt * (kPalmPose * rate_palm));
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      samples[s] = SampleAt(turn * truth[s], step, truth[s].conjugate() * (kPalmPose * rate_palm));
      truth[s] = turn * truth[s];
    }
    if (step >= 20 && step < 40) samples[kLower].calibration.gyroscope = 0;
    if (step >= 50 && step < 60) {  // 0.51 m/s^2 apart: criterion (5) refuses the upper
      samples[kLower].acc_m_s2 *= 9.70 / kGravity;
      samples[kUpper].acc_m_s2 *= 10.21 / kGravity;
    }
    const std::array<bool, kSegmentCount> present = {true, true, step < 90 || step >= 100};
    with_palm.Update(samples, present, kDt);
    without_palm.Update(samples, present, kDt);
  }
  for (const Segment segment : {Segment::kLower, Segment::kUpper}) {
    const Mekf& a = with_palm.Filter(segment);
    const Mekf& b = without_palm.Filter(segment);
    EXPECT_EQ(a.Orientation().coeffs(), b.Orientation().coeffs());
    EXPECT_EQ(a.OrientationCovariance(), b.OrientationCovariance());
    EXPECT_EQ(a.Diagnostics().updates, b.Diagnostics().updates);
  }
  const MekfDiagnostics& lower = without_palm.Filter(Segment::kLower).Diagnostics();
  EXPECT_EQ(lower.substituted_rates, 20u);
  EXPECT_EQ(without_palm.Filter(Segment::kUpper)
                .Diagnostics()
                .Count(Sensor::kAccelerometer, Verdict::kNeighbourNorm),
            10u);
  EXPECT_EQ(with_palm.Filter(Segment::kPalm).Diagnostics().updates, 120u);
  EXPECT_EQ(without_palm.Filter(Segment::kPalm).Diagnostics().updates, 0u);
}

TEST(FingerMekf, UpdatesWithoutAllocating) {
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  const FingerSamples first = AtRest(1);
  plexus::testing::AllocationScope scope;
  for (int step = 1; step <= 20; ++step) {
    FingerSamples samples = AtRest(step);
    samples[kPalm] = first[kPalm];              // the stuck check's path
    samples[kLower].calibration.gyroscope = 0;  // the substitution's path too
    samples[kUpper].acc_m_s2 *= 1.04;
    finger.Update(samples, kDt);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(finger.Filter(Segment::kLower).Diagnostics().substituted_rates, 20u);
  EXPECT_EQ(finger.StuckUpdates(Segment::kPalm), 17u);
}

}  // namespace
}  // namespace plexus::orientation
