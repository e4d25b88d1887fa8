// File: common/serial/board_sim.h
//
// What the simulated boards' programs (neck_imu_sim, pneunet_board_sim) share: the flags every
// one takes (--link, --duration, --seed and the injected faults), the udev-like symbolic link to
// the pseudo-terminal, and the serve loop that plays the faults on the clock of the host's first
// sign of life, so that they fall at the same point of the host's run however long it took to
// start. Each program adds its own number flags and its own work per tick.
//
// Example:
//   double resistor = 47000.0;
//   const BoardSimFlag extra[] = {{"--divider-resistor", &resistor}};
//   Result<BoardSimOptions> options = ParseBoardSimOptions(argc, argv, extra);
//   if (!options.ok()) return BoardSimUsage("pneunet_board_sim", "[--divider-resistor OHM]", ...);
//   if (!AnnounceBoardDevice("pneunet_board_sim", *options, board.slave_path()).ok()) return 1;
//   ServeBoardSim("pneunet_board_sim", *options, board.slave_path(), 10ms, hooks);
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "plexus/result.h"

namespace plexus::serial {

struct BoardSimOptions {
  std::string link;       // a symbolic link to the device, made while serving; empty: none
  double duration = 1e9;  // s, from the simulator's start
  std::uint64_t seed = 0;
  int corrupt_every = 0;  // every Nth message damaged; 0: none
  // The faults, in seconds since the host's first sign of life.
  std::optional<double> silent_at, reset_at, hangup_at;
  double silent_for = 1.0;
};

// A program's own number flag: where its value goes, and whether it may be negative (angles).
struct BoardSimFlag {
  const char* name;
  double* value;
  bool negative_ok = false;
};

// Reads `--flag value` pairs: the common ones and `extra`. Numbers must be finite and, but for
// the extra flags marked negative_ok, >= 0; an unknown flag gets the list of the known ones.
Result<BoardSimOptions> ParseBoardSimOptions(int argc, char** argv,
                                             std::span<const BoardSimFlag> extra = {});

// Prints "`program`: `problem`" and the usage (the common flags, then `extra_usage`) on stderr;
// returns the exit code 2.
int BoardSimUsage(const char* program, const char* extra_usage, const std::string& problem);

// Prints `device` on stdout's first line and makes options.link point to it, replacing it
// atomically as udev does so that a driver never sees a half-made link. On failure says why on
// stderr and returns the error.
Status AnnounceBoardDevice(const char* program, const BoardSimOptions& options,
                           const std::string& device);

// What a program does in ServeBoardSim's loop.
struct BoardSimHooks {
  // The host's first sign of life, if it has shown one by `tick` (the faults' clock starts then).
  std::function<std::optional<std::chrono::steady_clock::time_point>(
      std::chrono::steady_clock::time_point tick)>
      host_started;
  std::function<void()> hangup;  // --hangup-at is due: the loop ends after it
  std::function<void()> reset;   // --reset-at is due, once
  // Tick k, at t seconds since the start; `silent` while --silent-at/--silent-for say so.
  std::function<void(std::int64_t k, double t, bool silent)> tick;
};

// Says "ready" on stderr, then runs the hooks every `period` on the wall clock until
// options.duration passes or the hangup, and removes options.link (the board unplugged).
void ServeBoardSim(const char* program, const BoardSimOptions& options, const std::string& device,
                   std::chrono::nanoseconds period, const BoardSimHooks& hooks);

}  // namespace plexus::serial
