#include "neck/tilt/tilt_sensor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <plexus/testing/allocation_counter.h>
#include <plexus/testing/captured_log.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "orientation/estimation/rotation.h"
#include "orientation/estimator_component/message_conversion.h"
#include "orientation/mahony_filter/mahony_filter.h"
#include "plexus/testing/component_harness.h"
#include "std/common/random.h"
#include "std/common/test_util.h"

namespace plexus::neck {
namespace {

using std_blocks::test::ExpectedParameter;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kPeriodNs = 10'000'000;  // 100 Hz
constexpr double kPeriodS = 0.01;

Eigen::Quaterniond About(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

// The platform in the base frame (z up, x towards cable 1) at inclination alpha and orientation
// beta, a bend without twist; the base's heading in ENU is arbitrary.
Eigen::Quaterniond SensorAt(double alpha_deg, double beta_deg,
                            const Eigen::Quaterniond& mounting = Eigen::Quaterniond::Identity()) {
  const Eigen::Quaterniond base = About(1.2, Eigen::Vector3d::UnitZ());
  return base * About(beta_deg * kDeg, Eigen::Vector3d::UnitZ()) *
         About(alpha_deg * kDeg, Eigen::Vector3d::UnitY()) *
         About(-beta_deg * kDeg, Eigen::Vector3d::UnitZ()) * mounting;
}

std::uint64_t StampOf(int k) { return 1'000'000'000 + static_cast<std::uint64_t>(k) * kPeriodNs; }

msg::OrientationEstimate EstimateOf(const Eigen::Quaterniond& q, int k) {
  return orientation::MakeEstimate(StampOf(k), q, std::nullopt);
}

double AzimuthErrorDeg(double a_deg, double b_deg) {
  return std::abs(std::remainder(a_deg - b_deg, 360.0));
}

class TiltSensorTest : public ::testing::Test {
 protected:
  TiltSensor& sensor() { return harness_.component<TiltSensor>(); }

  // Feeds the k-th estimate and steps.
  void Feed(const Eigen::Quaterniond& q) {
    harness_.Feed(sensor().estimate(), EstimateOf(q, k_));
    ASSERT_EQ(harness_.Step(static_cast<TimeNs>(StampOf(k_))), StepResult::kOk);
    ++k_;
  }
  double Inclination() { return harness_.Latest(sensor().inclination()).value(); }
  double Orientation() { return harness_.Latest(sensor().orientation()).value(); }
  bool Calibrated() { return harness_.Latest(sensor().calibrated()).value(); }

  testing::ComponentHarness harness_{std::make_unique<TiltSensor>()};
  int k_ = 0;
};

TEST_F(TiltSensorTest, DeclaresWhatTheReadmeLists) {
  std_blocks::test::ExpectParameters(sensor(), {
                                                   {.name = "calibration_samples",
                                                    .type = ParameterType::kInteger,
                                                    .default_value = std::int64_t{500},
                                                    .min = 1,
                                                    .max = 1'000'000},
                                                   {.name = "formula",
                                                    .type = ParameterType::kEnum,
                                                    .default_value = std::string("tip_axis"),
                                                    .choices = {"tip_axis", "paper"}},
                                                   {.name = "sensor_x_azimuth_deg",
                                                    .default_value = 0.0,
                                                    .min = -360.0,
                                                    .max = 360.0,
                                                    .unit = "deg"},
                                                   {.name = "orientation_min_inclination_deg",
                                                    .default_value = 0.5,
                                                    .min = 0.0,
                                                    .max = 90.0,
                                                    .unit = "deg"},
                                                   {.name = "while_calibrating",
                                                    .type = ParameterType::kEnum,
                                                    .default_value = std::string("zero"),
                                                    .choices = {"zero", "silent"}},
                                               });
  EXPECT_EQ(sensor().trigger().input, "estimate");
}

TEST_F(TiltSensorTest, CalibratesOnTheFirstSamplesThenRemovesTheMounting) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "50").ok());
  ASSERT_TRUE(harness_.Start().ok());
  // A sensor 3 deg off on the platform, its estimate noisy at rest: the offsets are eqs. 6-7's
  // recursion over exactly these 50 samples.
  const Eigen::Quaterniond mounting = About(3.0 * kDeg, {2.0, -1.0, 0.0});
  std_blocks::SeededRandom random(7);
  double theta = 0.0, phi = 0.0;
  for (int i = 1; i <= 50; ++i) {
    const Eigen::Quaterniond q =
        SensorAt(0.0, 0.0, mounting) *
        orientation::QuaternionFromRotationVector(
            0.002 * Eigen::Vector3d(random.Normal(), random.Normal(), random.Normal()));
    const PitchRoll measured = PitchRollOf(UpInSensor(q));
    theta = theta / i * (i - 1) + measured.pitch_rad / i;
    phi = phi / i * (i - 1) + measured.roll_rad / i;
    Feed(q);
    EXPECT_EQ(Calibrated(), i == 50) << i;
    if (i < 50) {
      // Before the offsets are known, the pose they will define as zero.
      EXPECT_EQ(Inclination(), 0.0);
      EXPECT_EQ(Orientation(), 0.0);
    }
  }
  EXPECT_NEAR(sensor().offset().pitch_rad, theta, 1e-15);
  EXPECT_NEAR(sensor().offset().roll_rad, phi, 1e-15);
  // The noise of the calibration (0.002 rad per axis over 50 samples) is what remains.
  Feed(SensorAt(0.0, 0.0, mounting));
  EXPECT_LT(Inclination(), 0.05);
  for (const double beta : {10.0, 100.0, 200.0, 330.0}) {
    Feed(SensorAt(20.0, beta, mounting));
    EXPECT_NEAR(Inclination(), 20.0, 0.05) << beta;
    EXPECT_LT(AzimuthErrorDeg(Orientation(), beta), 0.15) << beta;
    EXPECT_TRUE(Calibrated());
  }
  EXPECT_EQ(harness_.Written(sensor().calibrated()), 55u);
}

TEST_F(TiltSensorTest, SilentWhileCalibratingWritesOnlyTheFlag) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "3").ok());
  ASSERT_TRUE(harness_.Set("while_calibrating", "silent").ok());
  ASSERT_TRUE(harness_.Start().ok());
  Feed(SensorAt(0.0, 0.0));
  Feed(SensorAt(0.0, 0.0));
  EXPECT_EQ(harness_.Written(sensor().inclination()), 0u);
  EXPECT_EQ(harness_.Written(sensor().orientation()), 0u);
  EXPECT_FALSE(Calibrated());
  EXPECT_EQ(harness_.Latest(sensor().calibrated()).header().stamp_ns(), StampOf(1));
  Feed(SensorAt(0.0, 0.0));
  EXPECT_TRUE(Calibrated());
  EXPECT_EQ(harness_.Written(sensor().inclination()), 1u);
  EXPECT_EQ(harness_.Latest(sensor().inclination()).header().stamp_ns(), StampOf(2));
}

