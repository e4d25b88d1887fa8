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
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <thread>

#include "neck/imu_link/simulated_imu.h"
#include "plexus/result.h"
#include "std/common/random.h"

namespace {

using plexus::neck::SimulatedImu;
namespace imu = plexus::neck::imu;
using Clock = std::chrono::steady_clock;
using Matrix = std::array<std::array<double, 3>, 3>;
using Vector = std::array<double, 3>;

constexpr double kDeg = M_PI / 180.0;
// The earth's field near Madrid, in a z-up frame: 25 uT north (x), 37 uT down.
constexpr Vector kEarthField = {25.0, 0.0, -37.0};
// What the simulated AK8963's fuse ROM says (SimulatedImu's INFO).
constexpr std::array<int, 3> kAsa = {176, 177, 165};

struct Options {
  std::string link;
  double duration = 1e9;
  std::uint64_t seed = 0;
  double boot_delay = 1.0;
  double inclination = 0.0, orientation = 0.0, sweep_period = 0.0;
  double accel_noise = 0.02, gyro_noise = 0.002, mag_noise = 0.3;
  int corrupt_every = 0;
  std::optional<double> silent_at, reset_at, hangup_at;
  double silent_for = 1.0;
};

int Usage(const char* problem) {
  std::fprintf(stderr,
               "neck_imu_sim: %s\nusage: neck_imu_sim [--link PATH] [--duration S] [--seed N] "
               "[--boot-delay S] [--inclination DEG] [--orientation DEG] [--sweep-period S] "
               "[--accel-noise M/S2] [--gyro-noise RAD/S] [--mag-noise UT] [--corrupt-every N] "
               "[--silent-at S --silent-for S] [--reset-at S] [--hangup-at S]\n",
               problem);
  return 2;
}

plexus::Result<Options> Parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return plexus::Status::InvalidArgument(flag + " needs a value");
    if (flag == "--link") {
      options.link = argv[++i];
      continue;
    }
    char* end = nullptr;
    const double value = std::strtod(argv[++i], &end);
    const bool signed_ok = flag == "--inclination" || flag == "--orientation";
    if (*end != '\0' || !std::isfinite(value) || (value < 0 && !signed_ok)) {
      return plexus::Status::InvalidArgument(flag + " takes a number" + (signed_ok ? "" : " >= 0") +
                                             ", not \"" + argv[i] + "\"");
    }
    if (flag == "--duration")
      options.duration = value;
    else if (flag == "--seed")
      options.seed = static_cast<std::uint64_t>(value);
    else if (flag == "--boot-delay")
      options.boot_delay = value;
    else if (flag == "--inclination")
      options.inclination = value;
    else if (flag == "--orientation")
      options.orientation = value;
    else if (flag == "--sweep-period")
      options.sweep_period = value;
    else if (flag == "--accel-noise")
      options.accel_noise = value;
    else if (flag == "--gyro-noise")
      options.gyro_noise = value;
    else if (flag == "--mag-noise")
      options.mag_noise = value;
    else if (flag == "--corrupt-every")
      options.corrupt_every = static_cast<int>(value);
    else if (flag == "--silent-at")
      options.silent_at = value;
    else if (flag == "--silent-for")
      options.silent_for = value;
    else if (flag == "--reset-at")
      options.reset_at = value;
    else if (flag == "--hangup-at")
      options.hangup_at = value;
    else
      return plexus::Status::InvalidArgument(
          "unknown flag " + flag +
          "; flags: --link --duration --seed --boot-delay --inclination --orientation "
          "--sweep-period --accel-noise --gyro-noise --mag-noise --corrupt-every --silent-at "
          "--silent-for --reset-at --hangup-at");
  }
  return options;
}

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
  plexus::Result<Options> parsed = Parse(argc, argv);
  if (!parsed.ok()) return Usage(parsed.message().c_str());
  const Options options = *std::move(parsed);

  SimulatedImu board;
  std::printf("%s\n", board.slave_path().c_str());
  std::fflush(stdout);
  if (!options.link.empty()) {
    // Replaced atomically, as udev does, so that a driver never sees a half-made link.
    const std::string temporary = options.link + ".new";
    std::error_code failed;
    std::filesystem::remove(temporary, failed);
    std::filesystem::create_symlink(board.slave_path(), temporary, failed);
    if (!failed) std::filesystem::rename(temporary, options.link, failed);
    if (failed) {
      std::fprintf(stderr, "neck_imu_sim: cannot link %s to %s: %s\n", options.link.c_str(),
                   board.slave_path().c_str(), failed.message().c_str());
      return 1;
    }
  }

  // The pose at t seconds since boot.
  const auto pose = [&](double t) {
    const double sweep = options.sweep_period > 0 ? 2 * M_PI * t / options.sweep_period : 0.0;
    return Tilt(options.inclination * kDeg, options.orientation * kDeg + sweep);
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
      sample.accel[axis] = Raw((gravity[axis] + options.accel_noise * random.Normal()) / accel_lsb);
      sample.gyro[axis] = Raw((rate[axis] + options.gyro_noise * random.Normal()) / gyro_lsb);
      const double adjust = (kAsa[axis] - 128) * 0.5 / 128.0 + 1.0;
      sample.mag[axis] = Raw((ak[axis] + options.mag_noise * random.Normal()) / (0.15 * adjust));
    }
    // The magnetometer's 100 Hz: every other sample is new.
    sample.status = (samples++ % 2 == 0) ? imu::kStatusMagNew : 0;
    return sample;
  });
  board.set_angles_source([&](double t) {
    const double orientation =
        options.orientation + (options.sweep_period > 0 ? 360.0 * t / options.sweep_period : 0.0);
    return imu::LegacyReading{
        .inclination = options.inclination,
        .orientation = std::fmod(std::fmod(orientation, 360.0) + 360.0, 360.0)};
  });
  board.DamageEvery(options.corrupt_every);
  board.Boot(std::chrono::milliseconds(std::lround(options.boot_delay * 1000)));
  std::fprintf(stderr, "neck_imu_sim: ready on %s\n", board.slave_path().c_str());

  constexpr auto kTick = std::chrono::milliseconds(10);
  const Clock::time_point start = Clock::now();
  std::optional<Clock::time_point> host_start;
  bool reset_done = false, silent = false;
  for (std::int64_t k = 0;; ++k) {
    const Clock::time_point tick = start + k * kTick;
    std::this_thread::sleep_until(tick);
    if (std::chrono::duration<double>(tick - start).count() >= options.duration) break;
    if (!host_start && (board.hellos_received() > 0 || board.requests_received() > 0)) {
      host_start = tick;
    }
    const double host_t = host_start ? std::chrono::duration<double>(tick - *host_start).count()
                                     : -std::numeric_limits<double>::infinity();
    const auto due = [&](const std::optional<double>& at) { return at && host_t >= *at; };
    if (due(options.hangup_at)) {
      board.Hangup();
      break;
    }
    if (!reset_done && due(options.reset_at)) {
      board.SendRaw(std::string("\x03\x10\x03", 3));  // a frame cut short by the reset
      board.Boot(std::chrono::milliseconds(std::lround(options.boot_delay * 1000)));
      reset_done = true;
    }
    const bool should_be_silent =
        due(options.silent_at) && host_t < *options.silent_at + options.silent_for;
    if (should_be_silent != silent) {
      should_be_silent ? board.Silence() : board.Speak();
      silent = should_be_silent;
    }
  }
  if (!options.link.empty()) {
    std::error_code ignored;
    std::filesystem::remove(options.link, ignored);  // unplugged
  }
  return 0;
}
