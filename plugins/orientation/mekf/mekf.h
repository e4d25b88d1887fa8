// File: orientation/mekf/mekf.h
//
// The hand paper's orientation estimator: the multiplicative EKF of Kok, Hol and Schoen 2017 (the
// EKF with orientation deviation states, which the paper cites as p. 39 ff.) for one 9-axis sensor.
// The state is the orientation deviation eta (a rotation vector in the earth frame, applied on the
// left) about a linearisation point q~: q = exp(eta/2) * q~. Each update runs
//   - the time update with the gyroscope: q~ <- q~ * exp(T/2 w), P <- P + G Sigma_w G^T, G = T R~;
//   - the measurement updates with the accelerometer and the magnetometer, each only if the
//     plausibility checks (plausibility.h) pass it;
//   - the relinearisation: q~ <- exp(eta/2) * q~, eta <- 0 (Kok's J = I).
// It starts from QUEST (or TRIAD) on one sample or on the mean of the first samples.
//
// Frames: the paper's earth frame is North-East-Down, with gravity g^n = (0, 0, 9.81) (pointing
// down) and the accelerometer measuring the specific force y_a = -R^bn g^n (+9.81 along the
// sensor axis that points up, as imu_sample.h says), the field m^n = (cos dip, 0, sin dip). The
// filter runs in it, and reports East-North-Up like every estimator here. README.md, "MEKF",
// says why the choices the paper leaves open were made.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

#include "orientation/estimation/estimator.h"
#include "orientation/mekf/plausibility.h"

namespace plexus::orientation {

enum class AttitudeMethod { kQuest, kTriad };

struct MekfOptions {
  // Noise standard deviations: Sigma_w = diag(gyr_noise_rad_s)^2 about the sensor's axes,
  // Sigma_a = acc_noise_m_s2^2 I, Sigma_m = mag_noise^2 I (the field normalised to 1). They lump
  // sensor noise and model error (gyroscope bias, linear acceleration, field disturbance);
  // README.md, "MEKF", gives the reasons for the defaults.
  Eigen::Vector3d gyr_noise_rad_s = Eigen::Vector3d::Constant(0.05);
  double acc_noise_m_s2 = 0.5;
  double mag_noise = 0.05;
  // P_0 = initial_std_rad^2 I.
  double initial_std_rad = 10.0 * std::numbers::pi / 180.0;
  // The rate of an interval whose gyroscope sample was rejected is taken as zero (the paper), and
  // known to this standard deviation per axis only.
  double rejected_gyr_std_rad_s = 5.0;
  // An interval longer than this is a gap: the gyroscope is not integrated across it and P grows
  // by P_0, since the orientation may have changed by anything.
  double max_interval_s = 0.5;

  // 9D: the magnetometer sets and corrects the heading. 6D: it is never used (heading 0 at the
  // start, then the gyroscope's), whatever the samples hold.
  bool use_magnetometer = true;
  // The paper's update lets the field correct all three angles, so a disturbed field (steel,
  // motors, valves) tilts the inclination too. Heading-only restricts the magnetometer's
  // measurement model to rotations about the vertical (README.md, "MEKF": measured on BROAD).
  bool magnetometer_heading_only = false;

  AttitudeMethod initialization = AttitudeMethod::kQuest;
  // Initialise from the mean of this many samples (the first and the next ones, which must be at
  // rest); 1 initialises from the first sample alone.
  int initialization_samples = 1;
  // QUEST's weights of the accelerometer and magnetometer directions.
  double quest_acc_weight = 0.9;
  double quest_mag_weight = 0.1;
  // The field's dip (rad, positive below the horizon); NaN: measured at initialisation.
  double magnetic_dip_rad = std::numeric_limits<double>::quiet_NaN();

