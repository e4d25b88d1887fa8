#include "plexus/canopen/pdo.h"

#include <algorithm>
#include <string>

#include "text.h"

namespace plexus::canopen {

using internal::Hex;
using internal::ObjectText;
namespace comm = pdo_communication;

std::string TransmissionTypeText(std::uint8_t type) {
  using namespace transmission_type;
  if (type == kSynchronousAcyclic) return "synchronous, acyclic";
  if (type == kEverySync) return "synchronous, every SYNC";
  if (type <= kMaxSyncCount) return "synchronous, every " + std::to_string(type) + " SYNCs";
  if (type == kRtrSynchronous) return "synchronous, on RTR";
  if (type == kRtrEvent) return "event-driven, on RTR";
  if (type == kEventManufacturer) return "event-driven (manufacturer-specific)";
  if (type == kEventProfile) return "event-driven (device profile)";
  return "reserved (" + std::to_string(type) + ")";
}

std::uint32_t DefaultPdoCobId(PdoDirection direction, int number, NodeId node) {
  static constexpr Service kTransmit[] = {Service::kTpdo1, Service::kTpdo2, Service::kTpdo3,
                                          Service::kTpdo4};
  static constexpr Service kReceive[] = {Service::kRpdo1, Service::kRpdo2, Service::kRpdo3,
                                         Service::kRpdo4};
  if (number < 1 || number > 4) return comm::kInvalidBit;  // no default beyond the fourth
  return CobId((direction == PdoDirection::kTransmit ? kTransmit : kReceive)[number - 1], node);
}

std::int64_t SignExtend(std::uint64_t raw, std::size_t bits) {
  if (bits == 0 || bits >= 64) return static_cast<std::int64_t>(raw);
  raw &= (std::uint64_t{1} << bits) - 1;
  if ((raw >> (bits - 1)) & 1) raw |= ~std::uint64_t{0} << bits;
  return static_cast<std::int64_t>(raw);
}

namespace {

std::string EntriesText(std::span<const PdoMappingEntry> entries) {
  std::string text;
  for (const PdoMappingEntry& entry : entries) {
    if (!text.empty()) text += " + ";
    text += ObjectText(entry.index, entry.subindex) + " " + std::to_string(entry.bits);
  }
  return text;
}

std::string PdoName(const PdoConfig& config) {
  return std::string(config.direction == PdoDirection::kTransmit ? "TPDO" : "RPDO") +
         std::to_string(config.number);
}

}  // namespace

Result<PdoMap> PdoMap::Create(std::span<const PdoMappingEntry> entries) {
  if (entries.size() > kMaxPdoMappingEntries) {
    return Status::InvalidArgument("PDO map of " + std::to_string(entries.size()) +
                                   " entries; a PDO maps at most 64");
  }
  PdoMap map;
  for (const PdoMappingEntry& entry : entries) {
    if (entry.bits == 0 || entry.bits > kMaxPdoBits) {
      return Status::InvalidArgument("PDO map entry " + ObjectText(entry.index, entry.subindex) +
                                     " has " + std::to_string(entry.bits) +
                                     " bits; an entry has 1..64");
    }
    map.entries_[map.count_++] = entry;
    map.bits_ += entry.bits;
  }
  if (map.bits_ > kMaxPdoBits) {
    return Status::InvalidArgument("PDO map of " + std::to_string(map.bits_) + " bits (" +
                                   EntriesText(entries) +
                                   ") exceeds the 64 bits (8 bytes) of a CAN frame");
  }
  return map;
}

bool PdoMap::Pack(std::span<const std::uint64_t> values, can::Frame& frame) const {
  if (values.size() != count_) return false;
  std::uint64_t packed = 0;
  std::size_t shift = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const std::size_t bits = entries_[i].bits;
    const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
    packed |= (values[i] & mask) << shift;
    shift += bits;
  }
  frame.dlc = static_cast<std::uint8_t>(bytes());
  frame.data.fill(0);
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    frame.data[i] = static_cast<std::uint8_t>(packed >> (8 * i));
  }
  return true;
}

bool PdoMap::Unpack(const can::Frame& frame, std::span<std::uint64_t> values) const {
  if (values.size() != count_ || frame.dlc < bytes()) return false;
  std::uint64_t packed = 0;
  for (std::size_t i = 0; i < bytes(); ++i) packed |= std::uint64_t{frame.data[i]} << (8 * i);
  std::size_t shift = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const std::size_t bits = entries_[i].bits;
    const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
    values[i] = (packed >> shift) & mask;
    shift += bits;
  }
  return true;
}

