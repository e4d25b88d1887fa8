// The plexus_neck plugin: every component type of plugins/neck, registered in one place.
#include "plexus/plugin.h"

#include "neck/imu_link/imu_link.h"
#include "neck/kinematics/kinematics_components.h"
#include "neck/simulated_neck/simulated_neck.h"
#include "neck/tilt/tilt_sensor.h"

PLEXUS_PLUGIN("plexus_neck", "0.1.0") {
  using namespace plexus::neck;
  plugin.Add<ImuLink>("neck/ImuLink",
                      "The neck's MPU-9250 on an Arduino over serial: legacy polling or a raw "
                      "9-axis stream");
  plugin.Add<InverseKinematics>(
      "neck/InverseKinematics",
      "soft neck: inclination and orientation to the three motor angles (eq. 1, spring spine)");
  plugin.Add<ForwardKinematics>(
      "neck/ForwardKinematics",
      "soft neck: three motor angles to inclination and orientation (eq. 1, Gauss-Newton)");
  plugin.Add<SimulatedNeck>(
      "neck/SimulatedNeck",
      "simulated soft neck: elastic cables, bending spring, payload, MPU-9250 at the tip");
  plugin.Add<TiltSensor>(
      "neck/TiltSensor",
      "The neck's inclination and orientation from its IMU's orientation, with the offsets' "
      "calibration");
}
