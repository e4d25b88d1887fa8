#include "hand/simulated_hand/hand_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace plexus::hand {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kPalm = -1;

// The chain, one link per DOF in layout order (README.md, "Geometry"): the frame the joint sits
// in (the palm or an earlier DOF's frame), the joint's origin and a constant rotation in that
// frame, and the length of the phalanx it moves along its x axis (0: a massless swivel frame).
struct Link {
  int previous;
  Eigen::Vector3d offset;
  double yaw_deg;  // constant rotation about the previous frame's z before the joint
  double length;   // m
};

const std::array<Link, kDofCount>& Links() {
  static const std::array<Link, kDofCount> links = {{
      {kPalm, {0.020, 0.035, 0.0}, 60.0, 0.030},  // thumb_swivel: thumb_base
      {0, {0.030, 0.0, 0.0}, 0.0, 0.035},         // thumb_lower
      {1, {0.035, 0.0, 0.0}, 0.0, 0.030},         // thumb_upper (no sensor)
      {kPalm, {0.090, 0.025, 0.0}, 0.0, 0.0},     // index_swivel
      {3, {0.0, 0.0, 0.0}, 0.0, 0.045},           // index_lower
      {4, {0.045, 0.0, 0.0}, 0.0, 0.035},         // index_upper
      {kPalm, {0.095, 0.005, 0.0}, 0.0, 0.048},   // middle_lower
      {6, {0.048, 0.0, 0.0}, 0.0, 0.038},         // middle_upper
      {kPalm, {0.090, -0.015, 0.0}, 0.0, 0.045},  // ring_lower
      {8, {0.045, 0.0, 0.0}, 0.0, 0.035},         // ring_upper
      {kPalm, {0.080, -0.035, 0.0}, 0.0, 0.038},  // little_lower
      {10, {0.038, 0.0, 0.0}, 0.0, 0.030},        // little_upper
  }};
  return links;
}

// Each sensor's frame (the palm or the DOF moving its phalanx last), its position in that frame
// (mid-phalanx, 5 mm above the dorsal surface's axis) and its board's mounting yaw.
struct Mount {
  int frame;
  double yaw_deg;
};
constexpr std::array<Mount, kSensorCount> kMounts = {{
    {kPalm, 90.0},
    {0, 0.0},
    {1, 0.0},
    {4, 0.0},
    {5, 0.0},
    {6, 0.0},
    {7, 0.0},
    {8, 0.0},
    {9, 0.0},
    {10, 0.0},
    {11, 0.0},
}};
constexpr double kSensorHeight = 0.005;  // m

Eigen::Matrix3d Yaw(double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Each link's constant rotation and each sensor board's yaw, computed once: every substep and
// every sensor sample uses them.
struct ChainTables {
  std::array<Eigen::Matrix3d, kDofCount> mounting;
  std::array<bool, kDofCount> mounted;  // a rotation other than the identity
  std::array<Eigen::Matrix3d, kSensorCount> board;
};

const ChainTables& Tables() {
  static const ChainTables tables = [] {
    ChainTables t;
    for (std::size_t dof = 0; dof < kDofCount; ++dof) {
      t.mounting[dof] = Yaw(Links()[dof].yaw_deg * kDeg);
      t.mounted[dof] = Links()[dof].yaw_deg != 0.0;
    }
    for (std::size_t id = 0; id < kSensorCount; ++id) t.board[id] = Yaw(kMounts[id].yaw_deg * kDeg);
    return t;
  }();
  return tables;
}

// `joint` times the rotation by `angle` about its y or z axis, as Eigen's product with
// AngleAxis(angle, axis).toRotationMatrix() gives it but for the signs of zeros: the same sums in
// the same order with the terms that are products with 0 left out, and AngleAxis's entry along
// the axis, (1 - c) + c, which is not always exactly 1.
Eigen::Matrix3d RotatedAbout(const Eigen::Matrix3d& joint, JointAxis axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle);
  const double along = (1.0 - c) + c;
  Eigen::Matrix3d r;
  if (axis == JointAxis::kZ) {
    r.col(0) = joint.col(0) * c + joint.col(1) * s;
    r.col(1) = joint.col(0) * -s + joint.col(1) * c;
    r.col(2) = joint.col(2) * along;
  } else {
    r.col(0) = joint.col(0) * c + joint.col(2) * -s;
    r.col(1) = joint.col(1) * along;
    r.col(2) = joint.col(0) * s + joint.col(2) * c;
  }
  return r;
}

Eigen::Vector3d SensorOffset(int frame) {
  const double length = frame == kPalm ? 0.0 : Links()[frame].length;
  return {length / 2.0, 0.0, kSensorHeight};
}

}  // namespace

