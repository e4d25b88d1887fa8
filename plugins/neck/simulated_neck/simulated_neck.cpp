#include "neck/simulated_neck/simulated_neck.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "orientation/estimator_component/message_conversion.h"
#include "std/common/checks.h"

namespace plexus::neck {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadiansPerDegree = kPi / 180.0;
constexpr double kGravity = 9.80665;  // m/s^2, standard gravity
constexpr double kGiga = 1e9;

msg::Scalar ScalarOf(double value) {
  msg::Scalar sample;
  sample.value(value);
  return sample;
}

Eigen::Vector3d VectorOf(const std::vector<double>& values) {
  return {values[0], values[1], values[2]};
}

// The payload's gravity moment per radian of bend, over m g: L f(a) + h sin(a)/a, with
// f(a) = (sin a - a cos a) / a^3 (the derivative of the tip's height L sin(a) / a, over a) and
// the series of both quotients near 0, from one sine and cosine.
double GravityArm(double angle, double length, double height) {
  if (angle < 1e-4) {
    const double a2 = angle * angle;
    return length * (1.0 / 3.0 - a2 / 30.0) + height * (1.0 - a2 / 6.0);
  }
  const double sin_a = std::sin(angle), cos_a = std::cos(angle), inverse = 1.0 / angle;
  const double arc = angle < 1e-3 ? 1.0 / 3.0 - angle * angle / 30.0
                                  : (sin_a - angle * cos_a) * (inverse * inverse * inverse);
  return length * arc + height * sin_a * inverse;
}

}  // namespace

