// File: canopen/testing/scripted_node.h
//
// For the plugin's tests only: a CANopen node scripted by hand on its own endpoint of a virtual
// bus. It answers NMT reset with boot-up and NMT start with operational, expedited SDO requests
// from a table of values (uploads from the table, downloads into it), applies RPDO1's controlword
// to a CiA 402 state machine, and at each SYNC sends TPDO1 and TPDO2 (statusword, mode display,
// position, velocity as the test set them), each PDO by the COB-ID and map written into its table
// (0x1400/0x1600, 0x1800/0x1A00); heartbeats every `heartbeat_period` while beating.
// Not the simulated iPOS drive (plugins/canopen/ipos_sim): no motor model, no PDO engine, no
// access rights; the test decides what the node says.
//
// Example:
//   ScriptedNode node("virtual:t1", 3);
//   node.Respond(now);   // after the master and the drive stepped at `now`
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "plexus/can/open.h"
#include "plexus/canopen/cia402.h"
#include "plexus/canopen/cob_id.h"
#include "plexus/canopen/nmt.h"
#include "plexus/canopen/pdo.h"
#include "plexus/canopen/sdo.h"

namespace plexus::canopen::testing {

class ScriptedNode {
 public:
  ScriptedNode(const std::string& url, NodeId node) : node_(node) {
    auto bus = can::OpenBus(url);
    EXPECT_TRUE(bus.ok()) << bus.status().message();
    bus_ = std::move(*bus);
    machine_.PowerOn();
    machine_.InitialisationDone();
    // What a CiA 402 servo reports (iPOS-like identity).
    objects_[{0x1000, 0}] = 0x00020192;
    objects_[{0x1018, 1}] = 0x000001A3;
    objects_[{0x1018, 2}] = 0x00001234;
    objects_[{0x1018, 3}] = 0x00000105;
    objects_[{0x1018, 4}] = 0x00C0FFEE;
  }

  // Everything the node received by `now`, answered at `now`.
  void Respond(TimeNs now) {
    while (std::optional<can::Frame> frame = bus_->Receive(now)) Handle(*frame, now);
    if (beating_ && heartbeat_period_ > 0 && operational_known_ && now >= next_heartbeat_) {
      Send(EncodeHeartbeat(node_, state_), now);
      next_heartbeat_ = now + heartbeat_period_;
    }
  }

  can::Bus& bus() { return *bus_; }
  DriveStateMachine& machine() { return machine_; }
  std::map<std::pair<std::uint16_t, std::uint8_t>, std::uint64_t>& objects() { return objects_; }
  std::uint64_t object(std::uint16_t index, std::uint8_t subindex) {
    return objects_[{index, subindex}];
  }
  void set_position(std::int32_t increments) { position_ = increments; }
  void set_velocity(std::int32_t units) { velocity_ = units; }
  void set_beating(bool beating) { beating_ = beating; }
  // Bits ORed into every statusword sent (target reached 0x0400, ...).
  void set_statusword_bits(std::uint16_t bits) { statusword_bits_ = bits; }
  // Statusword bit 12 (set-point acknowledge) follows controlword bit 4 of the last RPDO, as a
  // profile position drive's handshake does; off: bit 12 never shows.
  void set_acknowledge_setpoints(bool acknowledge) { acknowledge_setpoints_ = acknowledge; }
  // The next `count` SDO requests go unanswered (a node too busy, a lost frame).
  void IgnoreSdoRequests(int count) { ignore_sdo_ = count; }
  std::uint16_t last_controlword() const { return controlword_; }
  std::int32_t last_target() const { return target_; }
  int sdo_requests() const { return sdo_requests_; }
  int rpdos() const { return rpdos_; }

 private:
  void Handle(const can::Frame& frame, TimeNs now) {
    if (frame.error) return;
    if (frame.id == 0x000 && frame.dlc == 2 && (frame.data[1] == 0 || frame.data[1] == node_)) {
      const auto command = static_cast<NmtCommand>(frame.data[0]);
      if (command == NmtCommand::kResetCommunication || command == NmtCommand::kResetNode) {
        state_ = NmtState::kPreOperational;
        operational_known_ = true;
        Send(EncodeHeartbeat(node_, NmtState::kBootUp), now);
        next_heartbeat_ = now + heartbeat_period_;
      } else if (command == NmtCommand::kStart) {
        state_ = NmtState::kOperational;
      }
      return;
    }
    if (frame.id == CobId(Service::kSdoRequest, node_)) {
      ++sdo_requests_;
      if (ignore_sdo_ > 0) {
        --ignore_sdo_;
        return;
      }
      AnswerSdo(frame, now);
      return;
    }
    std::optional<PdoMap> rpdo1 = Pdo(PdoDirection::kReceive, 1);
    if (rpdo1 && frame.id == PdoCobId(PdoDirection::kReceive, 1) &&
        state_ == NmtState::kOperational) {
      ++rpdos_;
      std::array<std::uint64_t, kMaxPdoMappingEntries> values{};
      const std::size_t count = rpdo1->entries().size();
      if (!rpdo1->Unpack(frame, std::span(values.data(), count))) return;
      for (std::size_t i = 0; i < count; ++i) {
        if (rpdo1->entries()[i].index == kControlwordIndex) {
          controlword_ = static_cast<std::uint16_t>(values[i]);
        } else {
          target_ = static_cast<std::int32_t>(values[i]);
        }
      }
      int applied = 0;
      machine_.ApplyControlword(controlword_, &applied);
      return;
    }
    if (frame.id == CobId(Service::kSync, 0) && state_ == NmtState::kOperational) {
      for (int number : {1, 2}) SendTpdo(number, now);
    }
  }