Eigen::Matrix3d PalmOrientation(Placement placement) {
  Eigen::Matrix3d r;
  // Columns: the palm's x (toward the fingertips), y (toward the thumb), z (out of the back of
  // the hand), in East-North-Up.
  switch (placement) {
    case Placement::kPalmDown:  // flat, back up, fingers north
      r << 0, -1, 0, 1, 0, 0, 0, 0, 1;
      break;
    case Placement::kUpright:  // fingers up, back of the hand south
      r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
      break;
    case Placement::kOnEdge:  // on the little finger's edge, fingers north, back east
      r << 0, 0, 1, 1, 0, 0, 0, 1, 0;
      break;
  }
  return r;
}

std::array<DofParameters, kDofCount> DefaultDofParameters() {
  // Upper phalanges: the placeholder of the research's bellows model (k doubles at 1 bar,
  // th_ss(1 bar) = 90 deg). Lower phalanges carry the upper one as well: three times as stiff
  // with the same angle map, so the sag under gravity stays about 0.2 rad. Swivels: as stiff as
  // the lower, a gain for th_ss(1 bar) = 30 deg, stops at +-0.6 rad.
  const DofParameters upper{};
  const DofParameters lower{.stiffness = 0.06, .stiffening = 6e-7, .gain = 1.89e-6};
  const DofParameters swivel{
      .stiffness = 0.05, .stiffening = 5e-7, .gain = 5.2e-7, .min_angle = -0.6, .max_angle = 0.6};
  std::array<DofParameters, kDofCount> dofs;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const std::string_view name = kDofs[dof].name;
    dofs[dof] = kDofs[dof].axis == JointAxis::kZ ? swivel : name.ends_with("lower") ? lower : upper;
  }
  return dofs;
}

HandModel::HandModel(const HandParameters& parameters)
    : parameters_(parameters), palm_(PalmOrientation(parameters.placement)) {
  for (PressureLoop& loop : loops_) loop = PressureLoop(parameters_.pressure);
  // Inertia about each joint at rest: every phalanx it moves as a rod of the segment mass,
  // m (L^2/12 + r^2) with r from the joint to the rod's middle.
  DofArray rest{};
  for (std::size_t dof = 0; dof < kDofCount; ++dof) rest[dof] = parameters_.dofs[dof].rest_angle;
  ComputeFrames(rest, frames_);
  // The DOF moving a phalanx are those on its frame's way to the palm.
  for (std::size_t f = 0; f < kDofCount; ++f) {
    const double length = Links()[f].length;
    if (length == 0.0) continue;
    const Eigen::Vector3d centre = frames_[f].origin + frames_[f].rotation.col(0) * length / 2;
    for (int d = static_cast<int>(f); d != kPalm; d = Links()[d].previous) {
      const auto dof = static_cast<std::size_t>(d);
      const Frame& joint = frames_[dof];
      const Eigen::Vector3d arm = centre - joint.origin;
      const double r = (arm - arm.dot(joint.axis) * joint.axis).norm();
      inertia_[dof] += parameters_.segment_mass * (length * length / 12.0 + r * r);
    }
  }
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    damping_[dof] = 2.0 * parameters_.dofs[dof].damping_ratio *
                    std::sqrt(parameters_.dofs[dof].stiffness * inertia_[dof]);
  }
  Reset();
}

void HandModel::Reset() {
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    angle_[dof] = anchor_[dof] = parameters_.dofs[dof].rest_angle;
    rate_[dof] = acceleration_[dof] = 0.0;
    loops_[dof].Reset();
  }
  ComputeFrames(angle_, frames_);
}

void HandModel::ComputeFrames(const DofArray& angles, Frames& frames) const {
  const ChainTables& tables = Tables();
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const Link& link = Links()[dof];
    const Eigen::Matrix3d& parent = link.previous == kPalm ? palm_ : frames[link.previous].rotation;
    const Eigen::Vector3d parent_origin =
        link.previous == kPalm ? Eigen::Vector3d::Zero() : frames[link.previous].origin;
    Eigen::Matrix3d mounted;
    const Eigen::Matrix3d* joint = &parent;
    if (tables.mounted[dof]) {
      mounted = parent * tables.mounting[dof];
      joint = &mounted;
    }
    const JointAxis axis = kDofs[dof].axis;
    frames[dof].axis = joint->col(axis == JointAxis::kZ ? 2 : 1);
    frames[dof].origin = parent_origin + parent * link.offset;
    frames[dof].rotation = RotatedAbout(*joint, axis, angles[dof]);
  }
}

