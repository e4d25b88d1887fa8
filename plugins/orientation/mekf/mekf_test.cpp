#include "orientation/mekf/mekf.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <random>

#include "orientation/broad/errors.h"
#include "orientation/broad/trial.h"
#include "orientation/estimation/rotation.h"
#include "plexus/testing/allocation_counter.h"

namespace plexus::orientation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;
constexpr double kGravity = 9.81;
constexpr double kDip = 60 * kDeg;
// East-North-Up: the field points north and 60 deg down, 50 uT.
const Eigen::Vector3d kFieldEnu = 50.0 * Eigen::Vector3d(0, std::cos(kDip), -std::sin(kDip));
const Eigen::Quaterniond kTilted(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()));

// What a noise-free sensor with orientation q (sensor to ENU) turning at rate w reads at rest.
ImuSample SampleAt(const Eigen::Quaterniond& q,
                   const Eigen::Vector3d& rate = Eigen::Vector3d::Zero()) {
  ImuSample sample;
  sample.gyr_rad_s = rate;
  sample.acc_m_s2 = q.conjugate() * Eigen::Vector3d(0, 0, kGravity);
  sample.mag = q.conjugate() * kFieldEnu;
  sample.has_mag = true;
  return sample;
}

// The same, for sample number `step` of a run: a magnetometer that repeats a value exactly gives
// no new measurement (plausibility.h), so each sample's field differs in its norm by a trifle.
ImuSample SampleAt(const Eigen::Quaterniond& q, int step,
                   const Eigen::Vector3d& rate = Eigen::Vector3d::Zero()) {
  ImuSample sample = SampleAt(q, rate);
  sample.mag *= 1.0 + 1e-9 * (step + 1);
  return sample;
}

bool IsSymmetricPositiveDefinite(const Eigen::Matrix3d& p) {
  if (!p.allFinite() || p != p.transpose()) return false;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p).eigenvalues().minCoeff() > 0.0;
}

void ExpectUnitAndFinite(const Mekf& mekf) {
  const Eigen::Quaterniond q = mekf.Orientation();
  ASSERT_TRUE(q.coeffs().allFinite());
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_TRUE(IsSymmetricPositiveDefinite(mekf.OrientationCovariance()));
}

TEST(Mekf, InitialisesFromOneSampleWithQuestOrTriad) {
  for (const AttitudeMethod method : {AttitudeMethod::kQuest, AttitudeMethod::kTriad}) {
    MekfOptions options;
    options.initialization = method;
    Mekf mekf(options);
    mekf.Initialize(SampleAt(kTilted));
    EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted), 1e-12);
    EXPECT_TRUE(mekf.HasFieldReference());
    EXPECT_NEAR(mekf.FieldDip(), kDip, 1e-12);
    const double p0 = options.initial_std_rad * options.initial_std_rad;
    EXPECT_TRUE(mekf.OrientationCovariance().isApprox(p0 * Eigen::Matrix3d::Identity(), 1e-15));
  }
}

TEST(Mekf, AGivenDipMakesQuestWeighTheTwoDirections) {
  MekfOptions options;
  options.magnetic_dip_rad = 50 * kDeg;  // 10 deg off the real one
  options.quest_acc_weight = 1.0;
  options.quest_mag_weight = 1e-3;
  Mekf quest(options);
  quest.Initialize(SampleAt(kTilted));
  EXPECT_EQ(quest.FieldDip(), 50 * kDeg);
  // The field's 10 deg misfit tilts the estimate by about w_m / w_a of it, about east, and the
  // heading still comes from the field's horizontal part.
  const double error = AngleBetween(quest.Orientation(), kTilted);
  EXPECT_GT(error, 1e-4);
  EXPECT_LT(error, 2e-3 * 10 * kDeg);
  // Equal weights share the misfit: the tilt grows to several degrees.
  options.quest_mag_weight = 1.0;
  Mekf equal(options);
  equal.Initialize(SampleAt(kTilted));
  EXPECT_GT(AngleBetween(equal.Orientation(), kTilted), 3 * kDeg);
  // TRIAD matches gravity exactly and takes the heading from the field's plane: no error.
  options.initialization = AttitudeMethod::kTriad;
  Mekf triad(options);
  triad.Initialize(SampleAt(kTilted));
  EXPECT_LT(AngleBetween(triad.Orientation(), kTilted), 1e-12);
}

