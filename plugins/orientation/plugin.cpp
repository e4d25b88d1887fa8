// The plexus_orientation plugin: every component type of plugins/orientation, registered in one
// place.
#include "plexus/plugin.h"

#include "orientation/bias_aware_filter/bias_aware_filter.h"
#include "orientation/finger_mekf_filter/finger_mekf_filter.h"
#include "orientation/imu_csv_source/imu_csv_source.h"
#include "orientation/joint_angle/joint_angle.h"
#include "orientation/madgwick_filter/madgwick_filter.h"
#include "orientation/mahony_filter/mahony_filter.h"
#include "orientation/mekf_filter/mekf_filter.h"
#include "orientation/orientation_error/orientation_error.h"

PLEXUS_PLUGIN("plexus_orientation", "0.1.0") {
  using namespace plexus::orientation;
  plugin.Add<BiasAwareComponent>(
      "orientation/BiasAware",
      "The project's own estimator: gyroscope bias at rest and in motion, magnetic disturbance "
      "rejection");
  plugin.Add<FingerMekfComponent>(
      "orientation/FingerMekf",
      "One finger of the hand paper: palm, lower and upper phalanx in one MEKF, with criterion 5 "
      "and the gyroscope rule across the phalanges");
  plugin.Add<ImuCsvSource>("orientation/ImuCsvSource",
                           "Replays an IMU recording (BROAD's CSV layout) one row per step");
  plugin.Add<JointAngleComponent>(
      "orientation/JointAngle",
      "Angle of a one-axis joint from two segment orientations, by swing-twist");
  plugin.Add<MadgwickComponent>("orientation/Madgwick",
                                "Madgwick's gradient-descent orientation filter, 6D or 9D");
  plugin.Add<MahonyComponent>("orientation/Mahony",
                              "Mahony's explicit complementary orientation filter, 6D or 9D");
  plugin.Add<MekfComponent>(
      "orientation/Mekf",
      "The hand paper's MEKF with plausibility checks, covariance and diagnostics");
  plugin.Add<OrientationErrorComponent>(
      "orientation/OrientationError",
      "BROAD's total, inclination and heading error of an estimate against a reference");
}