Status CheckPdoConfig(const PdoConfig& config) {
  const std::string name = PdoName(config);
  if (config.number < 1 || config.number > kMaxPdoNumber) {
    return Status::InvalidArgument(name + ": PDO numbers are 1..512");
  }
  if (config.cob_id & comm::kInvalidBit) {
    return Status::InvalidArgument(name + ": COB-ID " + Hex(config.cob_id, 8) +
                                   " has bit 31 (invalid) set; the configuration sets it itself");
  }
  const bool extended = config.cob_id & comm::kExtendedBit;
  const std::uint32_t id = config.cob_id & can::kMaxExtendedId;
  if (id > (extended ? can::kMaxExtendedId : can::kMaxStandardId)) {
    return Status::InvalidArgument(name + ": COB-ID " + Hex(id, 3) +
                                   " does not fit 11 bits (set bit 29 for a 29-bit identifier)");
  }
  if (config.transmission_type > transmission_type::kMaxSyncCount &&
      config.transmission_type < transmission_type::kRtrSynchronous) {
    return Status::InvalidArgument(name + ": transmission type " +
                                   std::to_string(config.transmission_type) +
                                   " is reserved (valid: 0..240, 252..255)");
  }
  if (config.inhibit_time_100us && config.direction == PdoDirection::kReceive) {
    return Status::InvalidArgument(name +
                                   ": an RPDO has no inhibit time (0x1400+n:03 is a "
                                   "TPDO parameter)");
  }
  return Status::Ok();
}

Result<std::vector<SdoWrite>> PdoConfigurationWrites(const PdoConfig& config) {
  PLEXUS_RETURN_IF_ERROR(CheckPdoConfig(config));
  const std::uint16_t communication = PdoCommunicationIndex(config.direction, config.number);
  const std::uint16_t mapping = PdoMappingIndex(config.direction, config.number);
  std::vector<SdoWrite> writes;
  writes.push_back({communication, comm::kCobId, config.cob_id | comm::kInvalidBit, 4});
  writes.push_back({communication, comm::kTransmissionType, config.transmission_type, 1});
  if (config.inhibit_time_100us) {
    writes.push_back({communication, comm::kInhibitTime, *config.inhibit_time_100us, 2});
  }
  if (config.event_timer_ms) {
    writes.push_back({communication, comm::kEventTimer, *config.event_timer_ms, 2});
  }
  writes.push_back({mapping, 0, 0, 1});
  const std::span<const PdoMappingEntry> entries = config.map.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    writes.push_back({mapping, static_cast<std::uint8_t>(i + 1), entries[i].Encode(), 4});
  }
  writes.push_back({mapping, 0, entries.size(), 1});
  writes.push_back({communication, comm::kCobId, config.cob_id, 4});
  return writes;
}

Result<std::vector<SdoWrite>> PdoReadBack(const PdoConfig& config) {
  PLEXUS_ASSIGN_OR_RETURN(std::vector<SdoWrite> writes, PdoConfigurationWrites(config));
  // The final state, in the order first written: the last value of each object wins (the
  // COB-ID valid, the count N).
  std::vector<SdoWrite> expected;
  for (const SdoWrite& write : writes) {
    const auto same = std::ranges::find_if(expected, [&](const SdoWrite& earlier) {
      return earlier.index == write.index && earlier.subindex == write.subindex;
    });
    if (same == expected.end()) {
      expected.push_back(write);
    } else {
      *same = write;
    }
  }
  return expected;
}

Status CheckPdoReadBack(NodeId node, const PdoConfig& config, const SdoWrite& expected,
                        std::uint64_t actual) {
  std::uint64_t compared = actual;
  std::uint64_t wanted = expected.value;
  if (expected.index == PdoCommunicationIndex(config.direction, config.number) &&
      expected.subindex == comm::kCobId) {
    compared &= ~std::uint64_t{comm::kNoRtrBit};
    wanted &= ~std::uint64_t{comm::kNoRtrBit};
  }
  if (compared == wanted) return Status::Ok();
  return Status::FailedPrecondition("node " + std::to_string(node) + " " + PdoName(config) +
                                    ": read back " + ObjectText(expected.index, expected.subindex) +
                                    " = " + Hex(actual, 2 * expected.size) + ", configured " +
                                    Hex(expected.value, 2 * expected.size));
}

