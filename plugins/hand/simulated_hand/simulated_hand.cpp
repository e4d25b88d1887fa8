#include "hand/simulated_hand/simulated_hand.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "orientation/estimator_component/message_conversion.h"
#include "std/common/checks.h"

namespace plexus::hand {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::vector<double> DefaultsOf(double DofParameters::*field) {
  std::vector<double> values;
  for (const DofParameters& dof : DefaultDofParameters()) values.push_back(dof.*field);
  return values;
}

template <std::size_t N>
std::vector<EnumChoice<int>> NoneOr(const std::array<std::string_view, N>& names) {
  std::vector<EnumChoice<int>> choices{{"none", SimulatedHand::kNone}};
  for (std::size_t i = 0; i < N; ++i)
    choices.push_back({std::string(names[i]), static_cast<int>(i)});
  return choices;
}

std::array<std::string_view, kDofCount> DofNames() {
  std::array<std::string_view, kDofCount> names;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) names[dof] = kDofs[dof].name;
  return names;
}

RealArrayParameter PerDof(double DofParameters::*field, const char* unit, const char* doc) {
  return {.default_value = DefaultsOf(field),
          .min = 0.0,
          .min_size = kDofCount,
          .max_size = kDofCount,
          .unit = unit,
          .doc = doc};
}

std::vector<EnumChoice<int>> NoneAllOrSensor() {
  std::vector<EnumChoice<int>> choices = NoneOr(kSensorNames);
  choices.push_back({"all", SimulatedHand::kAll});
  return choices;
}

bool Within(double elapsed, double start, double duration) {
  return elapsed >= start && elapsed - start < duration;
}

}  // namespace