SimulatedNeck::SimulatedNeck()
    : payload_(
          DeclareReal("payload", {.default_value = 500.0,
                                  .min = 0.0,
                                  .max = 1000.0,
                                  .unit = "g",
                                  .runtime_changeable = true,
                                  .doc = "mass placed on the platform (the paper's 0-1000 g)"})),
      platform_mass_(DeclareReal(
          "platform_mass", {.default_value = 0.05,
                            .min = 0.0,
                            .max = 1.0,
                            .unit = "kg",
                            .doc = "the printed platform with the IMU board, always carried"})),
      payload_height_(DeclareReal(
          "payload_height", {.default_value = 0.0,
                             .min = 0.0,
                             .max = 0.2,
                             .unit = "m",
                             .doc = "height of the payload's centre of mass above the platform"})),
      payload_gyration_radius_(DeclareReal(
          "payload_gyration_radius",
          {.default_value = 0.02,
           .min = 0.0,
           .max = 0.2,
           .unit = "m",
           .doc = "radius of gyration of payload and platform about a horizontal axis"})),
      wire_diameter_(DeclareReal("wire_diameter", {.default_value = 0.0025,
                                                   .min = 1e-4,
                                                   .max = 0.02,
                                                   .unit = "m",
                                                   .doc = "spring wire diameter d (Table 1)"})),
      coil_diameter_(DeclareReal("coil_diameter", {.default_value = 0.03,
                                                   .min = 1e-3,
                                                   .max = 0.2,
                                                   .unit = "m",
                                                   .doc = "spring helix diameter D (Table 1)"})),
      active_coils_(DeclareReal(
          "active_coils",
          {.default_value = 12.0, .min = 1.0, .max = 200.0, .doc = "active coils N_a (Table 1)"})),
      elastic_modulus_(
          DeclareReal("elastic_modulus", {.default_value = 200.0,
                                          .min = 1.0,
                                          .max = 1000.0,
                                          .unit = "GPa",
                                          .doc = "E of the spring wire (Table 1, A228 steel)"})),
      shear_modulus_(
          DeclareReal("shear_modulus", {.default_value = 80.0,
                                        .min = 1.0,
                                        .max = 1000.0,
                                        .unit = "GPa",
                                        .doc = "G of the spring wire (Table 1, A228 steel)"})),
      cable_stiffness_(DeclareReal(
          "cable_stiffness",
          {.default_value = 98.0,
           .min = 1.0,
           .max = 1e7,
           .unit = "N/m",
           .doc = "stiffness of each cable with its routing and winch, lumped (identified from "
                  "eq. 17's gain, not measured)"})),
      damping_(DeclareReal("damping", {.default_value = 0.014,
                                       .min = 0.0,
                                       .max = 10.0,
                                       .unit = "N m s/rad",
                                       .doc = "viscous damping of the bend at zero inclination"})),
      friction_angle_(DeclareReal(
          "friction_angle",
          {.default_value = 5.0,
           .min = 0.1,
           .max = 1000.0,
           .unit = "deg",
           .doc = "inclination at which coil friction has doubled the damping (it grows "
                  "linearly with the bend)"})),
      imu_rate_(DeclareReal("imu_rate", {.default_value = 200.0,
                                         .min = 1.0,
                                         .max = 1000.0,
                                         .unit = "Hz",
                                         .doc = "accelerometer and gyroscope output rate"})),
      magnetometer_rate_(
          DeclareReal("magnetometer_rate", {.default_value = 100.0,
                                            .min = 1.0,
                                            .max = 1000.0,
                                            .unit = "Hz",
                                            .doc = "magnetometer (AK8963) output rate"})),
      imu_height_(DeclareReal("imu_height",
                              {.default_value = 0.01,
                               .min = 0.0,
                               .max = 0.2,
                               .unit = "m",
                               .doc = "height of the IMU above the platform centre, on its axis"})),
      gyro_noise_density_(DeclareReal(
          "gyro_noise_density", {.default_value = 0.01,
                                 .min = 0.0,
                                 .unit = "deg/s/sqrt(Hz)",
                                 .doc = "gyroscope rate noise density (MPU-9250 datasheet)"})),
      accel_noise_density_(DeclareReal(
          "accel_noise_density", {.default_value = 300.0,
                                  .min = 0.0,
                                  .unit = "ug/sqrt(Hz)",
                                  .doc = "accelerometer noise density (MPU-9250 datasheet)"})),
      noise_bandwidth_(DeclareReal("noise_bandwidth",
                                   {.default_value = 41.0,
                                    .min = 1.0,
                                    .max = 1000.0,
                                    .unit = "Hz",
                                    .doc = "low-pass bandwidth of both (the lab's DLPF setting)"})),
      gyro_bias_(DeclareRealArray(
          "gyro_bias",
          {.default_value = std::vector<double>{0.3, -0.2, 0.1},
           .min = -250.0,
           .max = 250.0,
           .min_size = 3,
           .max_size = 3,
           .unit = "deg/s",
           .doc = "gyroscope zero-rate offset left after start-up calibration, x y z"})),
      magnetometer_noise_(
          DeclareReal("magnetometer_noise", {.default_value = 0.3,
                                             .min = 0.0,
                                             .unit = "uT",
                                             .doc = "standard deviation of each field axis"})),
      hard_iron_(DeclareRealArray(
          "hard_iron",
          {.default_value = std::vector<double>{63.323, 4.953, -45.166},
           .min_size = 3,
           .max_size = 3,
           .unit = "uT",
           .doc = "hard-iron offset added to the field, x y z of the sensor frame (the paper's "
                  "calibrated magnetometer biases, sec. 5.2)"})),
      earth_field_(DeclareRealArray(
          "earth_field", {.default_value = std::vector<double>{0.28, 25.5, -36.5},
                          .min_size = 3,
                          .max_size = 3,
                          .unit = "uT",
                          .doc = "Earth's magnetic field, East-North-Up (about Madrid's)"})),
      base_heading_(DeclareReal("base_heading",
                                {.default_value = 0.0,
                                 .min = -180.0,
                                 .max = 180.0,
                                 .unit = "deg",
                                 .doc = "angle of the base x axis from East, counter-clockwise"})),
      noise_seed_(DeclareInteger(
          "noise_seed", {.default_value = 0,
                         .min = 0,
                         .doc = "added to the run's seed for the IMU noise: two necks of one "
                                "graph differ"})),
      imu_silent_at_(DeclareReal("imu_silent_at",
                                 {.default_value = std::numeric_limits<double>::infinity(),
                                  .min = 0.0,
                                  .allow_infinite = true,
                                  .unit = "s",
                                  .doc = "the IMU stops sending at this time after the first step "
                                         "(a cut cable, a hung board); inf: never"})),
      imu_silent_for_(
          DeclareReal("imu_silent_for", {.default_value = std::numeric_limits<double>::infinity(),
                                         .min = 0.0,
                                         .allow_infinite = true,
                                         .unit = "s",
                                         .doc = "how long it stays silent; inf: for good"})),
      max_substep_(DeclareReal("max_substep",
                               {.default_value = 2.5e-4,
                                .min = 1e-6,
                                .max = 0.01,
                                .unit = "s",
                                .doc = "longest integration step inside one component step"})),
      motor1_(DeclareInput<msg::Scalar>(
          "motor1", {.doc = "motor 1 output-shaft angle, deg (winding in is positive)",
                     .direct_feedthrough = false})),
      motor2_(DeclareInput<msg::Scalar>(
          "motor2", {.doc = "motor 2 output-shaft angle, deg", .direct_feedthrough = false})),
      motor3_(DeclareInput<msg::Scalar>(
          "motor3", {.doc = "motor 3 output-shaft angle, deg", .direct_feedthrough = false})),
      inclination_(
          DeclareOutput<msg::Scalar>("inclination", {.doc = "true tip inclination alpha, deg"})),
      orientation_(DeclareOutput<msg::Scalar>(
          "orientation",
          {.doc = "true tip orientation beta, deg in [0, 360), counter-clockwise from cable 1"})),
      imu_(DeclareOutput<msg::ImuSample>(
          "imu", {.doc = "MPU-9250 at the tip, its accelerometer/gyroscope axes (x toward cable "
                         "1, z up at rest), SI units and uT, with noise, bias and hard iron; at "
                         "imu_rate"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

Status SimulatedNeck::CheckParameters() const {
  PLEXUS_RETURN_IF_ERROR(NeckGeometryComponent::CheckParameters());
  if (wire_diameter_ >= coil_diameter_) {
    return std_blocks::RequireLess("wire_diameter", wire_diameter_, "coil_diameter",
                                   coil_diameter_);
  }
  // The heaviest payload must leave the spring longer than its solid height (N_a + 2) d.
  const double solid = (active_coils_ + 2.0) * wire_diameter_;
  const double compressed =
      geometry().spine_length - (1.0 + platform_mass_) * kGravity / SpringOf().axial_stiffness;
  if (compressed <= solid) {
    return Status::InvalidArgument(
        "spine_length (" + FormatParameterValue(geometry().spine_length) +
        " m) is too short for this spring: 1000 g of payload would compress it to its solid "
        "height (" +
        FormatParameterValue(solid) + " m)");
  }
  return Status::Ok();
}

SimulatedNeck::Spring SimulatedNeck::SpringOf() const {
  const double d = wire_diameter_, coil = coil_diameter_;
  const double e = elastic_modulus_ * kGiga, g = shear_modulus_ * kGiga;
  const double d4 = d * d * d * d;
  // Eq. 3 (Timoshenko's bending rigidity of a helical spring, with the coil radius D/2):
  // beta_0 = 2 E G I L0 / (pi N_a (D/2) (E + 2 G)), I = pi d^4 / 64. Bent into an arc of angle
  // alpha over its length L, with beta_s = beta_0 L / L0, the moment is beta_s alpha / L: the
  // stiffness per radian beta_0 / L0 whatever the compression.
  const double inertia = kPi * d4 / 64.0;
  return {.bending_stiffness =
              2.0 * e * g * inertia / (kPi * active_coils_ * (coil / 2.0) * (e + 2.0 * g)),
          // The helical spring's axial rate G d^4 / (8 D^3 N_a).
          .axial_stiffness = g * d4 / (8.0 * coil * coil * coil * active_coils_)};
}

Status SimulatedNeck::Configure(const ConfigureContext& context) {
  geometry_ = geometry();
  const Spring spring = SpringOf();
  spring_stiffness_ = spring.bending_stiffness;
  axial_stiffness_ = spring.axial_stiffness;
  // Three cables at the platform radius r, at 120 deg: a bend error dq stretches cable i by
  // r dq . e_i, so their energy is (3/2) k r^2 |dq|^2 / 2.
  cable_bending_stiffness_ =
      1.5 * cable_stiffness_ * geometry_.platform_radius * geometry_.platform_radius;
  damping_slope_ = damping_ / (friction_angle_ * kRadiansPerDegree);
  run_seed_ = context.seed + static_cast<std::uint64_t>(noise_seed_);
  return Status::Ok();
}

Status SimulatedNeck::Activate() {
  random_ = std_blocks::SeededRandom(run_seed_);
  q_.setZero();
  rate_.setZero();
  acceleration_.setZero();
  kinematic_ = {};
  kinematic_followed_ = false;
  started_ = false;
  return Status::Ok();
}

SimulatedNeck::Loaded SimulatedNeck::LoadedBy(double payload_g) const {
  Loaded loaded;
  loaded.mass = payload_g / 1000.0 + platform_mass_;
  loaded.length = geometry_.spine_length - loaded.mass * kGravity / axial_stiffness_;
  // Small-bend kinetic energy: the mass moves L/2 + h per radian of bend and turns with it.
  const double arm = loaded.length / 2.0 + payload_height_;
  loaded.inverse_inertia =
      1.0 / (loaded.mass * (arm * arm + payload_gyration_radius_ * payload_gyration_radius_));
  return loaded;
}

Eigen::Vector2d SimulatedNeck::Acceleration(const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                            const Loaded& loaded) const {
  const double alpha = q.norm();
  const Eigen::Vector2d kinematic(kinematic_.x, kinematic_.y);
  // The payload's weight: minus the gradient of m g (L sin(a)/a + h cos(a)), along q.
  const double gravity = loaded.mass * kGravity * GravityArm(alpha, loaded.length, payload_height_);
  const double damping = damping_ + damping_slope_ * alpha;
  const Eigen::Vector2d moment = cable_bending_stiffness_ * (kinematic - q) -
                                 spring_stiffness_ * q + gravity * q - damping * qd;
  return loaded.inverse_inertia * moment;
}

void SimulatedNeck::Integrate(double seconds, const Loaded& loaded) {
  const int substeps = std::max(1, static_cast<int>(std::ceil(seconds / max_substep_)));
  const double h = seconds / substeps;
  for (int i = 0; i < substeps; ++i) {
    // Semi-implicit Euler: the rate from the acceleration at the start, the bend from the new rate.
    acceleration_ = Acceleration(q_, rate_, loaded);
    rate_ += h * acceleration_;
    q_ += h * rate_;
  }
}

void SimulatedNeck::WriteImu(const Loaded& loaded, bool magnetometer_due) {
  // The IMU's pose in the base frame as a function of the bend, differentiated along the motion
  // (central differences over +-epsilon of the bend's rate and acceleration): five poses.
  constexpr double kEpsilon = 1e-4;  // s
  const auto pose = [&](const Eigen::Vector2d& q) { return PoseOf({q.x(), q.y()}, loaded.length); };
  const SpinePose now = pose(q_), ahead = pose(q_ + kEpsilon * rate_),
                  behind = pose(q_ - kEpsilon * rate_),
                  ahead_accelerating = pose(q_ + kEpsilon * acceleration_),
                  behind_accelerating = pose(q_ - kEpsilon * acceleration_);
  const Eigen::Vector3d offset(0.0, 0.0, imu_height_);
  const auto position = [&](const SpinePose& at) {
    return Eigen::Vector3d(at.position + at.rotation * offset);
  };
  const Eigen::Vector3d acceleration_base =
      (position(ahead) - 2.0 * position(now) + position(behind)) / (kEpsilon * kEpsilon) +
      (position(ahead_accelerating) - position(behind_accelerating)) / (2.0 * kEpsilon);
  const Eigen::Matrix3d& platform = now.rotation;
  const Eigen::Matrix3d turning =
      platform.transpose() * (ahead.rotation - behind.rotation) / (2.0 * kEpsilon);
  const Eigen::Vector3d angular_velocity(0.5 * (turning(2, 1) - turning(1, 2)),
                                         0.5 * (turning(0, 2) - turning(2, 0)),
                                         0.5 * (turning(1, 0) - turning(0, 1)));
  const Eigen::Matrix3d base_to_earth =
      Eigen::AngleAxisd(base_heading_ * kRadiansPerDegree, Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  const Eigen::Matrix3d earth_to_sensor = (base_to_earth * platform).transpose();

  const double gyro_sigma = gyro_noise_density_ * kRadiansPerDegree * std::sqrt(noise_bandwidth_);
  const double accel_sigma = accel_noise_density_ * 1e-6 * kGravity * std::sqrt(noise_bandwidth_);
  const auto noise = [&](double sigma) {
    const double x = random_.Normal(), y = random_.Normal(), z = random_.Normal();
    return Eigen::Vector3d(sigma * x, sigma * y, sigma * z);
  };
  msg::ImuSample sample;
  sample.angular_velocity(orientation::ToMessage(
      angular_velocity + kRadiansPerDegree * VectorOf(gyro_bias_) + noise(gyro_sigma)));
  // Specific force: acceleration minus gravity, so +g along the axis that points up at rest.
  sample.specific_force(orientation::ToMessage(
      earth_to_sensor * (base_to_earth * acceleration_base + Eigen::Vector3d(0, 0, kGravity)) +
      noise(accel_sigma)));
  sample.magnetic_field(orientation::ToMessage(earth_to_sensor * VectorOf(earth_field_) +
                                               VectorOf(hard_iron_) + noise(magnetometer_noise_)));
  sample.magnetic_field_new(magnetometer_due);
  // The MPU-9250 reports no calibration status.
  sample.calibration().gyroscope(255);
  sample.calibration().accelerometer(255);
  sample.calibration().magnetometer(255);
  sample.calibration().system(255);
  imu_.Write(sample);
}

StepResult SimulatedNeck::Step(const StepContext& context) {
  CableTriple angles{};
  if (motor1_.HasValue()) angles[0] = motor1_.Latest().value();
  if (motor2_.HasValue()) angles[1] = motor2_.Latest().value();
  if (motor3_.HasValue()) angles[2] = motor3_.Latest().value();
  if (!std::isfinite(angles[0]) || !std::isfinite(angles[1]) || !std::isfinite(angles[2])) {
    log().Error("motor angles %g, %g, %g deg are not all finite", angles[0], angles[1], angles[2]);
    return StepResult::kError;
  }
  const Loaded loaded = LoadedBy(payload_);
  if (started_) {
    if (!std_blocks::CheckTimeAdvanced(log(), context)) return StepResult::kError;
    // The angles seen now act over the interval that follows the previous step (no feedthrough).
    Integrate(NsToSeconds(context.dt_ns), loaded);
  } else {
    started_ = true;
    started_at_ = context.now_ns;
    next_imu_ns_ = context.now_ns;
    next_magnetometer_ns_ = context.now_ns;
  }
  // One iteration from the previous step's bend, which the motors moved little from in one step
  // (FollowForward: within 0.016 times the square of the motion of the converged fit); the first
  // step solves from the small-angle closed form.
  const CableTriple lengths = CableLengthsOf(geometry_, angles);
  kinematic_ = kinematic_followed_ ? FollowForward(geometry_, lengths, kinematic_)
                                   : SolveForward(geometry_, lengths).bend;
  kinematic_followed_ = true;

  const Bend bend{q_.x(), q_.y()};
  inclination_.Write(ScalarOf(bend.inclination() / kRadiansPerDegree));
  orientation_.Write(ScalarOf(bend.orientation() / kRadiansPerDegree));
  if (context.now_ns >= next_imu_ns_) {
    const bool magnetometer_due = context.now_ns >= next_magnetometer_ns_;
    const double elapsed = NsToSeconds(context.now_ns - started_at_);
    const bool silent = elapsed >= imu_silent_at_ && elapsed - imu_silent_at_ < imu_silent_for_;
    if (!silent) WriteImu(loaded, magnetometer_due);
    while (next_imu_ns_ <= context.now_ns) next_imu_ns_ += SecondsToNs(1.0 / imu_rate_);
    while (magnetometer_due && next_magnetometer_ns_ <= context.now_ns) {
      next_magnetometer_ns_ += SecondsToNs(1.0 / magnetometer_rate_);
    }
  }
  return StepResult::kOk;
}

}  // namespace plexus::neck
