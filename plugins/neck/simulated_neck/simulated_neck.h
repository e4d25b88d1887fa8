// File: neck/simulated_neck/simulated_neck.h
//
// neck/SimulatedNeck: the soft neck's mechanics and its tip IMU, for running the neck's stacks
// without the robot. The three motor output-shaft angles (deg, e.g. the simulated iPOS drives'
// true positions) go in; the true tip inclination and orientation and an MPU-9250 sample at the
// tip come out. The tip is a bend vector q = alpha (cos beta, sin beta) with second-order
// dynamics: elastic cables pull it toward the bend the motor angles give through the kinematics,
// the spring (Table 1, eq. 3) resists, the payload's weight helps, coil friction damps.
// README.md has the model, every constant and its source, and the fitted first-order plant.
//
// Example (graph):
//   <component name="neck" type="neck/SimulatedNeck" rate="1000">
//     <param name="payload" value="500"/>
//     <input port="motor1" topic="sim1/true_position_deg"/>
//     ...
//     <output port="imu" topic="neck/imu"/>
//   </component>
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "neck/kinematics/kinematics_components.h"
#include "plexus/msg/orientation.h"
#include "std/common/random.h"

namespace plexus::neck {

class SimulatedNeck final : public NeckGeometryComponent {
 public:
  static constexpr double kDefaultRateHz = 1000.0;

  SimulatedNeck();

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  // What the payload, which may change at run time, makes of the mechanics.
  struct Loaded {
    double mass = 0;             // kg, payload and platform
    double length = 0;           // m, spine compressed by their weight
    double inverse_inertia = 0;  // 1 / (kg m^2), about the bend: a product in every substep
  };
  Loaded LoadedBy(double payload_g) const;
  struct Spring {
    double bending_stiffness = 0;  // N m/rad, the spine's bending moment per radian
    double axial_stiffness = 0;    // N/m
  };
  Spring SpringOf() const;
  void Integrate(double seconds, const Loaded& loaded);
  // q'' for bend q and rate qd.
  Eigen::Vector2d Acceleration(const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                               const Loaded& loaded) const;
  void WriteImu(const Loaded& loaded, bool magnetometer_due);

  const double& payload_;
  const double& platform_mass_;
  const double& payload_height_;
  const double& payload_gyration_radius_;
  const double& wire_diameter_;
  const double& coil_diameter_;
  const double& active_coils_;
  const double& elastic_modulus_;
  const double& shear_modulus_;
  const double& cable_stiffness_;
  const double& damping_;
  const double& friction_angle_;
  const double& imu_rate_;
  const double& magnetometer_rate_;
  const double& imu_height_;
  const double& gyro_noise_density_;
  const double& accel_noise_density_;
  const double& noise_bandwidth_;
  const std::vector<double>& gyro_bias_;
  const double& magnetometer_noise_;
  const std::vector<double>& hard_iron_;
  const std::vector<double>& earth_field_;
  const double& base_heading_;
  const std::int64_t& noise_seed_;
  const double& imu_silent_at_;
  const double& imu_silent_for_;
  const double& max_substep_;
  Input<msg::Scalar>& motor1_;
  Input<msg::Scalar>& motor2_;
  Input<msg::Scalar>& motor3_;
  Output<msg::Scalar>& inclination_;
  Output<msg::Scalar>& orientation_;
  Output<msg::ImuSample>& imu_;

  // From the parameters, at Configure().
  SpineGeometry geometry_;
  double spring_stiffness_ = 0;         // N m/rad
  double axial_stiffness_ = 0;          // N/m
  double cable_bending_stiffness_ = 0;  // N m/rad
  double damping_slope_ = 0;            // N m s/rad^2, the coil friction's growth with the bend
  std::uint64_t run_seed_ = 0;

  // State of a run.
  Eigen::Vector2d q_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d rate_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d acceleration_ = Eigen::Vector2d::Zero();
  Bend kinematic_;
  bool kinematic_followed_ = false;  // kinematic_ holds a step's fit to follow from
  TimeNs next_imu_ns_ = 0;
  TimeNs next_magnetometer_ns_ = 0;
  bool started_ = false;
  TimeNs started_at_ = 0;
  std_blocks::SeededRandom random_;
};

}  // namespace plexus::neck