SimulatedHand::SimulatedHand()
    : placement_(DeclareEnum<Placement>(
          "placement", {.choices = {{"palm_down", Placement::kPalmDown},
                                    {"upright", Placement::kUpright},
                                    {"on_edge", Placement::kOnEdge}},
                        .default_value = Placement::kPalmDown,
                        .doc = "the paper's placements 1-3 (Fig. 2): flat with the back up, "
                               "fingers up, on the little finger's edge"})),
      stiffness_(DeclareRealArray(
          "stiffness", PerDof(&DofParameters::stiffness, "N m/rad", "k0 per DOF, layout order"))),
      stiffening_(DeclareRealArray("stiffening", PerDof(&DofParameters::stiffening, "N m/(rad Pa)",
                                                        "k1 per DOF: k(p) = k0 + k1 p"))),
      gain_(DeclareRealArray("pressure_gain", PerDof(&DofParameters::gain, "N m/Pa",
                                                     "a per DOF: the chamber's torque per Pa"))),
      damping_ratio_(DeclareReal(
          "damping_ratio",
          {.default_value = 0.5, .min = 0.0, .max = 10.0, .doc = "zeta of every DOF at p = 0"})),
      hysteresis_torque_(DeclareReal("hysteresis_torque",
                                     {.default_value = 5e-4,
                                      .min = 0.0,
                                      .max = 1.0,
                                      .unit = "N m",
                                      .doc = "slip torque of each DOF's play element (0: none)"})),
      segment_mass_(DeclareReal("segment_mass", {.default_value = 0.015,
                                                 .min = 1e-4,
                                                 .max = 1.0,
                                                 .unit = "kg",
                                                 .doc = "mass of each phalanx"})),
      pressure_time_constant_(DeclareReal("pressure_time_constant",
                                          {.default_value = 0.03,
                                           .min = 1e-4,
                                           .max = 10.0,
                                           .unit = "s",
                                           .doc = "lag of the valve terminal's pressure loop"})),
      pressure_rate_limit_(
          DeclareReal("pressure_rate_limit", {.default_value = 4e6,
                                              .min = 1.0,
                                              .unit = "Pa/s",
                                              .doc = "fastest pressure change the valves allow"})),
      max_pressure_(
          DeclareReal("max_pressure", {.default_value = 2e5,
                                       .min = 0.0,
                                       .max = 6e5,
                                       .unit = "Pa",
                                       .doc = "setpoints are clamped to [0, this], gauge"})),
      pressure_noise_(
          DeclareReal("pressure_noise", {.default_value = 200.0,
                                         .min = 0.0,
                                         .unit = "Pa",
                                         .doc = "standard deviation of each measured pressure"})),
      imu_rate_(DeclareReal("imu_rate", {.default_value = 100.0,
                                         .min = 1.0,
                                         .max = 1000.0,
                                         .unit = "Hz",
                                         .doc = "IMU sample rate (BNO055 NDOF: 100 Hz)"})),
      gyro_noise_(DeclareReal("gyro_noise", {.default_value = 0.0017,
                                             .min = 0.0,
                                             .unit = "rad/s",
                                             .doc = "standard deviation per axis and sample"})),
      accel_noise_(DeclareReal("accel_noise", {.default_value = 0.01,
                                               .min = 0.0,
                                               .unit = "m/s^2",
                                               .doc = "standard deviation per axis and sample"})),
      magnetometer_noise_(
          DeclareReal("magnetometer_noise", {.default_value = 0.3,
                                             .min = 0.0,
                                             .unit = "uT",
                                             .doc = "standard deviation per axis and sample"})),
      gyro_bias_(DeclareReal("gyro_bias", {.default_value = 0.002,
                                           .min = 0.0,
                                           .unit = "rad/s",
                                           .doc = "standard deviation of each sensor's constant "
                                                  "gyro bias, drawn per axis at activation"})),
      accel_bias_(DeclareReal("accel_bias", {.default_value = 0.02,
                                             .min = 0.0,
                                             .unit = "m/s^2",
                                             .doc = "the same for the accelerometer"})),
      field_strength_(DeclareReal("field_strength", {.default_value = 48.0,
                                                     .min = 0.0,
                                                     .max = 1000.0,
                                                     .unit = "uT",
                                                     .doc = "Earth's field (about Stuttgart's)"})),
      dip_(DeclareReal("dip", {.default_value = 64.0,
                               .min = -90.0,
                               .max = 90.0,
                               .unit = "deg",
                               .doc = "its inclination below the horizon, north (Stuttgart)"})),
      disturbance_sensor_(DeclareEnum<int>("disturbance_sensor",
                                           {.choices = NoneOr(kSensorNames),
                                            .default_value = kNone,
                                            .doc = "the sensor a magnetic disturbance is near"})),
      disturbance_field_(DeclareRealArray("disturbance_field",
                                          {.default_value = std::vector<double>{20.0, 0.0, 0.0},
                                           .min_size = 3,
                                           .max_size = 3,
                                           .unit = "uT",
                                           .doc = "uniform field added there, East-North-Up"})),
      disturbance_start_(DeclareReal("disturbance_start", {.default_value = kInfinity,
                                                           .min = 0.0,
                                                           .allow_infinite = true,
                                                           .unit = "s",
                                                           .doc = "when it switches on"})),
      disturbance_duration_(DeclareReal("disturbance_duration", {.default_value = kInfinity,
                                                                 .min = 0.0,
                                                                 .allow_infinite = true,
                                                                 .unit = "s",
                                                                 .doc = "how long it stays"})),
      silent_sensor_(DeclareEnum<int>(
          "silent_sensor", {.choices = NoneAllOrSensor(),
                            .default_value = kNone,
                            .doc = "the sensor whose IMU output falls silent (all: the hub)"})),
      silent_start_(DeclareReal("silent_start", {.default_value = kInfinity,
                                                 .min = 0.0,
                                                 .allow_infinite = true,
                                                 .unit = "s",
                                                 .doc = "when its IMU samples stop"})),
      silent_duration_(DeclareReal("silent_duration", {.default_value = kInfinity,
                                                       .min = 0.0,
                                                       .allow_infinite = true,
                                                       .unit = "s",
                                                       .doc = "how long they stay away"})),
      stuck_sensor_(DeclareEnum<int>(
          "stuck_sensor", {.choices = NoneOr(kSensorNames),
                           .default_value = kNone,
                           .doc = "the sensor whose readings freeze at their last values (a "
                                  "BNO055 whose registers stop updating)"})),
      stuck_start_(DeclareReal("stuck_start", {.default_value = kInfinity,
                                               .min = 0.0,
                                               .allow_infinite = true,
                                               .unit = "s",
                                               .doc = "when its readings freeze"})),
      stuck_duration_(DeclareReal("stuck_duration", {.default_value = kInfinity,
                                                     .min = 0.0,
                                                     .allow_infinite = true,
                                                     .unit = "s",
                                                     .doc = "how long they stay frozen"})),
      torque_dof_(DeclareEnum<int>(
          "external_torque_dof",
          {.choices = NoneOr(DofNames()),
           .default_value = kNone,
           .doc = "the DOF an external torque acts on (the blocked-finger experiment)"})),
      external_torque_(DeclareReal("external_torque",
                                   {.default_value = -0.02,
                                    .min = -1.0,
                                    .max = 1.0,
                                    .unit = "N m",
                                    .doc = "its torque about the DOF's axis (negative: against "
                                           "flexion)"})),
      torque_start_(DeclareReal("external_torque_start", {.default_value = kInfinity,
                                                          .min = 0.0,
                                                          .allow_infinite = true,
                                                          .unit = "s",
                                                          .doc = "when it starts"})),
      torque_duration_(DeclareReal("external_torque_duration", {.default_value = 2.0,
                                                                .min = 0.0,
                                                                .allow_infinite = true,
                                                                .unit = "s",
                                                                .doc = "how long it lasts"})),
      noise_seed_(DeclareInteger(
          "noise_seed",
          {.default_value = 0, .min = 0, .doc = "added to the run's seed for the noise"})),
      max_substep_(DeclareReal("max_substep", {.default_value = 5e-4,
                                               .min = 1e-6,
                                               .max = 0.01,
                                               .unit = "s",
                                               .doc = "longest integration step"})),
      setpoints_(DeclareInput<msg::ChamberPressures>("setpoints",
                                                     {.doc = "chamber pressure setpoints, Pa gauge",
                                                      .required = false,
                                                      .direct_feedthrough = false})),
      pressures_(DeclareOutput<msg::ChamberPressures>(
          "pressures", {.doc = "measured chamber pressures, Pa gauge, with noise"})),
      joint_angles_(DeclareOutput<msg::HandJointAngles>(
          "joint_angles", {.doc = "true joint angles, rad, every step"})) {
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    dof_setpoints_[dof] = &DeclareInput<msg::Scalar>(
        "setpoint_" + std::string(kDofs[dof].name),
        {.doc = "this DOF's setpoint, Pa gauge, overriding `setpoints` once it has a sample",
         .required = false,
         .direct_feedthrough = false});
  }
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    const std::string name(kSensorNames[id]);
    imu_[id] = &DeclareOutput<msg::ImuSample>(
        "imu_" + name, {.doc = "this sensor's IMU sample, its board axes, SI units and uT, with "
                               "noise and bias, at imu_rate"});
    truth_[id] = &DeclareOutput<msg::OrientationEstimate>(
        "truth_" + name,
        {.doc = "its true orientation, sensor to East-North-Up, covariance NaN, at imu_rate"});
  }
  SetPeriodicTrigger(kDefaultRateHz);
}