  // The COB-ID PDO `number` has in the table (its predefined one until written).
  std::uint32_t PdoCobId(PdoDirection direction, int number) {
    const auto found = objects_.find({PdoCommunicationIndex(direction, number), 1});
    return found == objects_.end() ? DefaultPdoCobId(direction, number, node_)
                                   : static_cast<std::uint32_t>(found->second);
  }
  // The map of PDO `number` as the table has it (the predefined iPOS-like one until written), or
  // nullopt while the PDO is invalid.
  std::optional<PdoMap> Pdo(PdoDirection direction, int number) {
    if (PdoCobId(direction, number) & pdo_communication::kInvalidBit) return std::nullopt;
    const std::uint16_t mapping = PdoMappingIndex(direction, number);
    if (!objects_.contains({mapping, 0})) return DefaultMap(direction, number);
    std::vector<PdoMappingEntry> entries;
    for (std::uint8_t sub = 1; sub <= objects_[{mapping, 0}]; ++sub) {
      entries.push_back(
          PdoMappingEntry::Decode(static_cast<std::uint32_t>(objects_[{mapping, sub}])));
    }
    Result<PdoMap> map = PdoMap::Create(entries);
    EXPECT_TRUE(map.ok()) << map.status().message();
    return map.ok() ? std::optional<PdoMap>(*map) : std::nullopt;
  }

  static PdoMap DefaultMap(PdoDirection direction, int number) {
    if (direction == PdoDirection::kReceive) {
      return *PdoMap::Create({{kControlwordIndex, 0, 16}, {0x607A, 0, 32}});
    }
    if (number == 1) {
      return *PdoMap::Create({{kStatuswordIndex, 0, 16}, {kModesOfOperationDisplayIndex, 0, 8}});
    }
    return *PdoMap::Create({{0x6064, 0, 32}, {0x606C, 0, 32}});
  }

  void SendTpdo(int number, TimeNs now) {
    const std::optional<PdoMap> map = Pdo(PdoDirection::kTransmit, number);
    if (!map) return;
    std::vector<std::uint64_t> values;
    for (const PdoMappingEntry& entry : map->entries()) {
      switch (entry.index) {
        case kStatuswordIndex:
          values.push_back(machine_.statusword() | statusword::kVoltageEnabled | statusword_bits_ |
                           (acknowledge_setpoints_ && (controlword_ & 0x0010) ? 0x1000 : 0));
          break;
        case kModesOfOperationDisplayIndex:
          values.push_back(objects_[{kModesOfOperationDisplayIndex, 0}]);
          break;
        case 0x6064:
          values.push_back(static_cast<std::uint32_t>(position_));
          break;
        default:
          values.push_back(static_cast<std::uint32_t>(velocity_));
          break;
      }
    }
    can::Frame frame;
    frame.id = PdoCobId(PdoDirection::kTransmit, number) & can::kMaxStandardId;
    map->Pack(values, frame);
    Send(frame, now);
  }

  void AnswerSdo(const can::Frame& frame, TimeNs now) {
    const std::uint32_t response = CobId(Service::kSdoResponse, node_);
    const std::uint16_t index = SdoIndex(frame);
    const std::uint8_t subindex = SdoSubindex(frame);
    const std::uint8_t specifier = sdo_command::Specifier(frame.data[0]);
    if (specifier == sdo_command::kInitiateUpload) {
      auto found = objects_.find({index, subindex});
      if (found == objects_.end()) {
        Send(EncodeSdoAbort(response, index, subindex, sdo_abort::kObjectDoesNotExist), now);
        return;
      }
      // Expedited, size indicated, 4 bytes.
      Send(EncodeSdoFrame(response, 0x43, index, subindex,
                          static_cast<std::uint32_t>(found->second)),
           now);
      return;
    }
    if (specifier == sdo_command::kInitiateDownload) {
      const int unused = (frame.data[0] >> 2) & 0x3;
      const std::uint32_t mask = 0xFFFFFFFFu >> (8 * unused);
      std::uint64_t value = SdoPayload(frame) & mask;
      objects_[{index, subindex}] = value;
      if (index == 0x6060) objects_[{0x6061, 0}] = value;  // the mode takes effect at once
      if (index == 0x1017) heartbeat_period_ = static_cast<TimeNs>(value) * 1'000'000;
      Send(
          EncodeSdoFrame(response, sdo_command::kInitiateDownloadResponse << 5, index, subindex, 0),
          now);
    }
  }

  void Send(const can::Frame& frame, TimeNs now) { bus_->Send(frame, now); }

  NodeId node_;
  std::unique_ptr<can::Bus> bus_;
  DriveStateMachine machine_;
  std::map<std::pair<std::uint16_t, std::uint8_t>, std::uint64_t> objects_;
  NmtState state_ = NmtState::kPreOperational;
  bool operational_known_ = false;
  bool beating_ = true;
  TimeNs heartbeat_period_ = 0;
  TimeNs next_heartbeat_ = 0;
  std::int32_t position_ = 0;
  std::int32_t velocity_ = 0;
  std::uint16_t controlword_ = 0;
  std::int32_t target_ = 0;
  std::uint16_t statusword_bits_ = 0;
  bool acknowledge_setpoints_ = true;
  int ignore_sdo_ = 0;
  int sdo_requests_ = 0;
  int rpdos_ = 0;
};

}  // namespace plexus::canopen::testing
