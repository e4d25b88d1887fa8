// canopen/Master (master.h).
#include "canopen/master/master.h"

#include <algorithm>
#include <utility>

#include "plexus/can/open.h"
#include "plexus/canopen/cob_id.h"

namespace plexus::canopen {

namespace {

msg::CanBusState ToMessage(can::BusState state) {
  switch (state) {
    case can::BusState::kErrorActive:
      return msg::CAN_BUS_ERROR_ACTIVE;
    case can::BusState::kErrorWarning:
      return msg::CAN_BUS_ERROR_WARNING;
    case can::BusState::kErrorPassive:
      return msg::CAN_BUS_ERROR_PASSIVE;
    case can::BusState::kBusOff:
      return msg::CAN_BUS_OFF;
  }
  return msg::CAN_BUS_OFF;
}

msg::CanopenHeartbeat ToMessage(HeartbeatHealth health) {
  switch (health) {
    case HeartbeatHealth::kWaiting:
      return msg::CANOPEN_HEARTBEAT_WAITING;
    case HeartbeatHealth::kAlive:
      return msg::CANOPEN_HEARTBEAT_ALIVE;
    case HeartbeatHealth::kNeverHeard:
      return msg::CANOPEN_HEARTBEAT_NEVER_HEARD;
    case HeartbeatHealth::kTimedOut:
      return msg::CANOPEN_HEARTBEAT_TIMED_OUT;
  }
  return msg::CANOPEN_HEARTBEAT_TIMED_OUT;
}

}  // namespace

Master::Master() { SetPeriodicTrigger(100.0); }

Status Master::CheckParameters() const {
  if (bus_url_.empty()) {
    return Status::InvalidArgument(
        "bus is empty; name a bus URL such as socketcan:can0 or virtual:neck");
  }
  return Status::Ok();
}

std::vector<Claim> Master::Claims() const {
  return {{.resource = "CANopen master of " + std::string(Network::KeyOf(bus_url_)),
           .parameter = "bus"}};
}

Status Master::Configure(const ConfigureContext&) {
  PLEXUS_ASSIGN_OR_RETURN(
      std::unique_ptr<can::Bus> bus,
      can::OpenBus(bus_url_, {.rx_queue_frames = static_cast<std::size_t>(rx_queue_frames_)}));
  bus_ = bus.get();
  network_ = Network::Get(bus_url_);
  if (Status attached = network_->AttachBus(std::move(bus), name()); !attached.ok()) {
    bus_ = nullptr;
    network_.reset();
    return attached;
  }
  return Status::Ok();
}

Status Master::Activate() {
  first_step_ = true;
  last_state_ = bus_->state();
  bus_off_since_.reset();
  restart_requested_ = false;
  return Status::Ok();
}

StepResult Master::Step(const StepContext& context) {
  const TimeNs now = context.now_ns;
  if (first_step_) {
    // Every attached node gets a consumer time from the first cycle on to be heard.
    for (NodeLink* link : network_->links()) link->consumer().Rearm(now);
    first_step_ = false;
  }
  while (std::optional<can::Frame> frame = bus_->Receive(now)) Dispatch(*frame, now);
  WatchBusState(now);
  WatchHeartbeats(now);
  SendSync(now);

  msg::CanopenSync sync;
  sync.count(sync_count_);
  sync.sent(sync_sent_);
  sync_.Write(sync);
  PublishHealth();
  return StepResult::kOk;
}

void Master::Cleanup() {
  if (network_ != nullptr) network_->DetachBus();
  network_.reset();
  bus_ = nullptr;
}

void Master::Dispatch(const can::Frame& frame, TimeNs now) {
  if (frame.error || frame.extended || frame.remote) return;  // the bus counts error frames
  NodeLink* link = network_->Route(frame.id);
  if (link == nullptr) {
    // Said once: another master's nodes or LSS would otherwise fill the log every cycle.
    if (unrouted_frames_++ == 0) {
      log().Warn(
          "bus %s: a frame on COB-ID 0x%03X (DLC %u) is for no node of this master; it and any "
          "others like it are dropped and counted in health.unrouted_frames",
          bus_->url().c_str(), frame.id, static_cast<unsigned>(frame.dlc));
    }
    return;
  }
  if (frame.id == CobId(Service::kHeartbeat, link->node())) link->consumer().Handle(frame, now);
  link->Push(frame);
}

void Master::WatchBusState(TimeNs now) {
  const can::BusState state = bus_->state();
  const can::BusCounters counters = bus_->counters();
  if (state == can::BusState::kBusOff && !bus_off_since_) {
    bus_off_since_ = now;
    restart_requested_ = false;
    for (NodeLink* link : network_->links()) link->SetBusOff(true);
    log().Error(
        "bus %s is bus-off (tx error counter %u): every drive goes to its safe state; %s",
        bus_->url().c_str(), static_cast<unsigned>(counters.tx_error_counter),
        restart_after_ms_ > 0 ? "a restart will be requested" : "waiting for the bus to restart");
  } else if (bus_off_since_ && state != can::BusState::kBusOff) {
    ++generation_;
    for (NodeLink* link : network_->links()) {
      link->SetBusOff(false);
      link->SetGeneration(generation_);
      link->consumer().Rearm(now);
    }
    log().Warn(
        "bus %s restarted after %.3f ms off: every node is verified again (generation "
        "%llu)",
        bus_->url().c_str(), NsToSeconds(now - *bus_off_since_) * 1e3,
        static_cast<unsigned long long>(generation_));
    bus_off_since_.reset();
  } else if (state != last_state_ && state != can::BusState::kBusOff) {
    log().Warn("bus %s is %s (tx error counter %u, rx error counter %u)", bus_->url().c_str(),
               can::BusStateName(state), static_cast<unsigned>(counters.tx_error_counter),
               static_cast<unsigned>(counters.rx_error_counter));
  }
  last_state_ = state;

  if (bus_off_since_ && !restart_requested_ && restart_after_ms_ > 0 &&
      now - *bus_off_since_ >= restart_after_ms_ * 1'000'000) {
    restart_requested_ = true;
    ++restart_requests_;
    if (Status asked = bus_->RequestRestart(); !asked.ok()) {
      log().Error("bus %s: restart after bus-off could not be requested: %s", bus_->url().c_str(),
                  asked.message().c_str());
    }
  }
}

void Master::WatchHeartbeats(TimeNs now) {
  for (NodeLink* link : network_->links()) {
    link->ApplyHeartbeatArming();
    if (!link->monitored()) {
      link->SetHeartbeat(HeartbeatHealth::kWaiting);
      continue;
    }
    // Silence during bus-off is the bus's fault, said once; the consumers start over after it.
    if (bus_off_since_) continue;
    if (std::optional<HeartbeatFault> fault = link->consumer().Poll(now)) {
      link->SetHeartbeatFault(*fault);
      log().Error("bus %s: %s (drive \"%s\")", bus_->url().c_str(),
                  HeartbeatFaultText(*fault).c_str(), link->owner().c_str());
    }
    link->SetHeartbeat(link->consumer().Health(now));
  }
}

void Master::SendSync(TimeNs now) {
  sync_sent_ = false;
  if (bus_off_since_) return;
  if (bus_->Send(can::Frame::Standard(CobId(Service::kSync, 0), {}), now) ==
      can::SendResult::kQueued) {
    ++sync_count_;
    sync_sent_ = true;
  }
}

void Master::PublishHealth() {
  const can::BusCounters counters = bus_->counters();
  msg::CanopenBusHealth& health = health_sample_;
  health.state(ToMessage(bus_->state()));
  health.tx_frames(counters.tx_frames);
  health.rx_frames(counters.rx_frames);
  health.tx_dropped(counters.tx_dropped);
  health.rx_dropped(counters.rx_dropped);
  health.error_frames(counters.error_frames);
  health.bus_off(counters.bus_off);
  health.restarts(counters.restarts);
  health.restart_requests(restart_requests_);
  health.tx_error_counter(counters.tx_error_counter);
  health.rx_error_counter(counters.rx_error_counter);
  health.sync_count(sync_count_);
  health.generation(generation_);
  health.unrouted_frames(unrouted_frames_);
  const std::size_t count = std::min(network_->links().size(), health.nodes().size());
  health.node_count(static_cast<std::uint16_t>(count));
  for (std::size_t i = 0; i < count; ++i) {
    const NodeLink& link = *network_->links()[i];
    msg::CanopenNodeHealth& node = health.nodes()[i];
    node.node(link.node());
    node.heartbeat(ToMessage(link.heartbeat()));
    node.nmt_state(link.nmt_state() ? static_cast<std::uint8_t>(*link.nmt_state()) : 0xFF);
    node.heartbeats(link.consumer().heartbeats());
    node.boot_ups(link.consumer().boot_ups());
    node.heartbeat_faults(link.consumer().faults());
    node.inbox_dropped(link.inbox_dropped());
  }
  health_.Write(health);
}

}  // namespace plexus::canopen