Status SimulatedHand::CheckParameters() const {
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    if (stiffness_[dof] <= 0.0) {
      return Status::InvalidArgument("stiffness[" + std::to_string(dof) + "] (" +
                                     std::string(kDofs[dof].name) + ") must be positive");
    }
  }
  return Status::Ok();
}

Status SimulatedHand::Configure(const ConfigureContext& context) {
  hand_parameters_ = HandParameters{};
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    DofParameters& d = hand_parameters_.dofs[dof];
    d.stiffness = stiffness_[dof];
    d.stiffening = stiffening_[dof];
    d.gain = gain_[dof];
    d.damping_ratio = damping_ratio_;
    d.hysteresis_torque = hysteresis_torque_;
  }
  hand_parameters_.segment_mass = segment_mass_;
  hand_parameters_.max_substep = max_substep_;
  hand_parameters_.placement = placement_;
  hand_parameters_.pressure = {.time_constant_s = pressure_time_constant_,
                               .max_rate_pa_s = pressure_rate_limit_,
                               .max_pa = max_pressure_};
  run_seed_ = context.seed + static_cast<std::uint64_t>(noise_seed_);
  return Status::Ok();
}

Status SimulatedHand::Activate() {
  model_ = HandModel(hand_parameters_);
  random_ = std_blocks::SeededRandom(run_seed_);
  const auto draw = [&](double sigma) {
    const double x = random_.Normal(), y = random_.Normal(), z = random_.Normal();
    return Eigen::Vector3d(sigma * x, sigma * y, sigma * z);
  };
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    gyro_bias_of_[id] = draw(gyro_bias_);
    accel_bias_of_[id] = draw(accel_bias_);
  }
  setpoint_pa_.fill(0.0);
  frozen_sample_ = msg::ImuSample{};
  started_ = false;
  return Status::Ok();
}