TEST(Mekf, InitialisesFromTheMeanOfTheFirstSamples) {
  MekfOptions options;
  options.initialization_samples = 2;
  // Measurements that barely count, so that the initialisation alone shows.
  options.acc_noise_m_s2 = 1e9;
  options.mag_noise = 1e9;
  Mekf mekf(options);
  // Two samples whose errors cancel in their mean.
  ImuSample first = SampleAt(kTilted);
  ImuSample second = first;
  const Eigen::Vector3d error(0.3, -0.2, 0.1);
  first.acc_m_s2 += error;
  second.acc_m_s2 -= error;
  first.mag += 2 * error;
  second.mag -= 2 * error;
  mekf.Initialize(first);
  const double one_sample_error = AngleBetween(mekf.Orientation(), kTilted);
  EXPECT_GT(one_sample_error, 1e-3);
  mekf.Update(second, kDt);
  EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted), 1e-9);
}

TEST(Mekf, WithoutAFieldStartsLevelAndTheFirstFieldSetsTheHeading) {
  Mekf mekf;
  ImuSample sample = SampleAt(kTilted);
  sample.has_mag = false;
  mekf.Initialize(sample);
  EXPECT_FALSE(mekf.HasFieldReference());
  const Eigen::Vector3d up = mekf.Orientation() * sample.acc_m_s2.normalized();
  EXPECT_TRUE(up.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_GT(AngleBetween(mekf.Orientation(), kTilted), 1e-2);  // the heading is not known
  mekf.Update(sample, kDt);
  EXPECT_FALSE(mekf.HasFieldReference());
  mekf.Update(SampleAt(kTilted), kDt);
  EXPECT_TRUE(mekf.HasFieldReference());
  EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted), 1e-9);
}

TEST(Mekf, AtRestConvergesFromAWrongStartAndItsCovarianceShrinks) {
  Mekf mekf;
  // Started 8 deg off (tilt and heading), then shown the true orientation at rest.
  mekf.Initialize(
      SampleAt(QuaternionFromRotationVector({4 * kDeg, -5 * kDeg, 4 * kDeg}) * kTilted));
  const double start_error = AngleBetween(mekf.Orientation(), kTilted);
  EXPECT_GT(start_error, 7 * kDeg);
  const double start_trace = mekf.OrientationCovariance().trace();
  double previous_trace = start_trace;
  for (int step = 0; step < 3000; ++step) {
    mekf.Update(SampleAt(kTilted, step), kDt);
    const double trace = mekf.OrientationCovariance().trace();
    ASSERT_LE(trace, previous_trace) << step;
    previous_trace = trace;
  }
  // The gain settles where the gyroscope's noise balances the measurements' (time constant a few
  // seconds with the defaults): after 30 s the error is a thousandth of the start's.
  EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted), 1e-3 * start_error);
  EXPECT_LT(previous_trace, 0.01 * start_trace);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kAccelerometer, Verdict::kUsed), 3000u);
}

