// pneunet_board_sim: the PneuNet rig's board on a pseudo-terminal, with pneunet/Actuator's model
// behind it, for running a graph with pneunet/RigDriver without the rig (and for graph-level
// tests of it). Prints the serial device to use on its first line of stdout, then plays the
// firmware (PROTOCOL.md): the valve duty the board applies drives the model, the model's flex
// sensor resistance goes back as readings every 10 ms. Flags inject the faults the driver must
// survive. --link makes a symbolic link to the device, as udev's /dev/serial/by-id/ ones, so
// that a graph can name it before the simulator runs; "ready" on stderr says it serves. The
// faults' times count from the host's first command (a driver sends one as it connects), so that
// they fall at the same point of the host's run however long the host took to start; --duration
// counts from the simulator's start.
//
//   pneunet_board_sim [--link PATH] [--duration S] [--seed N] [--divider-resistor OHM]
//                     [--corrupt-every N] [--silent-at S --silent-for S] [--reset-at S]
//                     [--hangup-at S]
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/serial/board_sim.h"
#include "plexus/testing/component_harness.h"
#include "pneunet/actuator/actuator.h"
#include "pneunet/rig_driver/simulated_board.h"

namespace {

using plexus::pneunet::SimulatedBoard;

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kProgram = "pneunet_board_sim";
  double divider_resistor = 47000.0;
  const plexus::serial::BoardSimFlag flags[] = {{"--divider-resistor", &divider_resistor}};
  plexus::Result<plexus::serial::BoardSimOptions> parsed =
      plexus::serial::ParseBoardSimOptions(argc, argv, flags);
  if (!parsed.ok()) {
    return plexus::serial::BoardSimUsage(kProgram, "[--divider-resistor OHM]", parsed.message());
  }
  const plexus::serial::BoardSimOptions options = *std::move(parsed);

  SimulatedBoard board;
  if (!plexus::serial::AnnounceBoardDevice(kProgram, options, board.slave_path()).ok()) return 1;
  board.Reset(0x01);  // power-on

  plexus::testing::ComponentHarness actuator(std::make_unique<plexus::pneunet::Actuator>(),
                                             "actuator");
  if (const plexus::Status status = actuator.Start({.simulated = true, .seed = options.seed});
      !status.ok()) {
    std::fprintf(stderr, "pneunet_board_sim: %s\n", status.message().c_str());
    return 1;
  }
  const plexus::pneunet::rig::Divider divider{.resistor = divider_resistor};
  plexus::serial::ServeBoardSim(
      kProgram, options, board.slave_path(), std::chrono::milliseconds(10),
      {// The host's first command (a driver sends one as it connects).
       .host_started =
           [&](std::chrono::steady_clock::time_point) {
             const std::vector<SimulatedBoard::Command> commands = board.Commands();
             return commands.empty() ? std::nullopt : std::optional(commands.front().received);
           },
       .hangup = [&] { board.Hangup(); },
       .reset =
           [&] {
             board.SendRaw("$S,1");  // cut short by the reset, as a real reset mid-line
             board.Reset(0x02);
           },
       .tick =
           [&](std::int64_t k, double t, bool silent) {
             plexus::msg::Scalar duty;
             duty.value(board.applied_duty_permille() / 10.0);
             actuator.Feed("duty", duty);
             actuator.Step(plexus::SecondsToNs(t));
             const double ohms = actuator.Latest<plexus::msg::Scalar>("resistance").value();
             const std::uint32_t adc = plexus::pneunet::rig::OhmsToAdc(ohms, divider);
             if (silent) return;
             if (options.corrupt_every > 0 &&
                 k % options.corrupt_every == options.corrupt_every - 1) {
               board.SendDamagedReading(adc);
             } else {
               board.SendReading(adc);
             }
           }});
  return 0;
}