void SimulatedHand::WriteSensors(TimeNs now_ns, double elapsed_s, bool imu_due) {
  msg::ChamberPressures measured;
  const DofArray pressures = model_.pressures();
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    measured.gauge_pa()[dof] = pressures[dof] + pressure_noise_ * random_.Normal();
  }
  pressures_.Write(measured);
  msg::HandJointAngles angles;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) angles.rad()[dof] = model_.angles()[dof];
  joint_angles_.Write(angles);
  if (!imu_due) return;

  const Eigen::Vector3d earth_field =
      field_strength_ * Eigen::Vector3d(0.0, std::cos(dip_ * kDeg), -std::sin(dip_ * kDeg));
  const bool disturbed = Within(elapsed_s, disturbance_start_, disturbance_duration_);
  const bool silence = Within(elapsed_s, silent_start_, silent_duration_);
  const bool stuck = Within(elapsed_s, stuck_start_, stuck_duration_);
  const auto noise = [&](double sigma) {
    const double x = random_.Normal(), y = random_.Normal(), z = random_.Normal();
    return Eigen::Vector3d(sigma * x, sigma * y, sigma * z);
  };
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    const SensorMotion motion = model_.Sensor(id);
    Eigen::Vector3d field = earth_field;
    if (disturbed && disturbance_sensor_ == static_cast<int>(id)) {
      field += Eigen::Vector3d(disturbance_field_[0], disturbance_field_[1], disturbance_field_[2]);
    }
    msg::ImuSample sample;
    // Stamped alike, so that an estimate and its truth pair by stamp.
    sample.header().stamp_ns(static_cast<std::uint64_t>(now_ns));
    sample.angular_velocity(
        orientation::ToMessage(motion.angular_velocity + gyro_bias_of_[id] + noise(gyro_noise_)));
    sample.specific_force(
        orientation::ToMessage(motion.specific_force + accel_bias_of_[id] + noise(accel_noise_)));
    sample.magnetic_field(orientation::ToMessage(motion.orientation.transpose() * field +
                                                 noise(magnetometer_noise_)));
    sample.magnetic_field_new(true);
    // The paper ran fully calibrated sensors.
    sample.calibration().gyroscope(3);
    sample.calibration().accelerometer(3);
    sample.calibration().magnetometer(3);
    sample.calibration().system(3);
    // A stuck chip returns the bytes of its last reading; the hub stamps it with its read time.
    if (stuck_sensor_ == static_cast<int>(id)) {
      if (stuck) {
        frozen_sample_.header().stamp_ns(sample.header().stamp_ns());
        sample = frozen_sample_;
      } else {
        frozen_sample_ = sample;
      }
    }
    // Drawn and built all the same, so that silence changes no other sensor's noise.
    if (!silence || (silent_sensor_ != kAll && silent_sensor_ != static_cast<int>(id))) {
      imu_[id]->Write(sample);
    }
    truth_[id]->Write(orientation::MakeEstimate(
        static_cast<std::uint64_t>(now_ns), Eigen::Quaterniond(motion.orientation), std::nullopt));
  }
}

StepResult SimulatedHand::Step(const StepContext& context) {
  if (setpoints_.HasValue()) {
    for (std::size_t dof = 0; dof < kDofCount; ++dof) {
      setpoint_pa_[dof] = setpoints_.Latest().gauge_pa()[dof];
    }
  }
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    if (dof_setpoints_[dof]->HasValue()) setpoint_pa_[dof] = dof_setpoints_[dof]->Latest().value();
    if (!std::isfinite(setpoint_pa_[dof])) {
      log().Error("setpoint of %s is %g Pa, not a finite number", kDofs[dof].name.data(),
                  setpoint_pa_[dof]);
      return StepResult::kError;
    }
  }
  if (started_) {
    if (!std_blocks::CheckTimeAdvanced(log(), context)) return StepResult::kError;
    const double elapsed = NsToSeconds(context.now_ns - started_at_);
    DofArray torque{};
    if (torque_dof_ != kNone && Within(elapsed, torque_start_, torque_duration_)) {
      torque[static_cast<std::size_t>(torque_dof_)] = external_torque_;
    }
    // The setpoints seen now act over the interval that follows the previous step.
    model_.Advance(setpoint_pa_, torque, NsToSeconds(context.dt_ns));
  } else {
    started_ = true;
    started_at_ = context.now_ns;
    next_imu_ns_ = context.now_ns;
  }
  const bool imu_due = context.now_ns >= next_imu_ns_;
  WriteSensors(context.now_ns, NsToSeconds(context.now_ns - started_at_), imu_due);
  while (next_imu_ns_ <= context.now_ns) next_imu_ns_ += SecondsToNs(1.0 / imu_rate_);
  return StepResult::kOk;
}

}  // namespace plexus::hand