TEST(Mekf, AConstantRotationIntegratesExactly) {
  MekfOptions options;
  options.gyr_noise_rad_s = Eigen::Vector3d::Constant(0.02);
  Mekf mekf(options);
  mekf.Initialize(SampleAt(kTilted));
  const Eigen::Vector3d rate(0.3, -0.5, 0.8);  // rad/s about the sensor's axes
  ImuSample gyro_only;
  gyro_only.gyr_rad_s = rate;
  gyro_only.acc_m_s2.setConstant(NAN);  // nothing to correct with
  const int steps = 1000;
  for (int step = 0; step < steps; ++step) mekf.Update(gyro_only, kDt);
  // q(t) = q(0) exp(t w / 2) for a rate constant in the sensor frame.
  const Eigen::Quaterniond expected = kTilted * QuaternionFromRotationVector(steps * kDt * rate);
  EXPECT_LT(AngleBetween(mekf.Orientation(), expected), 1e-12);
  // Isotropic gyroscope noise: P = P_0 + n T^2 sigma^2 I whatever the rotations.
  const double p0 = options.initial_std_rad * options.initial_std_rad;
  const double growth = steps * kDt * kDt * 0.02 * 0.02;
  EXPECT_TRUE(
      mekf.OrientationCovariance().isApprox((p0 + growth) * Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(Mekf, UpdateIsJudgeThenUpdateJudged) {
  // The two halves give exactly what Update gives, verdicts and counts included, on samples that
  // turn, spike and accelerate.
  Mekf whole, halves;
  whole.Initialize(SampleAt(kTilted, 0));
  halves.Initialize(SampleAt(kTilted, 0));
  for (int step = 1; step <= 200; ++step) {
    ImuSample sample = SampleAt(kTilted, step, Eigen::Vector3d(0.2, -0.1, 0.3));
    if (step % 50 == 0) sample.gyr_rad_s.x() += 8.0;  // (3) a spike
    if (step % 30 == 0) sample.acc_m_s2 *= 1.2;       // (4) an acceleration
    whole.Update(sample, kDt);
    halves.UpdateJudged(sample, kDt, halves.Judge(sample), std::nullopt);
    ASSERT_EQ(whole.Orientation().coeffs(), halves.Orientation().coeffs()) << step;
  }
  EXPECT_EQ(whole.Diagnostics().counts, halves.Diagnostics().counts);
  EXPECT_GT(whole.Diagnostics().Count(Sensor::kGyroscope, Verdict::kSpike), 0u);
  EXPECT_GT(whole.Diagnostics().Count(Sensor::kAccelerometer, Verdict::kAccelerationNorm), 0u);
}

TEST(Mekf, ARejectedGyroscopeIntegratesASubstituteWithItsNoise) {
  const Eigen::Vector3d rate(0.3, -0.5, 0.8);
  MekfOptions options;
  Mekf mekf(options);
  mekf.Initialize(SampleAt(kTilted));
  ImuSample uncalibrated;
  uncalibrated.gyr_rad_s = Eigen::Vector3d(9.0, 9.0, 9.0);  // refused for its status alone
  uncalibrated.calibration.gyroscope = 0;
  uncalibrated.acc_m_s2.setConstant(NAN);  // nothing to correct with
  const int steps = 100;
  for (int step = 0; step < steps; ++step) {
    const SampleVerdicts verdicts = mekf.Judge(uncalibrated);
    ASSERT_EQ(verdicts.gyroscope, Verdict::kUncalibrated);
    mekf.UpdateJudged(uncalibrated, kDt, verdicts,
                      RateSubstitute{.rate_rad_s = rate, .std_rad_s = 0.4});
  }
  // The substitute's rate, not the refused one, and its variance, not rejected_gyr_std_rad_s'.
  const Eigen::Quaterniond expected = kTilted * QuaternionFromRotationVector(steps * kDt * rate);
  EXPECT_LT(AngleBetween(mekf.Orientation(), expected), 1e-12);
  const double p0 = options.initial_std_rad * options.initial_std_rad;
  EXPECT_TRUE(mekf.OrientationCovariance().isApprox(
      (p0 + steps * kDt * kDt * 0.4 * 0.4) * Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_TRUE(mekf.Diagnostics().rate_substituted);
  EXPECT_EQ(mekf.Diagnostics().substituted_rates, static_cast<std::uint64_t>(steps));
  // Without one, the paper's zero rate.
  mekf.Update(uncalibrated, kDt);
  EXPECT_FALSE(mekf.Diagnostics().rate_substituted);
  EXPECT_LT(AngleBetween(mekf.Orientation(), expected), 1e-12);
}

TEST(Mekf, AnisotropicGyroscopeNoiseEntersTheEarthFrameThroughTheOrientation) {
  MekfOptions options;
  options.gyr_noise_rad_s = Eigen::Vector3d(0.5, 0.0, 0.0);  // noise about sensor x only
  Mekf mekf(options);
  mekf.Initialize(SampleAt(kTilted));
  ImuSample gyro_only;
  gyro_only.acc_m_s2.setConstant(NAN);
  mekf.Update(gyro_only, kDt);
  // P = P_0 + G Sigma G^T, G = T R: the added variance lies along the sensor's x axis in earth.
  const Eigen::Vector3d sensor_x_in_earth = kTilted * Eigen::Vector3d::UnitX();
  const double p0 = options.initial_std_rad * options.initial_std_rad;
  const Eigen::Matrix3d expected =
      p0 * Eigen::Matrix3d::Identity() +
      kDt * kDt * 0.25 * sensor_x_in_earth * sensor_x_in_earth.transpose();
  EXPECT_TRUE(mekf.OrientationCovariance().isApprox(expected, 1e-12));
}

TEST(Mekf, MeasurementUpdateIsThePapersStackedUpdate) {
  MekfOptions options;
  Mekf mekf(options);
  mekf.Initialize(SampleAt(kTilted));
  const Eigen::Quaterniond prior = mekf.Orientation();
  const Eigen::Quaterniond truth = QuaternionFromRotationVector({0.02, -0.03, 0.04}) * kTilted;
  const ImuSample sample = SampleAt(truth);
  mekf.Update(sample, kDt);
  ASSERT_EQ(mekf.Diagnostics().VerdictOf(Sensor::kAccelerometer), Verdict::kUsed);
  ASSERT_EQ(mekf.Diagnostics().VerdictOf(Sensor::kMagnetometer), Verdict::kUsed);

  // The oracle: one stacked 6-row EKF update, written in East-North-Up (the deviation is a left
  // rotation vector, so the frame it is written in is a constant change of basis).
  const double sigma_w = options.gyr_noise_rad_s.x();
  const Eigen::Matrix3d p =
      (options.initial_std_rad * options.initial_std_rad + kDt * kDt * sigma_w * sigma_w) *
      Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d earth_to_sensor = prior.conjugate().toRotationMatrix();
  const Eigen::Vector3d specific_force(0, 0, kGravity);
  const Eigen::Vector3d field = kFieldEnu.normalized();
  Eigen::MatrixXd h(6, 3);
  h << earth_to_sensor * CrossMatrix(specific_force), earth_to_sensor * CrossMatrix(field);
  Eigen::VectorXd residual(6);
  residual << sample.acc_m_s2 - earth_to_sensor * specific_force,
      sample.mag.normalized() - earth_to_sensor * field;
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(6, 6);
  r.topLeftCorner(3, 3).diagonal().setConstant(options.acc_noise_m_s2 * options.acc_noise_m_s2);
  r.bottomRightCorner(3, 3).diagonal().setConstant(options.mag_noise * options.mag_noise);
  const Eigen::MatrixXd s = h * p * h.transpose() + r;
  const Eigen::MatrixXd gain = p * h.transpose() * s.inverse();
  const Eigen::Vector3d eta = gain * residual;
  const Eigen::Matrix3d posterior = p - gain * s * gain.transpose();

  EXPECT_LT(AngleBetween(mekf.Orientation(), QuaternionFromRotationVector(eta) * prior), 1e-14);
  EXPECT_TRUE(mekf.OrientationCovariance().isApprox(posterior, 1e-10));
  // And it moved towards the truth.
  EXPECT_LT(AngleBetween(mekf.Orientation(), truth), AngleBetween(prior, truth));
}

TEST(Mekf, CovarianceStaysSymmetricPositiveDefiniteOverALongRun) {
  // Ten minutes at 100 Hz of turning about every axis, noisy sensors, the field at 20 Hz.
  std::mt19937 random(12);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto noisy = [&](double sigma) {
    Eigen::Vector3d error;
    for (double& axis : error) axis = sigma * noise(random);
    return error;
  };
  Mekf mekf;
  Eigen::Quaterniond truth = kTilted;
  mekf.Initialize(SampleAt(truth));
  ImuSample sample = SampleAt(truth);
  double worst_error = 0;
  for (int step = 1; step <= 60000; ++step) {
    const double t = step * kDt;
    const Eigen::Vector3d rate(0.8 * std::sin(0.3 * t), 0.5 * std::cos(0.7 * t),
                               0.6 * std::sin(0.11 * t + 1));
    truth = truth * QuaternionFromRotationVector(kDt * rate);
    const ImuSample exact = SampleAt(truth, rate);
    sample.gyr_rad_s = exact.gyr_rad_s + noisy(0.005);
    sample.acc_m_s2 = exact.acc_m_s2 + noisy(0.05);
    if (step % 5 == 0) sample.mag = exact.mag + noisy(0.5);  // else the BNO055 repeats it
    sample.has_mag = true;
    mekf.Update(sample, kDt);
    ASSERT_TRUE(IsSymmetricPositiveDefinite(mekf.OrientationCovariance())) << step;
    worst_error = std::max(worst_error, AngleBetween(mekf.Orientation(), truth));
  }
  EXPECT_LT(worst_error, 3 * kDeg);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kMagnetometer, Verdict::kUsed), 12000u);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kMagnetometer, Verdict::kRepeated), 48000u);
}

TEST(Mekf, CovarianceStaysSymmetricPositiveDefiniteOverWholeBroadTrials) {
  // Real data, with what synthetic runs lack: rest and fast turns, rejected accelerometer samples,
  // a magnetometer that repeats values. Started and stepped as broad_benchmark runs it.
  for (const char* name : {"02_undisturbed_slow_rotation_B", "07_undisturbed_fast_rotation_B"}) {
    SCOPED_TRACE(name);
    const BroadTrial trial =
        ReadBroadTrial(std::string(PLEXUS_BROAD_TRIAL_DIR) + "/" + name + ".csv");
    ASSERT_GT(trial.size(), 50000u);  // the whole trial (the excerpts hold 6286 rows)
    const double dt_s = trial.SamplePeriod();
    Mekf mekf;
    mekf.Initialize(trial.imu.front());
    for (std::size_t k = 0; k < trial.size(); ++k) {
      mekf.Update(trial.imu[k], dt_s);
      ASSERT_TRUE(IsSymmetricPositiveDefinite(mekf.OrientationCovariance())) << "sample " << k;
    }
    EXPECT_GT(mekf.Diagnostics().Count(Sensor::kAccelerometer, Verdict::kRotating), 0u);
    EXPECT_GT(mekf.Diagnostics().Count(Sensor::kMagnetometer, Verdict::kRepeated), 0u);
  }
}

// A field tilted 8 deg towards the north by a disturbance (within the dip check's 10 deg), at
// rest and from the true start: the paper's update follows the field into the inclination,
// heading-only leaves it to the accelerometer.
TEST(Mekf, AHeadingOnlyMagnetometerUpdateKeepsADisturbedFieldOutOfTheInclination) {
  const Eigen::Quaterniond disturbance(Eigen::AngleAxisd(8 * kDeg, Eigen::Vector3d::UnitX()));
  double inclination_deg[2] = {};
  for (const bool heading_only : {false, true}) {
    Mekf mekf(MekfOptions{.magnetometer_heading_only = heading_only});
    mekf.Initialize(SampleAt(kTilted));
    for (int step = 0; step < 500; ++step) {
      ImuSample sample = SampleAt(kTilted, step);
      sample.mag = kTilted.conjugate() * (disturbance * kFieldEnu) * (1.0 + 1e-9 * (step + 1));
      mekf.Update(sample, kDt);
    }
    ASSERT_EQ(mekf.Diagnostics().Count(Sensor::kMagnetometer, Verdict::kUsed), 500u);
    inclination_deg[heading_only] =
        ErrorBetween(mekf.Orientation(), kTilted).inclination_rad / kDeg;
  }
  EXPECT_GT(inclination_deg[false], 1.0);
  EXPECT_LT(inclination_deg[true], 1e-6);
}

// The same filter still takes its heading from the field: from a start 30 deg off in heading, the
// field turns it back.
TEST(Mekf, AHeadingOnlyMagnetometerUpdateStillCorrectsTheHeading) {
  const Eigen::Quaterniond off_heading =
      Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()) * kTilted;
  Mekf mekf(MekfOptions{.magnetometer_heading_only = true});
  mekf.Initialize(SampleAt(off_heading));
  for (int step = 0; step < 2000; ++step) mekf.Update(SampleAt(kTilted, step), kDt);
  const OrientationError error = ErrorBetween(mekf.Orientation(), kTilted);
  EXPECT_LT(error.heading_rad / kDeg, 0.1);
  EXPECT_LT(error.inclination_rad / kDeg, 1e-6);
}

