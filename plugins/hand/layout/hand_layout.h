// File: hand/layout/hand_layout.h
//
// The pneumatic hand's layout, shared by every component of plugins/hand: its eleven BNO055
// units (the hub protocol's sensor ids, the simulated hand's IMU ports) and its twelve DOF (the
// valve terminal's channels in this plugin's order, the controllers, the joint angles), and which
// segment orientations measure each DOF. README.md, "Layout", says where the map comes from.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace plexus::hand {

inline constexpr std::size_t kSensorCount = 11;
inline constexpr std::size_t kDofCount = 12;

// Sensor ids 0 ... 10: the palm, then the phalanges finger by finger, base to tip.
inline constexpr std::array<std::string_view, kSensorCount> kSensorNames = {
    "palm",         "thumb_base", "thumb_lower", "index_lower",  "index_upper", "middle_lower",
    "middle_upper", "ring_lower", "ring_upper",  "little_lower", "little_upper"};

enum class JointAxis { kZ, kY };  // the DOF's rotation axis in its parent segment's frame

struct Dof {
  std::string_view name;
  // The segment the DOF's angle is measured from and the one it moves, as sensor ids; none for
  // the upper thumb phalanx, which carries no sensor (feedforward only).
  std::optional<std::size_t> parent_sensor;
  std::optional<std::size_t> child_sensor;
  JointAxis axis;
};

inline constexpr std::array<Dof, kDofCount> kDofs = {{
    {"thumb_swivel", 0, 1, JointAxis::kZ},
    {"thumb_lower", 1, 2, JointAxis::kY},
    {"thumb_upper", std::nullopt, std::nullopt, JointAxis::kY},
    {"index_swivel", 0, 3, JointAxis::kZ},
    {"index_lower", 0, 3, JointAxis::kY},
    {"index_upper", 3, 4, JointAxis::kY},
    {"middle_lower", 0, 5, JointAxis::kY},
    {"middle_upper", 5, 6, JointAxis::kY},
    {"ring_lower", 0, 7, JointAxis::kY},
    {"ring_upper", 7, 8, JointAxis::kY},
    {"little_lower", 0, 9, JointAxis::kY},
    {"little_upper", 9, 10, JointAxis::kY},
}};

// The sensor id of a name in kSensorNames, or none.
constexpr std::optional<std::size_t> SensorId(std::string_view name) {
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    if (kSensorNames[id] == name) return id;
  }
  return std::nullopt;
}

}  // namespace plexus::hand