namespace {

bool InRange(std::uint16_t index, std::uint16_t first, std::uint16_t last) {
  return index >= first && index <= last;
}

std::uint32_t CheckMappingWrite(const ObjectDictionary& dictionary, std::uint16_t index,
                                std::uint8_t subindex, std::uint64_t value) {
  const bool receive = index < 0x1A00;
  // The PDO must be invalid (CiA 301 7.5.2.36 step 1) before its mapping changes.
  const std::uint16_t communication = static_cast<std::uint16_t>(index - 0x200);
  const Result<std::int64_t> cob_id = dictionary.Get(communication, comm::kCobId);
  if (cob_id.ok() && (static_cast<std::uint64_t>(*cob_id) & comm::kInvalidBit) == 0) {
    return sdo_abort::kUnsupportedAccess;
  }
  const Result<std::int64_t> count = dictionary.Get(index, 0);
  if (subindex != 0) {
    if (count.ok() && *count != 0) return sdo_abort::kUnsupportedAccess;
    const PdoMappingEntry entry = PdoMappingEntry::Decode(static_cast<std::uint32_t>(value));
    const ObjectEntry* mapped = dictionary.Find(entry.index, entry.subindex);
    if (mapped == nullptr) return sdo_abort::kObjectDoesNotExist;
    const Access access = mapped->spec.access;
    const bool direction_ok = receive ? access == Access::kReadWrite || access == Access::kWriteOnly
                                      : access != Access::kWriteOnly;
    if (!mapped->spec.pdo_mappable || !direction_ok ||
        entry.bits != 8 * DataTypeSize(mapped->spec.type)) {
      return sdo_abort::kCannotBeMapped;
    }
    return 0;
  }
  if (value > kMaxPdoMappingEntries) return sdo_abort::kPdoLengthExceeded;
  std::size_t bits = 0;
  for (std::uint8_t sub = 1; sub <= value; ++sub) {
    const Result<std::int64_t> raw = dictionary.Get(index, sub);
    if (!raw.ok()) return sdo_abort::kPdoLengthExceeded;  // counts past the entries there are
    bits += PdoMappingEntry::Decode(static_cast<std::uint32_t>(*raw)).bits;
  }
  return bits > kMaxPdoBits ? sdo_abort::kPdoLengthExceeded : 0;
}

std::uint32_t CheckCommunicationWrite(const ObjectDictionary& dictionary, std::uint16_t index,
                                      std::uint8_t subindex, std::uint64_t value) {
  if (subindex == comm::kTransmissionType) {
    return value > transmission_type::kMaxSyncCount && value < transmission_type::kRtrSynchronous
               ? sdo_abort::kInvalidValue
               : 0;
  }
  if (subindex != comm::kCobId) return 0;
  const Result<std::int64_t> current = dictionary.Get(index, comm::kCobId);
  if (!current.ok()) return 0;
  const auto old_value = static_cast<std::uint32_t>(*current);
  const auto new_value = static_cast<std::uint32_t>(value);
  // An 11-bit identifier has bits 11-28 clear (CiA 301 7.5.2.35): a device that took 0x00000FFF
  // would send frames no controller can.
  if ((new_value & comm::kExtendedBit) == 0 &&
      (new_value & can::kMaxExtendedId) > can::kMaxStandardId) {
    return sdo_abort::kInvalidValue;
  }
  const bool stays_valid =
      (old_value & comm::kInvalidBit) == 0 && (new_value & comm::kInvalidBit) == 0;
  // A valid PDO's identifier may not change (CiA 301 7.5.2.35): invalidate it first.
  if (stays_valid && (old_value & 0x3FFFFFFF) != (new_value & 0x3FFFFFFF)) {
    return sdo_abort::kInvalidValue;
  }
  return 0;
}

}  // namespace

std::uint32_t CheckPdoParameterWrite(const ObjectDictionary& dictionary, std::uint16_t index,
                                     std::uint8_t subindex, const SdoData& data) {
  const std::uint64_t value = data.AsUnsigned();
  if (InRange(index, 0x1600, 0x17FF) || InRange(index, 0x1A00, 0x1BFF)) {
    return CheckMappingWrite(dictionary, index, subindex, value);
  }
  if (InRange(index, 0x1400, 0x15FF) || InRange(index, 0x1800, 0x19FF)) {
    return CheckCommunicationWrite(dictionary, index, subindex, value);
  }
  return 0;
}

}  // namespace plexus::canopen