TEST(Mekf, AnUpdateAllocatesNothing) {
  Mekf mekf;
  mekf.Initialize(SampleAt(kTilted));
  ImuSample bad = SampleAt(kTilted);
  bad.gyr_rad_s.x() = NAN;
  plexus::testing::AllocationScope scope;
  for (int step = 0; step < 1000; ++step) {
    ImuSample sample = SampleAt(kTilted, Eigen::Vector3d(0.01 * step, 0, 0));
    sample.mag.x() += step;  // a new field value each time
    mekf.Update(step % 10 == 0 ? bad : sample, kDt);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(Mekf, NotFiniteSamplesNeverMakeTheOrientationNaN) {
  Mekf mekf;
  mekf.Initialize(SampleAt(kTilted));
  ImuSample sample = SampleAt(kTilted);
  sample.gyr_rad_s.setConstant(NAN);
  sample.acc_m_s2.y() = INFINITY;
  sample.mag.z() = NAN;
  for (int step = 0; step < 100; ++step) mekf.Update(sample, kDt);
  ExpectUnitAndFinite(mekf);
  const MekfDiagnostics& diagnostics = mekf.Diagnostics();
  EXPECT_EQ(diagnostics.Count(Sensor::kGyroscope, Verdict::kNotFinite), 100u);
  EXPECT_EQ(diagnostics.Count(Sensor::kAccelerometer, Verdict::kNotFinite), 100u);
  EXPECT_EQ(diagnostics.Count(Sensor::kMagnetometer, Verdict::kNotFinite), 100u);
  // At rest, the rejected rate is taken as zero: the orientation stays.
  EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted), 1e-12);
  // Values too large to square are rejected too.
  sample = SampleAt(kTilted);
  sample.gyr_rad_s.setConstant(1e300);
  sample.acc_m_s2 *= 1e300;
  sample.mag *= 1e300;
  mekf.Update(sample, kDt);
  ExpectUnitAndFinite(mekf);
  EXPECT_EQ(diagnostics.VerdictOf(Sensor::kMagnetometer), Verdict::kFieldNorm);
  // Initialising from nothing usable gives the identity.
  sample.acc_m_s2.setConstant(NAN);
  mekf.Initialize(sample);
  EXPECT_EQ(AngleBetween(mekf.Orientation(), Eigen::Quaterniond::Identity()), 0.0);
}