TEST_F(TiltSensorTest, AtZeroTiltTheOrientationHoldsItsLastValueAndIsNeverNaN) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "1").ok());
  ASSERT_TRUE(harness_.Start().ok());
  Feed(SensorAt(0.0, 0.0));
  // Straight from the start: 0.
  Feed(SensorAt(0.0, 0.0));
  EXPECT_EQ(Inclination(), 0.0);
  EXPECT_EQ(Orientation(), 0.0);
  Feed(SensorAt(10.0, 120.0));
  EXPECT_NEAR(Orientation(), 120.0, 1e-9);
  // Back to straight, and a lean below orientation_min_inclination_deg elsewhere: held.
  Feed(SensorAt(0.0, 0.0));
  EXPECT_NEAR(Inclination(), 0.0, 1e-9);
  EXPECT_NEAR(Orientation(), 120.0, 1e-9);
  Feed(SensorAt(0.3, 300.0));
  EXPECT_NEAR(Orientation(), 120.0, 1e-9);
  Feed(SensorAt(0.6, 300.0));
  EXPECT_NEAR(Orientation(), 300.0, 1e-9);
}

TEST_F(TiltSensorTest, ThePapersFormulaToo) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "1").ok());
  ASSERT_TRUE(harness_.Set("formula", "paper").ok());
  ASSERT_TRUE(harness_.Start().ok());
  Feed(SensorAt(0.0, 0.0));
  Feed(SensorAt(0.0, 0.0));
  EXPECT_EQ(Orientation(), 0.0);
  EXPECT_NEAR(Inclination(), 0.0, 1e-6);
  // At 40 deg and beta 45 the paper's orientation is skewed (README.md: 7.6 deg at most).
  Feed(SensorAt(40.0, 45.0));
  EXPECT_NEAR(Inclination(), 40.0, 1e-9);
  EXPECT_NEAR(Orientation(), 45.0 + 7.6, 0.1);
  Feed(SensorAt(40.0, 225.0));
  EXPECT_NEAR(Orientation(), 225.0 + 7.6, 0.1);
}

