// The simulated iPOS drive (plugins/canopen/ipos_sim/simulated_ipos.cpp) of node 1, powered on at
// 0, on arbitrary frame sequences (frame_stream.h; a time unit is 1 ms, the drive's slow-loop
// period): Advance() to each frame's time, Handle(), then every output taken. Checked, as
// simulated_ipos.h promises: every frame the drive sends is a valid 11-bit frame, its SDO
// responses 8 bytes on 0x581; every data or remote frame is counted in frames_in; each malformed
// frame is counted per kind, the last one kept with a text naming the node; the motor's
// position and velocity stay finite numbers, whatever the dictionary was written with.
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "can/candump_format.h"
#include "canopen/ipos_sim/simulated_ipos.h"
#include "frame_stream.h"
#include "fuzz_support.h"

namespace {

namespace can = plexus::can;
namespace canopen = plexus::canopen;
using plexus::fuzz::Broken;
using plexus::ipos_sim::SimulatedIpos;

constexpr plexus::TimeNs kUnitNs = 1'000'000;

void DrainOutputs(SimulatedIpos& drive) {
  while (std::optional<can::Frame> out = drive.NextOutput()) {
    if (!out->Valid() || out->error) {
      char id[16];
      std::snprintf(id, sizeof id, "0x%X", out->id);
      Broken("the drive sends an invalid frame: " + can::FormatCansendFrame(*out) + " (id " + id +
             (out->extended ? ", 29-bit)" : ", 11-bit)"));
    }
    if (!out->extended && out->id == canopen::CobId(canopen::Service::kSdoResponse, 1) &&
        out->dlc != 8) {
      Broken("the drive sends an SDO response of DLC " + std::to_string(out->dlc));
    }
  }
}

void CheckState(const SimulatedIpos& drive) {
  if (!std::isfinite(drive.position_deg()) || !std::isfinite(drive.velocity_rpm())) {
    Broken("the motor's position or velocity is not a finite number");
  }
  const plexus::ipos_sim::SimulatedIposCounters& counters = drive.counters();
  const std::uint64_t errors =
      std::accumulate(counters.frame_errors.begin(), counters.frame_errors.end(), std::uint64_t{0});
  if (counters.FrameErrors() != errors) Broken("FrameErrors() is not the sum per kind");
  if ((errors > 0) != drive.last_error().has_value()) {
    Broken("the last malformed frame is not kept, or kept with none counted");
  }
  if (drive.last_error()) {
    const std::string text = plexus::ipos_sim::FrameErrorText(1, *drive.last_error());
    if (!text.starts_with("node 1: ")) Broken("a malformed frame's text: " + text);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  SimulatedIpos drive({.node = 1, .heartbeat_ms = 100});
  plexus::TimeNs now = 0;
  drive.PowerOn(now);
  DrainOutputs(drive);
  std::uint64_t handled = 0;
  plexus::fuzz::FrameStream stream({data, size}, {});
  while (std::optional<plexus::fuzz::StreamFrame> next = stream.Next()) {
    now += next->steps * kUnitNs;
    drive.Advance(now);
    DrainOutputs(drive);
    drive.Handle(next->frame, now);
    if (!next->frame.error) ++handled;
    if (drive.counters().frames_in != handled) Broken("a received frame not counted in frames_in");
    DrainOutputs(drive);
    CheckState(drive);
  }
  // What the last commands do over the next half second.
  for (int step = 0; step < 50; ++step) {
    now += 10 * kUnitNs;
    drive.Advance(now);
    DrainOutputs(drive);
  }
  CheckState(drive);
  return 0;
}