TEST(Mekf, ASaturatedGyroscopeIsRejectedAndTheFilterRecovers) {
  Mekf mekf;
  Eigen::Quaterniond truth = kTilted;
  mekf.Initialize(SampleAt(truth));
  // Half a second at 40 rad/s about z, beyond the 2000 deg/s range: the sensor reads its limit.
  const Eigen::Vector3d rate(0, 0, 40);
  for (int step = 0; step < 50; ++step) {
    truth = truth * QuaternionFromRotationVector(kDt * rate);
    ImuSample sample = SampleAt(truth, Eigen::Vector3d(0, 0, 34.9));
    mekf.Update(sample, kDt);
    ExpectUnitAndFinite(mekf);
  }
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kGyroscope, Verdict::kSaturated), 50u);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kAccelerometer, Verdict::kRotating), 50u);
  const double error_after_saturation = AngleBetween(mekf.Orientation(), truth);
  EXPECT_GT(error_after_saturation, 30 * kDeg);  // 40 - 34.9 rad/s for 0.5 s at least
  for (int step = 0; step < 1000; ++step) mekf.Update(SampleAt(truth, step), kDt);
  EXPECT_LT(AngleBetween(mekf.Orientation(), truth), 0.1 * kDeg);
}

TEST(Mekf, ARepeatingMagnetometerIsUsedOncePerNewValue) {
  Mekf mekf;
  mekf.Initialize(SampleAt(kTilted));
  ImuSample sample = SampleAt(kTilted);
  for (int step = 1; step <= 100; ++step) {
    if (step % 5 == 0) sample.mag = SampleAt(kTilted).mag * (1.0 + 1e-6 * step);
    mekf.Update(sample, kDt);
  }
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kMagnetometer, Verdict::kUsed), 20u);
  // The first samples repeat the initialising value.
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kMagnetometer, Verdict::kRepeated), 80u);
  ExpectUnitAndFinite(mekf);
}