TEST_F(TiltSensorTest, TheSensorsAzimuthTurnsTheOrientation) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "1").ok());
  ASSERT_TRUE(harness_.Set("sensor_x_azimuth_deg", "-90").ok());
  ASSERT_TRUE(harness_.Start().ok());
  // The sensor's x axis 90 deg clockwise of cable 1: a lean along it is at 270 deg.
  const Eigen::Quaterniond mounting = About(-90.0 * kDeg, Eigen::Vector3d::UnitZ());
  Feed(SensorAt(0.0, 0.0, mounting));
  Feed(SensorAt(15.0, 270.0, mounting));
  EXPECT_NEAR(Orientation(), 270.0, 1e-9);
  Feed(SensorAt(15.0, 30.0, mounting));
  EXPECT_NEAR(Orientation(), 30.0, 1e-9);
}

TEST_F(TiltSensorTest, RecalibrateStartsOver) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "2").ok());
  ASSERT_TRUE(harness_.Start().ok());
  Feed(SensorAt(0.0, 0.0));
  Feed(SensorAt(0.0, 0.0));
  Feed(SensorAt(10.0, 0.0));
  EXPECT_NEAR(Inclination(), 10.0, 1e-9);
  // A false changes nothing; a true makes the next two estimates the new zero.
  msg::Flag flag;
  harness_.Feed(sensor().recalibrate(), flag);
  Feed(SensorAt(10.0, 0.0));
  EXPECT_TRUE(Calibrated());
  flag.value(true);
  harness_.Feed(sensor().recalibrate(), flag);
  Feed(SensorAt(10.0, 0.0));
  EXPECT_FALSE(Calibrated());
  Feed(SensorAt(10.0, 0.0));
  EXPECT_TRUE(Calibrated());
  EXPECT_NEAR(Inclination(), 0.0, 1e-9);
  Feed(SensorAt(0.0, 0.0));
  EXPECT_NEAR(Inclination(), 10.0, 1e-9);
}

TEST_F(TiltSensorTest, IgnoresAnEstimateThatIsNotARotation) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "1").ok());
  ASSERT_TRUE(harness_.Start().ok());
  testing::CapturedLog log;
  Feed(SensorAt(0.0, 0.0));
  Feed(SensorAt(5.0, 0.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Quaterniond& bad :
       {Eigen::Quaterniond(nan, 0, 0, 0), Eigen::Quaterniond(2, 0, 0, 0)}) {
    Feed(bad);
  }
  EXPECT_EQ(sensor().invalid(), 2u);
  EXPECT_EQ(harness_.Written(sensor().inclination()), 2u);
  EXPECT_NEAR(Inclination(), 5.0, 1e-9);
  EXPECT_THAT(log.Lines(), ::testing::Contains(HasSubstr("is not a unit quaternion")));
}

