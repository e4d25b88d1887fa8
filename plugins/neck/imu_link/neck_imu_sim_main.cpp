// neck_imu_sim: the neck's Arduino and MPU-9250 on a pseudo-terminal, speaking both modes of
// PROTOCOL.md, for running a graph with neck/ImuLink on the wall clock without the robot (and
// for graphs' tests of it). Prints the serial device on its first line of stdout, boots (silent
// for --boot-delay, the real board's calibration, then the banner) and reports a static pose or
// one that turns: the neck tilted by --inclination towards --orientation (deg), which with
// --sweep-period S goes once round every S seconds; with white noise on each sensor. --link makes
// a symbolic link to the device, as udev's /dev/serial/by-id/ ones, so that a graph can name it
// before the simulator runs; "ready" on stderr says it serves. The faults' times count from the
// host's first request or HELLO.
//
//   neck_imu_sim [--link PATH] [--duration S] [--seed N] [--boot-delay S]
//                [--inclination DEG] [--orientation DEG] [--sweep-period S]
//                [--accel-noise M/S2] [--gyro-noise RAD/S] [--mag-noise UT]
//                [--corrupt-every N] [--silent-at S --silent-for S] [--reset-at S]
//                [--hangup-at S]
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "common/serial/board_sim.h"
#include "neck/imu_link/simulated_imu.h"
#include "std/common/random.h"

namespace {

using plexus::neck::SimulatedImu;
namespace imu = plexus::neck::imu;
using Matrix = std::array<std::array<double, 3>, 3>;
using Vector = std::array<double, 3>;

constexpr double kDeg = M_PI / 180.0;
// The earth's field near Madrid, in a z-up frame: 25 uT north (x), 37 uT down.
constexpr Vector kEarthField = {25.0, 0.0, -37.0};
// What the simulated AK8963's fuse ROM says (SimulatedImu's INFO).
constexpr std::array<int, 3> kAsa = {176, 177, 165};

// The flags of this board's own, beside BoardSimOptions' common ones.
struct SimFlags {
  double boot_delay = 1.0;
  double inclination = 0.0, orientation = 0.0, sweep_period = 0.0;
  double accel_noise = 0.02, gyro_noise = 0.002, mag_noise = 0.3;
};

// The neck tip's sensor-to-earth rotation: a tilt by `inclination` towards `orientation` (from
// the x axis, counter-clockwise), about the horizontal axis perpendicular to that direction
// (Rodrigues' formula).
Matrix Tilt(double inclination, double orientation) {
  const Vector k = {-std::sin(orientation), std::cos(orientation), 0.0};
  const double c = std::cos(inclination), s = std::sin(inclination);
  Matrix r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r[i][j] = (i == j ? c : 0.0) + (1 - c) * k[i] * k[j];
  }
  r[0][1] -= s * k[2];
  r[0][2] += s * k[1];
  r[1][0] += s * k[2];
  r[1][2] -= s * k[0];
  r[2][0] -= s * k[1];
  r[2][1] += s * k[0];
  return r;
}

Vector ToBody(const Matrix& r, const Vector& earth) {  // R^T v
  Vector body{};
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) body[j] += r[i][j] * earth[i];
  }
  return body;
}

