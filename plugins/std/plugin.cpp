// The plexus_std plugin: every component type of plugins/std, registered in one place.
#include "plexus/plugin.h"

#include "std/csv_recorder/csv_recorder.h"
#include "std/delay/delay.h"
#include "std/first_order_plant/first_order_plant.h"
#include "std/fractional_pi/fractional_pi.h"
#include "std/gain/gain.h"
#include "std/pid/pid.h"
#include "std/rls_identification/rls_first_order.h"
#include "std/signal_source/signal_source.h"
#include "std/tuning/coordinate_descent_tuner.h"
#include "std/watchdog/watchdog.h"

PLEXUS_PLUGIN("plexus_std", "0.1.0") {
  using namespace plexus::std_blocks;
  plugin.Add<SignalSource>("std/SignalSource",
                           "Deterministic step, ramp, sine, square or linear chirp signal");
  plugin.Add<Gain>("std/Gain", "y = clamp(gain * u + bias, output_min, output_max)");
  plugin.Add<FirstOrderPlant>("std/FirstOrderPlant",
                              "First-order lag tau dy/dt = gain u - y, exact discretization");
  plugin.Add<Pid>("std/Pid",
                  "PID with limits, anti-windup, filtered derivative, feedforward, gain schedules");
  plugin.Add<FractionalPi>(
      "std/FractionalPi",
      "Fractional-order PI kp + ki s^-lambda: Grünwald-Letnikov or Oustaloup, limits, anti-windup");
  plugin.Add<RlsFirstOrder>(
      "std/RlsFirstOrder",
      "On-line RLS identification of a first-order plant's gain and time constant");
  plugin.Add<Delay>("std/Delay", "One-step delay z^-1 that breaks feedback loops");
  plugin.Add<CoordinateDescentTuner>(
      "std/CoordinateDescentTuner",
      "Tunes a PID's gains on the running graph by coordinate descent (PneuNet Algorithm 1)");
  plugin.Add<CsvRecorder>("std/CsvRecorder",
                          "Records topics of any type to CSV, one file per topic, nothing lost");
  plugin.Add<Watchdog>("std/Watchdog",
                       "Interlock: trips on a silent topic or on any sample of a fault topic");
}
