// File: neck/tilt/tilt.h
//
// The soft neck's inclination (tilt) alpha and orientation beta from the orientation of the IMU
// on its mobile platform, after the paper's section 5 ("Test bench for evaluation of a soft
// robotic link"): pitch and roll as SparkFun's library gives them, their offsets as the mean of
// the first samples (eqs. 6-9), and the conversion of eqs. 10-15, with the atan2 form on the
// platform's up axis that the README shows to be exact in every quadrant. Eigen only, nothing of
// Plexus; nothing here allocates.
//
// Frames: the neck's base frame has z up and x towards cable 1; beta is the azimuth, counter-
// clockwise seen from above, of the direction the platform leans to (where its up axis points);
// alpha is the angle of that axis from the vertical. The platform's rotation for (alpha, beta) is
// Rz(beta) Ry(alpha) Rz(-beta): a bend without twist.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace plexus::neck {

// SparkFun's Tait-Bryan pitch and roll (yaw, then pitch, then roll; in its z-down words pitch is
// positive with the sensor's x axis below the horizon, roll positive with its y axis above it).
struct PitchRoll {
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

// Earth's up in the sensor frame, the third row of the sensor-to-earth matrix of an orientation
// whose earth frame has z up (the estimators' East-North-Up; SparkFun's North-West-Up): neither
// it nor anything below depends on the heading.
Eigen::Vector3d UpInSensor(const Eigen::Quaterniond& sensor_to_earth);

// pitch = -asin(u_x), roll = atan2(u_y, u_z) for the unit up direction u in the sensor frame:
// SparkFun's -asin(2(q1 q3 - q0 q2)) and atan2(2(q0 q1 + q2 q3), q0^2 - q1^2 - q2^2 + q3^2).
PitchRoll PitchRollOf(const Eigen::Vector3d& up_in_sensor);
// Its inverse: u = (-sin pitch, cos pitch sin roll, cos pitch cos roll).
Eigen::Vector3d UpFrom(const PitchRoll& angles);

// Eqs. 6-7: the recursive mean of pitch and roll, x_i = x_(i-1) (i - 1) / i + x / i.
class PitchRollMean {
 public:
  void Reset() { *this = PitchRollMean(); }
  void Add(const PitchRoll& sample);
  long count() const { return count_; }
  const PitchRoll& mean() const { return mean_; }

 private:
  long count_ = 0;
  PitchRoll mean_;
};

// Inclination in [0, pi] and orientation in [0, 2 pi); no orientation where the direction of
// the lean is undefined (no tilt at all).
struct NeckAngles {
  double inclination_rad = 0.0;
  std::optional<double> orientation_rad;
};

// The default conversion. The mounting: the least rotation M that takes the up direction of the
// offsets (UpFrom(offset), the platform at rest) to the sensor's z axis, so that u_p = M u is up
// in the platform's frame; then alpha = atan2(hypot(u_p,x, u_p,y), u_p,z) and
// beta = atan2(-u_p,y, -u_p,x) + sensor_x_azimuth, the azimuth of the sensor's x axis from
// cable 1 (counter-clockwise seen from above).
class TipAxisConversion {
 public:
  TipAxisConversion(const PitchRoll& offset, double sensor_x_azimuth_rad);
  NeckAngles operator()(const Eigen::Vector3d& up_in_sensor) const;

 private:
  Eigen::Quaterniond sensor_to_platform_;
  double sensor_x_azimuth_rad_;
};

// The paper's conversion as its lab computed it: pitch and roll less their offsets (eqs. 8-9),
// alpha by eq. 13's arccosine, beta by eq. 15's arccosine in [0, pi], mirrored to 2 pi - x
// where roll >= 0 (the lab's two mirrors), plus sensor_x_azimuth. For reproduction: it loses
// digits near zero tilt, and its beta is off by up to atan(1/sqrt(cos alpha)) -
// atan(sqrt(cos alpha)) (README.md).
NeckAngles PaperConversion(const PitchRoll& measured, const PitchRoll& offset,
                           double sensor_x_azimuth_rad);

// `angle_rad` in [0, 2 pi).
double WrapToFullTurn(double angle_rad);

}  // namespace plexus::neck