TEST(Mekf, JumpingTimestampsSkipOrBoundTheTimeUpdate) {
  MekfOptions options;
  Mekf mekf(options);
  mekf.Initialize(SampleAt(kTilted));
  const ImuSample turning = SampleAt(kTilted, Eigen::Vector3d(0, 0, 0.5));
  const Eigen::Matrix3d before = mekf.OrientationCovariance();
  for (const double dt : {0.0, -0.01, double{NAN}, double{INFINITY}, -double{INFINITY}}) {
    mekf.Update(turning, dt);
    EXPECT_EQ(mekf.Diagnostics().interval, Interval::kInvalid) << dt;
    ExpectUnitAndFinite(mekf);
  }
  EXPECT_EQ(mekf.Diagnostics().Count(Interval::kInvalid), 5u);
  // No time update: the rate was not integrated, and P only shrank with the measurements.
  EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted), 1e-12);
  EXPECT_LT(mekf.OrientationCovariance().trace(), before.trace());
  const double trace = mekf.OrientationCovariance().trace();
  ImuSample no_measurement = turning;
  no_measurement.acc_m_s2.setConstant(NAN);
  no_measurement.has_mag = false;
  mekf.Update(no_measurement, 1e9);
  EXPECT_EQ(mekf.Diagnostics().interval, Interval::kGap);
  EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted), 1e-12);  // not turned by 0.5 rad/s * 1e9 s
  const double p0 = options.initial_std_rad * options.initial_std_rad;
  EXPECT_NEAR(mekf.OrientationCovariance().trace(), trace + 3 * p0, 1e-15);
  ExpectUnitAndFinite(mekf);
}