  PlausibilityOptions plausibility;
};

enum class Sensor : std::uint8_t { kGyroscope, kAccelerometer, kMagnetometer };
inline constexpr std::size_t kSensorCount = 3;

enum class Interval : std::uint8_t {
  kIntegrated,  // the time update ran
  kInvalid,     // not positive or not finite: no time update
  kGap,         // longer than max_interval_s
};
inline constexpr std::size_t kIntervalCount = 3;

// Criteria (1)-(4)'s verdicts on one sample's gyroscope and accelerometer (Mekf::Judge).
struct SampleVerdicts {
  Verdict gyroscope = Verdict::kUsed;
  Verdict accelerometer = Verdict::kUsed;
};

// The rate a filter of several sensors integrates for a sensor whose gyroscope was rejected
// (finger_mekf.h): another sensor's, in this sensor's frame, known to std_rad_s per axis.
struct RateSubstitute {
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();
  double std_rad_s = 0.0;
};

// Which measurements the last update used and why it rejected the others, and how often each
// verdict came since Initialize. Plain data, for a diagnostics message.
struct MekfDiagnostics {
  std::array<Verdict, kSensorCount> verdicts{Verdict::kNoValue, Verdict::kNoValue,
                                             Verdict::kNoValue};
  Interval interval = Interval::kIntegrated;
  // counts[sensor][verdict], interval_counts[interval].
  std::array<std::array<std::uint64_t, kVerdictCount>, kSensorCount> counts{};
  std::array<std::uint64_t, kIntervalCount> interval_counts{};
  std::uint64_t updates = 0;
  // Updates in which a calibration status refused at least one measurement (criterion (1) is
  // the one criterion that judges every sensor).
  std::uint64_t uncalibrated_updates = 0;
  // Whether the last time update integrated a RateSubstitute, and in how many updates one was.
  bool rate_substituted = false;
  std::uint64_t substituted_rates = 0;

  Verdict VerdictOf(Sensor sensor) const { return verdicts[static_cast<std::size_t>(sensor)]; }
  std::uint64_t Count(Sensor sensor, Verdict verdict) const {
    return counts[static_cast<std::size_t>(sensor)][static_cast<std::size_t>(verdict)];
  }
  std::uint64_t Count(Interval kind) const {
    return interval_counts[static_cast<std::size_t>(kind)];
  }
};

class Mekf final : public OrientationEstimator {
 public:
  explicit Mekf(const MekfOptions& options = {});

  // Starts over: QUEST (or TRIAD) on the sample's accelerometer and magnetometer directions, the
  // dip measured between them unless given. Without a usable field: inclination only, heading 0,
  // and the first usable field later sets the heading. Without a usable accelerometer: the
  // identity. P = P_0; diagnostics and plausibility references start over.
  void Initialize(const ImuSample& sample) override;
  void Update(const ImuSample& sample, double dt_s) override;
  Eigen::Quaterniond Orientation() const override;

  // Update in two halves, for a filter that judges several sensors together (finger_mekf.h):
  // Judge gives criteria (1)-(4)'s verdicts on the gyroscope and the accelerometer, remembering
  // the rate for the next spike check as Update does; UpdateJudged is the rest of Update with
  // those verdicts, as a criterion across sensors may have changed them. A rejected gyroscope's
  // interval integrates `substitute` when given, else a zero rate known to
  // rejected_gyr_std_rad_s (the paper). Update(s, dt) is UpdateJudged(s, dt, Judge(s), {}).
  SampleVerdicts Judge(const ImuSample& sample);
  void UpdateJudged(const ImuSample& sample, double dt_s, const SampleVerdicts& verdicts,
                    const std::optional<RateSubstitute>& substitute);

  // The covariance of the orientation error (rad^2), as a rotation vector in the earth frame
  // (East-North-Up), applied on the left.
  Eigen::Matrix3d OrientationCovariance() const;
  const MekfDiagnostics& Diagnostics() const { return diagnostics_; }
  // The magnetic reference: dip (rad, positive below the horizon) and norm, once a field was seen.
  bool HasFieldReference() const { return plausibility_.HasFieldReference(); }
  double FieldDip() const { return field_dip_rad_; }

 private:
  // Starts from an up direction and a field in the sensor frame (either may have no direction).
  void InitializeFrom(const Eigen::Vector3d& acc, const Eigen::Vector3d& mag);
  void AddToInitialMean(const ImuSample& sample);
  // Whether the sample's field is one to use: it has one, and the filter is 9D.
  bool HasMag(const ImuSample& sample) const;
  void TimeUpdate(const Eigen::Vector3d& rate_rad_s, const Eigen::Matrix3d& rate_covariance,
                  double dt_s);
  void Record(Sensor sensor, Verdict verdict);

  MekfOptions options_;
  PlausibilityCheck plausibility_;
  // The linearisation point, sensor to North-East-Down, and the deviation's covariance there.
  Eigen::Quaterniond q_ned_sensor_ = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d covariance_ned_;
  Eigen::Vector3d field_ned_ = Eigen::Vector3d::UnitX();
  double field_dip_rad_ = 0.0;
  // The mean of the first samples, while initialization_samples are being collected.
  int mean_samples_left_ = 0;
  Eigen::Vector3d acc_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_sum_ = Eigen::Vector3d::Zero();
  int mag_count_ = 0;
  MekfDiagnostics diagnostics_;
};

}  // namespace plexus::orientation