TEST_F(TiltSensorTest, StepAllocatesNothing) {
  ASSERT_TRUE(harness_.Set("calibration_samples", "20").ok());
  ASSERT_TRUE(harness_.Start().ok());
  // The process' first log line sets up the log service once (a host has done so before any
  // step): a first calibration logs it, then the counted steps calibrate (and log) again.
  for (int k = 0; k < 20; ++k) Feed(SensorAt(0.0, 0.0));
  harness_.Deactivate();
  ASSERT_TRUE(harness_.Activate().ok());
  std::uint64_t allocations = 0;
  msg::Flag recalibrate;
  recalibrate.value(true);
  for (int k = 0; k < 100; ++k) {
    harness_.Feed(sensor().estimate(), EstimateOf(SensorAt(0.2 * k, 7.0 * k), k_ + k));
    if (k == 60) harness_.Feed(sensor().recalibrate(), recalibrate);
    const plexus::testing::AllocationScope scope;
    EXPECT_EQ(harness_.Step(static_cast<TimeNs>(StampOf(k_ + k))), StepResult::kOk);
    allocations += scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(Calibrated());
}

// The neck behind orientation/Mahony: calibrated straight for 5 s, bent to (alpha, beta) along a
// smoothstep path of 2 s, held `hold_s`; the IMU noise-free but for a constant gyroscope bias, a
// sensor 3 deg off on the platform, the field 18 uT north and 45 uT down.
struct EndToEnd {
  double inclination_deg;
  double orientation_deg;
};

EndToEnd RunBehindMahony(const std::string& variant, double alpha_deg, double beta_deg,
                         const Eigen::Vector3d& gyro_bias_rad_s, double hold_s) {
  testing::ComponentHarness mahony(std::make_unique<orientation::MahonyComponent>());
  EXPECT_TRUE(mahony.Set("variant", variant).ok());
  testing::ComponentHarness tilt(std::make_unique<TiltSensor>());
  EXPECT_TRUE(mahony.Start().ok());
  EXPECT_TRUE(tilt.Start().ok());
  auto& filter = mahony.component<orientation::MahonyComponent>();
  auto& sensor = tilt.component<TiltSensor>();
  const Eigen::Quaterniond mounting = About(3.0 * kDeg, {2.0, -1.0, 0.0});
  const Eigen::Vector3d field_enu(0.0, 18.0, -45.0);
  const int calibration = 500, bend = 200, hold = static_cast<int>(hold_s / kPeriodS);
  Eigen::Quaterniond previous = SensorAt(0.0, 0.0, mounting);
  for (int k = 0; k < calibration + bend + hold; ++k) {
    const double s = std::clamp(static_cast<double>(k - calibration) / bend, 0.0, 1.0);
    const Eigen::Quaterniond q = SensorAt(alpha_deg * s * s * (3.0 - 2.0 * s), beta_deg, mounting);
    msg::ImuSample sample;
    sample.header().stamp_ns(StampOf(k));
    sample.angular_velocity(orientation::ToMessage(
        orientation::RotationVectorFromQuaternion(previous.conjugate() * q) / kPeriodS +
        gyro_bias_rad_s));
    sample.specific_force(orientation::ToMessage(q.conjugate() * Eigen::Vector3d(0, 0, 9.81)));
    sample.magnetic_field(orientation::ToMessage(q.conjugate() * field_enu));
    sample.magnetic_field_new(true);
    previous = q;
    mahony.Feed(filter.imu(), sample);
    EXPECT_EQ(mahony.Step(static_cast<TimeNs>(StampOf(k))), StepResult::kOk);
    tilt.Feed(sensor.estimate(), mahony.Latest(filter.estimate()));
    EXPECT_EQ(tilt.Step(static_cast<TimeNs>(StampOf(k))), StepResult::kOk);
  }
  EXPECT_TRUE(tilt.Latest(sensor.calibrated()).value());
  return {tilt.Latest(sensor.inclination()).value(), tilt.Latest(sensor.orientation()).value()};
}

TEST(TiltSensorEndToEnd, BehindMahonyTheAnglesAreWithinTheBiasBound) {
  // A bias b about a horizontal axis holds a proportional filter off by b / kp (rad); the
  // calibration and the measurement may each carry it, so the inclination is within 2 b / kp
  // and the orientation within that over sin(alpha).
  const Eigen::Vector3d bias = Eigen::Vector3d(0.5, -0.3, 0.2) * kDeg;
  for (const auto& [variant, kp] : {std::pair{"standard", 0.74}, std::pair{"sparkfun", 10.0}}) {
    const double bound_deg = 2.0 * bias.norm() / kp / kDeg;
    for (const auto& [alpha, beta] : {std::pair{10.0, 45.0}, std::pair{25.0, 160.0},
                                      std::pair{40.0, 250.0}, std::pair{20.0, 330.0}}) {
      SCOPED_TRACE(::testing::Message() << variant << " alpha " << alpha << " beta " << beta);
      const EndToEnd got = RunBehindMahony(variant, alpha, beta, bias, 3.0);
      EXPECT_NEAR(got.inclination_deg, alpha, bound_deg);
      EXPECT_LT(AzimuthErrorDeg(got.orientation_deg, beta), bound_deg / std::sin(alpha * kDeg));
    }
  }
  // The zero-gyroscope variant never sees the bias: its error is the bend's lag, at most the
  // peak rate (1.5 alpha / 2 s on the smoothstep) over the slowest rate of its correction (the
  // heading's, kp cos^2(dip) / 2 = 0.71 / s at the field's 68 deg), decayed by exp(-0.71 t) over
  // the hold: after 15 s, within 1.5 alpha / 2 / 0.71 exp(-0.71 15) (1e-3 deg at 40 deg).
  constexpr double kSlowest = 0.71;
  const double hold_s = 15.0;
  for (const auto& [alpha, beta] : {std::pair{10.0, 45.0}, std::pair{40.0, 250.0}}) {
    SCOPED_TRACE(::testing::Message() << "zero gyro alpha " << alpha << " beta " << beta);
    const double bound_deg = 1.5 * alpha / 2.0 / kSlowest * std::exp(-kSlowest * hold_s);
    const EndToEnd got = RunBehindMahony("sparkfun_zero_gyro", alpha, beta, bias, hold_s);
    EXPECT_NEAR(got.inclination_deg, alpha, bound_deg);
    EXPECT_LT(AzimuthErrorDeg(got.orientation_deg, beta), bound_deg / std::sin(alpha * kDeg));
  }
}

}  // namespace
}  // namespace plexus::neck