TEST(Mekf, WhenNothingPassesOnlyTheTimeUpdateRuns) {
  Mekf mekf;
  mekf.Initialize(SampleAt(kTilted));
  const Eigen::Vector3d rate(0.1, 0.2, -0.3);
  auto uncalibrated = [&](int step) {
    ImuSample sample = SampleAt(kTilted, step, rate);
    sample.calibration = {.gyroscope = 3, .accelerometer = 0, .magnetometer = 1};
    return sample;
  };
  for (int step = 0; step < 100; ++step) {
    // Measurements that disagree with the rotation: used, they would pull the estimate back.
    mekf.Update(uncalibrated(step), kDt);
  }
  EXPECT_LT(AngleBetween(mekf.Orientation(), kTilted * QuaternionFromRotationVector(rate)), 1e-12);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kAccelerometer, Verdict::kUncalibrated), 100u);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kMagnetometer, Verdict::kUncalibrated), 100u);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kGyroscope, Verdict::kUsed), 100u);
  EXPECT_EQ(mekf.Diagnostics().uncalibrated_updates, 100u);
  // An unknown status (the sample's default) is no information: the measurements are used.
  mekf.Update(SampleAt(kTilted, 100, rate), kDt);
  EXPECT_EQ(mekf.Diagnostics().VerdictOf(Sensor::kAccelerometer), Verdict::kUsed);
  EXPECT_EQ(mekf.Diagnostics().uncalibrated_updates, 100u);
}

TEST(Mekf, InitializeStartsTheDiagnosticsOver) {
  Mekf mekf;
  mekf.Initialize(SampleAt(kTilted));
  ImuSample sample = SampleAt(kTilted);
  sample.gyr_rad_s.x() = NAN;
  mekf.Update(sample, kDt);
  EXPECT_EQ(mekf.Diagnostics().updates, 1u);
  mekf.Initialize(SampleAt(kTilted));
  EXPECT_EQ(mekf.Diagnostics().updates, 0u);
  EXPECT_EQ(mekf.Diagnostics().Count(Sensor::kGyroscope, Verdict::kNotFinite), 0u);
}

}  // namespace
}  // namespace plexus::orientation
