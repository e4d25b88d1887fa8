// File: plexus/canopen/od.h
//
// A CANopen object dictionary (CiA 301 7.4): entries addressed index:subindex, each with a data
// type (7.4.7.1), SDO access rights (ro, wo, rw, const), whether a PDO may map it, a range, and
// its value. What the SDO server (sdo_server.h) answers from, with the abort codes a real device
// gives; what a simulated drive keeps its state in. Reads and writes neither allocate nor block:
// values live in place (SdoData), strings within the capacity given when they were added.
//
// Example:
//   plexus::canopen::ObjectDictionary od;
//   PLEXUS_RETURN_IF_ERROR(od.Add({.index = 0x6060, .subindex = 0, .name = "modes of operation",
//                                  .type = DataType::kInteger8, .access = Access::kReadWrite,
//                                  .pdo_mappable = true, .minimum = -128, .maximum = 127}));
//   std::uint32_t abort = od.Write(0x6060, 0, SdoData::Unsigned(3, 1).bytes());  // 0: written
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "plexus/canopen/sdo.h"
#include "plexus/result.h"

namespace plexus::canopen {

// The basic data types and their indices in the dictionary (CiA 301 7.4.7.1, Table 44).
enum class DataType : std::uint8_t {
  kBoolean = 0x01,
  kInteger8 = 0x02,
  kInteger16 = 0x03,
  kInteger32 = 0x04,
  kUnsigned8 = 0x05,
  kUnsigned16 = 0x06,
  kUnsigned32 = 0x07,
  kReal32 = 0x08,
  kVisibleString = 0x09,
  kOctetString = 0x0A,
  kInteger64 = 0x15,
  kUnsigned64 = 0x1B,
};

std::string_view DataTypeName(DataType type);  // "UNSIGNED16", ...
// Bytes of a value of `type`; 0 for the strings, whose length varies.
std::size_t DataTypeSize(DataType type);
bool IsSignedType(DataType type);

// Access rights over SDO (CiA 301 7.4.3): const is read-only and never changes.
enum class Access : std::uint8_t { kReadOnly, kWriteOnly, kReadWrite, kConst };
std::string_view AccessName(Access access);  // "ro", "wo", "rw", "const"

struct ObjectSpec {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::string name;
  DataType type = DataType::kUnsigned8;
  Access access = Access::kReadWrite;
  bool pdo_mappable = false;
  // The initial value: `value` for numbers (a bit pattern for REAL32), `text` for strings.
  std::int64_t value = 0;
  std::string text;
  // Strings: the most bytes a write may store (at least text's length).
  std::size_t capacity = 0;
  // Numbers: SDO writes outside [minimum, maximum] abort (0x06090031/32). 64-bit unsigned
  // values above INT64_MAX cannot be bounded.
  std::optional<std::int64_t> minimum;
  std::optional<std::int64_t> maximum;
};

struct ObjectEntry {
  ObjectSpec spec;
  SdoData value;
};

class ObjectDictionary {
 public:
  // InvalidArgument naming index:subindex for a duplicate, a minimum above the maximum, an initial
  // value outside them or a text longer than its capacity (or kSdoMaxBytes).
  Status Add(ObjectSpec spec);

  const ObjectEntry* Find(std::uint16_t index, std::uint8_t subindex) const;
  // Whether any subindex of `index` exists (tells 0x06020000 from 0x06090011).
  bool HasIndex(std::uint16_t index) const;

  // What an SDO client may do, as abort codes (sdo.h; 0 = done). Read: 0x06020000, 0x06090011,
  // 0x06010001 (write-only). Write: those, 0x06010002 (ro, const), 0x06070010/12/13 (length),
  // 0x06090031/32 (range).
  std::uint32_t Read(std::uint16_t index, std::uint8_t subindex, SdoData* value) const;
  std::uint32_t Write(std::uint16_t index, std::uint8_t subindex,
                      std::span<const std::uint8_t> bytes);

  // The device's own access to its values, whatever the SDO rights (a drive writes its
  // statusword, which is ro over SDO). NotFound naming index:subindex; InvalidArgument for a
  // string or a value the type cannot hold.
  Status Set(std::uint16_t index, std::uint8_t subindex, std::int64_t value);
  // The value, sign-extended for signed types. NotFound naming index:subindex.
  Result<std::int64_t> Get(std::uint16_t index, std::uint8_t subindex) const;
  // The value of a number entry Find() gave, without the lookup: for a device's per-cycle reads
  // of entries it found once (an entry stays where it is while the dictionary lives). A string
  // entry reads as 0.
  static std::int64_t NumberOf(const ObjectEntry& entry);

  std::size_t size() const { return entries_.size(); }
  const std::map<std::uint32_t, ObjectEntry>& entries() const { return entries_; }

 private:
  static constexpr std::uint32_t Key(std::uint16_t index, std::uint8_t subindex) {
    return std::uint32_t{index} << 8 | subindex;
  }
  std::uint32_t Locate(std::uint16_t index, std::uint8_t subindex, const ObjectEntry** entry) const;

  std::map<std::uint32_t, ObjectEntry> entries_;
};

}  // namespace plexus::canopen
