// File: canopen/master/master.h
//
// canopen/Master: the CiA 301 master of one CAN bus. It opens the bus endpoint (any URL of
// plexus/can/open.h) in Configure() and owns it; the canopen/Cia402Drive components of the nodes
// on that bus attach to the same canopen::Network (network.h). Each step, at its rate, which is
// the SYNC rate, it
//   1. drains the bus and hands every frame to its node's inbox by COB-ID (TPDOs, SDO responses,
//      EMCY, heartbeats); frames for no attached node are counted, not kept, the first one logged;
//   2. consumes the nodes' heartbeats: a node silent for its consumer time, or never heard from
//      for a consumer time since it was armed, is a fault, logged once per loss and shown on its
//      link, so that its drive goes to its safe state;
//   3. watches the bus state: on bus-off every link says so (the drives go to their safe state),
//      a restart is requested `restart_after_ms` later, and once the bus is back every link's
//      generation changes, so every drive verifies its node again before it may move;
//   4. sends SYNC, then writes `sync` (which triggers the drives, so they step after it in the
//      same cycle) and `health`.
//
// Example (graph):
//   <component name="can_master" type="canopen/Master" rate="100">
//     <param name="bus" value="virtual:neck"/>
//     <output port="sync" topic="neck/sync"/>
//     <output port="health" topic="neck/bus_health"/>
//   </component>
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canopen/network/network.h"
#include "plexus/component.h"
#include "plexus/msg/canopen.h"

namespace plexus::canopen {

class Master final : public Component {
 public:
  Master();

  Status CheckParameters() const override;
  // "CANopen master of BUS": one master per bus.
  std::vector<Claim> Claims() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Cleanup() override;

  const Output<msg::CanopenSync>& sync() const { return sync_; }
  const Output<msg::CanopenBusHealth>& health() const { return health_; }

 private:
  void Dispatch(const can::Frame& frame, TimeNs now);
  void WatchBusState(TimeNs now);
  void WatchHeartbeats(TimeNs now);
  void SendSync(TimeNs now);
  void PublishHealth();

  const std::string& bus_url_ = DeclareString(
      "bus", {.doc = "the bus URL (socketcan:can0, virtual:NAME, cannelloni:udp://HOST:PORT, "
                     "candump:FILE; docs/can.md); drives name it without its ?options"});
  const std::int64_t& restart_after_ms_ = DeclareInteger(
      "restart_after_ms",
      {.default_value = 100,
       .min = 0,
       .max = 60'000,
       .unit = "ms",
       .doc = "after a bus-off, ask the controller to restart this long after; 0: never ask "
              "(the kernel's restart-ms or the backend restarts it)"});
  const std::int64_t& rx_queue_frames_ =
      DeclareInteger("rx_queue_frames", {.default_value = 1024,
                                         .min = 16,
                                         .max = 65536,
                                         .doc = "frames the endpoint keeps between two steps"});

  Output<msg::CanopenSync>& sync_ = DeclareOutput<msg::CanopenSync>(
      "sync", {.doc = "one sample per SYNC cycle, after the SYNC went out: the drives' trigger"});
  Output<msg::CanopenBusHealth>& health_ = DeclareOutput<msg::CanopenBusHealth>(
      "health", {.doc = "bus state, counters and each node's heartbeat, every SYNC cycle"});

  std::shared_ptr<Network> network_;
  can::Bus* bus_ = nullptr;
  can::BusState last_state_ = can::BusState::kErrorActive;
  bool first_step_ = true;
  std::optional<TimeNs> bus_off_since_;
  bool restart_requested_ = false;
  std::uint64_t generation_ = 0;
  std::uint64_t sync_count_ = 0;
  std::uint64_t unrouted_frames_ = 0;
  std::uint64_t restart_requests_ = 0;
  bool sync_sent_ = false;
  msg::CanopenBusHealth health_sample_;
};

}  // namespace plexus::canopen
