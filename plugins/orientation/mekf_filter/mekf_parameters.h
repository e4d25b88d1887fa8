// File: orientation/mekf_filter/mekf_parameters.h
//
// The MEKF's parameters that orientation/Mekf and orientation/FingerMekf both declare (noise,
// the start, plausibility checks 1-4): the same names, limits, defaults and docs in one place, so
// that both components mean and refuse the same things (README.md, "MEKF", gives the reasons for
// the defaults; plausibility.h the checks').
//
// Example (in a component's constructor):
//   acc_noise_m_s2_(DeclareReal("acc_noise_m_s2", mekf_parameters::AccNoise())),
#pragma once

#include <numbers>
#include <string>
#include <vector>

#include "plexus/component.h"

namespace plexus::orientation::mekf_parameters {

inline RealArrayParameter GyrNoise() {
  return {.default_value = std::vector<double>{0.05, 0.05, 0.05},
          .min = 0.0,
          .min_size = 3,
          .max_size = 3,
          .unit = "rad/s",
          .doc =
              "standard deviation of the angular rate about the sensor's x, y, z axes, noise "
              "and the unestimated bias together"};
}

inline RealParameter AccNoise() {
  return {.default_value = 0.5,
          .min = 1e-6,
          .unit = "m/s^2",
          .doc =
              "standard deviation of the specific force per axis, linear acceleration "
              "included"};
}

inline RealParameter MagNoise() {
  return {.default_value = 0.05,
          .min = 1e-6,
          .doc =
              "standard deviation of the normalised field per axis (0.05: about 3 deg of "
              "direction)"};
}

inline BoolParameter UseMagnetometer() {
  return {.default_value = true,
          .doc =
              "9D: the magnetometer sets and corrects the heading; 6D (false): heading 0 at the "
              "start, then the gyroscope's"};
}

inline BoolParameter MagnetometerHeadingOnly() {
  return {.default_value = false,
          .doc =
              "the field corrects the heading alone, never roll and pitch (false: the paper's "
              "update, all three)"};
}

inline IntegerParameter InitializationSamples() {
  return {.default_value = 1,
          .min = 1,
          .max = 100000,
          .doc =
              "start from the mean of this many samples, which must be at rest; 1: from the "
              "first"};
}

inline IntegerParameter MinCalibration() {
  return {.default_value = 2,
          .min = 0,
          .max = 3,
          .doc =
              "(1) least calibration status (0..3) a measurement may have; an unknown status "
              "(255) passes"};
}

inline RealParameter MaxFieldNormDeviation() {
  return {.default_value = 0.10,
          .min = 0.0,
          .allow_infinite = true,
          .doc =
              "(2) largest relative deviation of the field's norm from its initial one; inf "
              "turns the check off"};
}

inline RealParameter MaxFieldDipDeviation() {
  return {.default_value = 10.0 * std::numbers::pi / 180.0,
          .min = 0.0,
          .allow_infinite = true,
          .unit = "rad",
          .doc =
              "(2) largest deviation of the field's dip from its initial one; inf turns the "
              "check off"};
}

inline RealParameter MaxGyrJump() {
  return {.default_value = 5.0,
          .min = 0.0,
          .allow_infinite = true,
          .unit = "rad/s",
          .doc =
              "(3) a larger change of the rate from one sample to the next is a spike; inf "
              "turns the check off"};
}

inline RealParameter MaxRateForAcc() {
  return {.default_value = 1.0,
          .min = 0.0,
          .allow_infinite = true,
          .unit = "rad/s",
          .doc = "(4) above this rate the accelerometer is not used; inf turns the check off"};
}

// `gravity`: what the component takes as gravity's norm (a parameter's name, or a number).
inline RealParameter MaxAccNormDeviation(const std::string& gravity) {
  return {.default_value = 0.5,
          .min = 0.0,
          .allow_infinite = true,
          .unit = "m/s^2",
          .doc = "(4) largest deviation of the specific force's norm from " + gravity +
                 "; inf turns the check off"};
}

}  // namespace plexus::orientation::mekf_parameters