DofArray HandModel::GravityTorques(const Frames& frames) const {
  // The weight is along -z: axis . (r x (0, 0, w)) = a_x r_y w - a_y r_x w, the terms of the
  // cross and dot products that are not products with 0, in their order.
  const double weight = -parameters_.segment_mass * kGravity;
  DofArray torque{};
  for (std::size_t f = 0; f < kDofCount; ++f) {
    const double length = Links()[f].length;
    if (length == 0.0) continue;
    const Eigen::Vector3d centre = frames[f].origin + frames[f].rotation.col(0) * length / 2;
    for (int d = static_cast<int>(f); d != kPalm; d = Links()[d].previous) {
      const auto dof = static_cast<std::size_t>(d);
      const Eigen::Vector3d& axis = frames[dof].axis;
      const Eigen::Vector3d arm = centre - frames[dof].origin;
      torque[dof] += axis.x() * (arm.y() * weight) - axis.y() * (arm.x() * weight);
    }
  }
  return torque;
}

DofArray HandModel::GravityTorques() const { return GravityTorques(frames_); }

DofArray HandModel::pressures() const {
  DofArray p{};
  for (std::size_t dof = 0; dof < kDofCount; ++dof) p[dof] = loops_[dof].pressure_pa();
  return p;
}

void HandModel::Advance(const DofArray& setpoints_pa, const DofArray& external_torque,
                        double seconds) {
  const int substeps =
      std::max(1, static_cast<int>(std::ceil(seconds / parameters_.max_substep - 1e-9)));
  const double h = seconds / substeps;
  for (int i = 0; i < substeps; ++i) {
    const DofArray gravity = GravityTorques(frames_);
    for (std::size_t dof = 0; dof < kDofCount; ++dof) {
      const DofParameters& d = parameters_.dofs[dof];
      loops_[dof].Advance(setpoints_pa[dof], h);
      const double p = loops_[dof].pressure_pa();
      const double th = angle_[dof], w = rate_[dof];
      double torque = d.gain * p - (d.stiffness + d.stiffening * p) * (th - d.rest_angle) -
                      damping_[dof] * w + gravity[dof] + external_torque[dof];
      // The play element: a spring of stiffness k0 whose anchor slips past the slip torque.
      torque -= d.stiffness * (th - anchor_[dof]);
      if (th > d.max_angle) {
        torque -= parameters_.stop_stiffness * (th - d.max_angle) + parameters_.stop_damping * w;
      } else if (th < d.min_angle) {
        torque -= parameters_.stop_stiffness * (th - d.min_angle) + parameters_.stop_damping * w;
      }
      acceleration_[dof] = torque / inertia_[dof];
      rate_[dof] += h * acceleration_[dof];
      angle_[dof] += h * rate_[dof];
      const double slip = d.hysteresis_torque / d.stiffness;
      anchor_[dof] = std::clamp(anchor_[dof], angle_[dof] - slip, angle_[dof] + slip);
    }
    ComputeFrames(angle_, frames_);
  }
}

SensorMotion HandModel::Sensor(std::size_t sensor_id) const {
  const Mount& mount = kMounts[sensor_id];
  // Velocities and accelerations along the chain to the sensor's frame, palm at rest:
  // w_j = w_p + u_j th'_j, al_j = al_p + u_j th''_j + w_p x u_j th'_j, and for a point at r
  // from a known one, a = a_0 + al x r + w x (w x r).
  std::array<int, kDofCount> chain{};
  int count = 0;
  for (int f = mount.frame; f != kPalm; f = Links()[f].previous) chain[count++] = f;
  Eigen::Vector3d omega = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  for (int i = count - 1; i >= 0; --i) {
    const auto dof = static_cast<std::size_t>(chain[i]);
    const Frame& frame = frames_[dof];
    const Eigen::Vector3d r = frame.origin - origin;
    accel += alpha.cross(r) + omega.cross(omega.cross(r));
    alpha += frame.axis * acceleration_[dof] + omega.cross(frame.axis * rate_[dof]);
    omega += frame.axis * rate_[dof];
    origin = frame.origin;
  }
  const Eigen::Matrix3d& rotation = mount.frame == kPalm ? palm_ : frames_[mount.frame].rotation;
  const Eigen::Vector3d r = rotation * SensorOffset(mount.frame);
  accel += alpha.cross(r) + omega.cross(omega.cross(r));
  SensorMotion motion;
  motion.orientation = rotation * Tables().board[sensor_id];
  motion.position = origin + r;
  motion.angular_velocity = motion.orientation.transpose() * omega;
  motion.specific_force =
      motion.orientation.transpose() * (accel - Eigen::Vector3d(0.0, 0.0, -kGravity));
  return motion;
}

}  // namespace plexus::hand
