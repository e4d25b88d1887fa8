#include "orientation/mekf/mekf.h"

#include <algorithm>
#include <cmath>

#include "orientation/attitude/quest.h"
#include "orientation/attitude/triad.h"
#include "orientation/estimation/rotation.h"

namespace plexus::orientation {

namespace {

const Eigen::Vector3d kDownNed = Eigen::Vector3d::UnitZ();

// Folds one 3-axis measurement y = y^(q~) + H eta + r, r ~ N(0, variance I), into the deviation
// estimate eta and its covariance P, both about the same linearisation point: applied one after
// the other, the accelerometer and magnetometer give the paper's stacked update exactly, with two
// 3x3 inversions instead of one 6x6. Joseph form, so that P stays symmetric positive definite.
void Correct(const Eigen::Vector3d& residual, const Eigen::Matrix3d& h, double variance,
             Eigen::Vector3d& eta, Eigen::Matrix3d& p) {
  const Eigen::Vector3d innovation = residual - h * eta;
  const Eigen::Matrix3d s = h * p * h.transpose() + variance * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d gain = p * h.transpose() * s.inverse();
  eta += gain * innovation;
  const Eigen::Matrix3d keep = Eigen::Matrix3d::Identity() - gain * h;
  p = keep * p * keep.transpose() + variance * gain * gain.transpose();
}

}  // namespace

Mekf::Mekf(const MekfOptions& options) : options_(options), plausibility_(options.plausibility) {
  InitializeFrom(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

void Mekf::Initialize(const ImuSample& sample) {
  const bool has_mag = HasMag(sample);
  plausibility_.Reset(sample.gyr_rad_s, sample.mag, has_mag);
  diagnostics_ = MekfDiagnostics{};
  const Eigen::Vector3d mag = has_mag ? sample.mag : Eigen::Vector3d::Zero();
  InitializeFrom(sample.acc_m_s2, mag);
  mean_samples_left_ = std::max(options_.initialization_samples, 1) - 1;
  acc_sum_.setZero();
  mag_sum_.setZero();
  mag_count_ = 0;
  if (mean_samples_left_ > 0) AddToInitialMean(sample);
}

void Mekf::AddToInitialMean(const ImuSample& sample) {
  if (sample.acc_m_s2.allFinite()) acc_sum_ += sample.acc_m_s2;
  if (HasMag(sample) && sample.mag.allFinite()) {
    mag_sum_ += sample.mag;
    ++mag_count_;
  }
}

void Mekf::InitializeFrom(const Eigen::Vector3d& acc, const Eigen::Vector3d& mag) {
  covariance_ned_ =
      options_.initial_std_rad * options_.initial_std_rad * Eigen::Matrix3d::Identity();
  const std::optional<Eigen::Vector3d> up = DirectionOf(acc);
  if (!up) {
    q_ned_sensor_ = EastNorthUpFrom(EarthFrame::kNorthEastDown).conjugate();  // ENU identity
    return;
  }
  const std::optional<Eigen::Vector3d> field = DirectionOf(mag);
  if (field) {
    const double dip = std::isfinite(options_.magnetic_dip_rad)
                           ? options_.magnetic_dip_rad
                           : orientation::FieldDip(*field, *up);
    const Eigen::Vector3d field_ned(std::cos(dip), 0.0, std::sin(dip));
    const std::array<VectorObservation, 2> pairs = {
        VectorObservation{*up, -kDownNed, options_.quest_acc_weight},
        VectorObservation{*field, field_ned, options_.quest_mag_weight}};
    const AttitudeSolution solution = options_.initialization == AttitudeMethod::kQuest
                                          ? SolveQuest(pairs).attitude
                                          : SolveTriad(pairs[0], pairs[1]);
    if (solution.ok()) {
      q_ned_sensor_ = solution.sensor_to_earth;
      field_ned_ = field_ned;
      field_dip_rad_ = dip;
      plausibility_.SetFieldReference(mag.stableNorm(), dip);
      return;
    }
  }
  // Inclination only: the smallest rotation taking the sensor's up to the earth's.
  q_ned_sensor_ = EastNorthUpFrom(EarthFrame::kNorthEastDown).conjugate() *
                  Eigen::Quaterniond::FromTwoVectors(*up, Eigen::Vector3d::UnitZ());
}

bool Mekf::HasMag(const ImuSample& sample) const {
  return options_.use_magnetometer && sample.has_mag;
}

void Mekf::Record(Sensor sensor, Verdict verdict) {
  diagnostics_.verdicts[static_cast<std::size_t>(sensor)] = verdict;
  ++diagnostics_.counts[static_cast<std::size_t>(sensor)][static_cast<std::size_t>(verdict)];
}

void Mekf::TimeUpdate(const Eigen::Vector3d& rate_rad_s, const Eigen::Matrix3d& rate_covariance,
                      double dt_s) {
  q_ned_sensor_ = (q_ned_sensor_ * QuaternionFromRotationVector(dt_s * rate_rad_s)).normalized();
  const Eigen::Matrix3d g = dt_s * q_ned_sensor_.toRotationMatrix();
  covariance_ned_ += g * rate_covariance * g.transpose();
}

void Mekf::Update(const ImuSample& sample, double dt_s) {
  UpdateJudged(sample, dt_s, Judge(sample), std::nullopt);
}

SampleVerdicts Mekf::Judge(const ImuSample& sample) {
  const Verdict gyr = plausibility_.CheckGyroscope(sample.gyr_rad_s, sample.calibration.gyroscope);
  return {.gyroscope = gyr,
          .accelerometer = plausibility_.CheckAccelerometer(sample.acc_m_s2, sample.gyr_rad_s,
                                                            sample.calibration.accelerometer)};
}

void Mekf::UpdateJudged(const ImuSample& sample, double dt_s, const SampleVerdicts& verdicts,
                        const std::optional<RateSubstitute>& substitute) {
  ++diagnostics_.updates;
  if (mean_samples_left_ > 0) {
    AddToInitialMean(sample);
    if (--mean_samples_left_ == 0) {
      InitializeFrom(acc_sum_, mag_count_ > 0 ? Eigen::Vector3d(mag_sum_ / mag_count_)
                                              : Eigen::Vector3d::Zero());
    }
  }

  const Verdict gyr = verdicts.gyroscope;
  Record(Sensor::kGyroscope, gyr);
  diagnostics_.rate_substituted = false;
  Interval interval = Interval::kIntegrated;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    interval = Interval::kInvalid;
  } else if (dt_s > options_.max_interval_s) {
    interval = Interval::kGap;
    covariance_ned_ +=
        options_.initial_std_rad * options_.initial_std_rad * Eigen::Matrix3d::Identity();
  } else if (gyr == Verdict::kUsed) {
    TimeUpdate(sample.gyr_rad_s, options_.gyr_noise_rad_s.cwiseAbs2().asDiagonal(), dt_s);
  } else if (substitute) {
    diagnostics_.rate_substituted = true;
    ++diagnostics_.substituted_rates;
    TimeUpdate(substitute->rate_rad_s,
               substitute->std_rad_s * substitute->std_rad_s * Eigen::Matrix3d::Identity(), dt_s);
  } else {
    const double variance = options_.rejected_gyr_std_rad_s * options_.rejected_gyr_std_rad_s;
    TimeUpdate(Eigen::Vector3d::Zero(), variance * Eigen::Matrix3d::Identity(), dt_s);
  }
  diagnostics_.interval = interval;
  ++diagnostics_.interval_counts[static_cast<std::size_t>(interval)];

  const Eigen::Matrix3d earth_to_sensor = q_ned_sensor_.conjugate().toRotationMatrix();
  const Eigen::Vector3d up_sensor = -(earth_to_sensor * kDownNed);
  const Verdict acc = verdicts.accelerometer;
  Record(Sensor::kAccelerometer, acc);
  const bool had_field_reference = plausibility_.HasFieldReference();
  const Verdict mag = plausibility_.CheckMagnetometer(sample.mag, HasMag(sample), up_sensor,
                                                      sample.calibration.magnetometer);
  Record(Sensor::kMagnetometer, mag);
  if (gyr == Verdict::kUncalibrated || acc == Verdict::kUncalibrated ||
      mag == Verdict::kUncalibrated) {
    ++diagnostics_.uncalibrated_updates;
  }
  if (mag == Verdict::kUsed && !had_field_reference) {
    // The first field after an initialisation without one sets the heading, keeping the
    // estimated inclination; the sample serves for nothing else.
    InitializeFrom(up_sensor, sample.mag);
    return;
  }

  Eigen::Vector3d eta = Eigen::Vector3d::Zero();
  if (acc == Verdict::kUsed) {
    // y_a = -R^bn g^n: H_a = -R~^bn [g^n x].
    const Eigen::Vector3d gravity_ned = options_.plausibility.gravity_m_s2 * kDownNed;
    Correct(sample.acc_m_s2 + earth_to_sensor * gravity_ned,
            -earth_to_sensor * CrossMatrix(gravity_ned),
            options_.acc_noise_m_s2 * options_.acc_noise_m_s2, eta, covariance_ned_);
  }
  if (mag == Verdict::kUsed) {
    // y_m = R^bn m^n (normalised): H_m = R~^bn [m^n x]; heading-only keeps its column for
    // eta's vertical (down) component alone, so the field says nothing about roll and pitch.
    Eigen::Matrix3d h = earth_to_sensor * CrossMatrix(field_ned_);
    if (options_.magnetometer_heading_only) h = h * (kDownNed * kDownNed.transpose());
    Correct(sample.mag / sample.mag.stableNorm() - earth_to_sensor * field_ned_, h,
            options_.mag_noise * options_.mag_noise, eta, covariance_ned_);
  }
  // Relinearise: q~ <- exp(eta/2) q~, eta <- 0; P kept (Kok's J(eta) = I) and made exactly
  // symmetric.
  q_ned_sensor_ = (QuaternionFromRotationVector(eta) * q_ned_sensor_).normalized();
  covariance_ned_ = 0.5 * (covariance_ned_ + covariance_ned_.transpose()).eval();
}

Eigen::Quaterniond Mekf::Orientation() const {
  return ToEastNorthUp(EarthFrame::kNorthEastDown, q_ned_sensor_);
}

Eigen::Matrix3d Mekf::OrientationCovariance() const {
  const Eigen::Matrix3d enu_from_ned =
      EastNorthUpFrom(EarthFrame::kNorthEastDown).toRotationMatrix();
  const Eigen::Matrix3d covariance = enu_from_ned * covariance_ned_ * enu_from_ned.transpose();
  return 0.5 * (covariance + covariance.transpose());  // as symmetric as P itself
}

}  // namespace plexus::orientation