std::int16_t Raw(double value) {
  return static_cast<std::int16_t>(std::clamp(std::lround(value), -32768L, 32767L));
}

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kProgram = "neck_imu_sim";
  SimFlags sim;
  const plexus::serial::BoardSimFlag flags[] = {{"--boot-delay", &sim.boot_delay},
                                                {"--inclination", &sim.inclination, true},
                                                {"--orientation", &sim.orientation, true},
                                                {"--sweep-period", &sim.sweep_period},
                                                {"--accel-noise", &sim.accel_noise},
                                                {"--gyro-noise", &sim.gyro_noise},
                                                {"--mag-noise", &sim.mag_noise}};
  plexus::Result<plexus::serial::BoardSimOptions> parsed =
      plexus::serial::ParseBoardSimOptions(argc, argv, flags);
  if (!parsed.ok()) {
    return plexus::serial::BoardSimUsage(
        kProgram,
        "[--boot-delay S] [--inclination DEG] [--orientation DEG] [--sweep-period S] "
        "[--accel-noise M/S2] [--gyro-noise RAD/S] [--mag-noise UT]",
        parsed.message());
  }
  const plexus::serial::BoardSimOptions options = *std::move(parsed);

  SimulatedImu board;
  if (!plexus::serial::AnnounceBoardDevice(kProgram, options, board.slave_path()).ok()) return 1;

  // The pose at t seconds since boot.
  const auto pose = [&](double t) {
    const double sweep = sim.sweep_period > 0 ? 2 * M_PI * t / sim.sweep_period : 0.0;
    return Tilt(sim.inclination * kDeg, sim.orientation * kDeg + sweep);
  };
  plexus::std_blocks::SeededRandom random(options.seed);
  int samples = 0;
  board.set_sample_source([&](double t) {
    const Matrix r = pose(t);
    const Vector gravity = ToBody(r, {0.0, 0.0, imu::kStandardGravity});
    const Vector field = ToBody(r, kEarthField);
    // Body rates from the pose's derivative: skew(w) = R^T dR/dt.
    constexpr double h = 1e-3;
    const Matrix before = pose(t - h), after = pose(t + h);
    Matrix derivative{};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k)
          derivative[i][j] += r[k][i] * (after[k][j] - before[k][j]) / (2 * h);
      }
    }
    const Vector rate = {derivative[2][1], derivative[0][2], derivative[1][0]};
    imu::Sample sample{.scales = imu::kScaleMag16Bit};
    const double accel_lsb = 2.0 / 32768.0 * imu::kStandardGravity;
    const double gyro_lsb = 250.0 / 32768.0 * kDeg;
    // The AK8963's axes: x = body y, y = body x, z = -body z.
    const Vector ak = {field[1], field[0], -field[2]};
    for (int axis = 0; axis < 3; ++axis) {
      sample.accel[axis] = Raw((gravity[axis] + sim.accel_noise * random.Normal()) / accel_lsb);
      sample.gyro[axis] = Raw((rate[axis] + sim.gyro_noise * random.Normal()) / gyro_lsb);
      const double adjust = (kAsa[axis] - 128) * 0.5 / 128.0 + 1.0;
      sample.mag[axis] = Raw((ak[axis] + sim.mag_noise * random.Normal()) / (0.15 * adjust));
    }
    // The magnetometer's 100 Hz: every other sample is new.
    sample.status = (samples++ % 2 == 0) ? imu::kStatusMagNew : 0;
    return sample;
  });
  board.set_angles_source([&](double t) {
    const double orientation =
        sim.orientation + (sim.sweep_period > 0 ? 360.0 * t / sim.sweep_period : 0.0);
    return imu::LegacyReading{
        .inclination = sim.inclination,
        .orientation = std::fmod(std::fmod(orientation, 360.0) + 360.0, 360.0)};
  });
  board.DamageEvery(options.corrupt_every);

  const auto boot = [&] {
    board.Boot(std::chrono::milliseconds(std::lround(sim.boot_delay * 1000)));
  };
  boot();
  bool silent = false;
  plexus::serial::ServeBoardSim(
      kProgram, options, board.slave_path(), std::chrono::milliseconds(10),
      {.host_started =
           [&](std::chrono::steady_clock::time_point tick) {
             return board.hellos_received() > 0 || board.requests_received() > 0
                        ? std::optional(tick)
                        : std::nullopt;
           },
       .hangup = [&] { board.Hangup(); },
       .reset =
           [&] {
             board.SendRaw(std::string("\x03\x10\x03", 3));  // a frame cut short by the reset
             boot();
           },
       .tick =
           [&](std::int64_t, double, bool should_be_silent) {
             if (should_be_silent != silent) {
               should_be_silent ? board.Silence() : board.Speak();
               silent = should_be_silent;
             }
           }});
  return 0;
}
