#include "plexus/canopen/od.h"

#include <bit>
#include <cstring>
#include <limits>
#include <utility>

#include "text.h"

namespace plexus::canopen {

using internal::ObjectText;

std::string_view DataTypeName(DataType type) {
  switch (type) {
    case DataType::kBoolean:
      return "BOOLEAN";
    case DataType::kInteger8:
      return "INTEGER8";
    case DataType::kInteger16:
      return "INTEGER16";
    case DataType::kInteger32:
      return "INTEGER32";
    case DataType::kUnsigned8:
      return "UNSIGNED8";
    case DataType::kUnsigned16:
      return "UNSIGNED16";
    case DataType::kUnsigned32:
      return "UNSIGNED32";
    case DataType::kReal32:
      return "REAL32";
    case DataType::kVisibleString:
      return "VISIBLE_STRING";
    case DataType::kOctetString:
      return "OCTET_STRING";
    case DataType::kInteger64:
      return "INTEGER64";
    case DataType::kUnsigned64:
      return "UNSIGNED64";
  }
  return "unknown";
}

namespace {

// The bodies of DataTypeSize() and IsSignedType(), which a device's per-cycle reads call through
// NumberOf(): as exported functions of a shared library those are calls through the PLT that the
// compiler may not inline (another library could interpose them); these it inlines.
constexpr std::size_t SizeOf(DataType type) {
  switch (type) {
    case DataType::kBoolean:
    case DataType::kInteger8:
    case DataType::kUnsigned8:
      return 1;
    case DataType::kInteger16:
    case DataType::kUnsigned16:
      return 2;
    case DataType::kInteger32:
    case DataType::kUnsigned32:
    case DataType::kReal32:
      return 4;
    case DataType::kInteger64:
    case DataType::kUnsigned64:
      return 8;
    case DataType::kVisibleString:
    case DataType::kOctetString:
      return 0;
  }
  return 0;
}

constexpr bool IsSigned(DataType type) {
  return type == DataType::kInteger8 || type == DataType::kInteger16 ||
         type == DataType::kInteger32 || type == DataType::kInteger64;
}

}  // namespace

std::size_t DataTypeSize(DataType type) { return SizeOf(type); }

bool IsSignedType(DataType type) { return IsSigned(type); }

std::string_view AccessName(Access access) {
  switch (access) {
    case Access::kReadOnly:
      return "ro";
    case Access::kWriteOnly:
      return "wo";
    case Access::kReadWrite:
      return "rw";
    case Access::kConst:
      return "const";
  }
  return "unknown";
}

namespace {

// The little-endian bytes of a number of `Size` bytes: one load on a little-endian host (g++ 12
// does not merge the byte loop's loads into one).
template <std::size_t Size>
std::uint64_t LittleEndian(const std::uint8_t* bytes) {
  std::uint64_t raw = 0;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&raw, bytes, Size);
  } else {
    for (std::size_t i = 0; i < Size; ++i) raw |= std::uint64_t{bytes[i]} << (8 * i);
  }
  return raw;
}

// The little-endian bytes of a number (1 to 8 of them), sign-extended when `is_signed`.
std::int64_t NumberFromBytes(std::span<const std::uint8_t> bytes, bool is_signed) {
  std::uint64_t raw = 0;
  switch (bytes.size()) {
    case 1:
      raw = bytes[0];
      break;
    case 2:
      raw = LittleEndian<2>(bytes.data());
      break;
    case 4:
      raw = LittleEndian<4>(bytes.data());
      break;
    case 8:
      raw = LittleEndian<8>(bytes.data());
      break;
    default:
      for (std::size_t i = 0; i < bytes.size(); ++i) raw |= std::uint64_t{bytes[i]} << (8 * i);
  }
  const std::size_t bits = 8 * bytes.size();
  if (is_signed && bits < 64 && (raw >> (bits - 1)) & 1) raw |= ~std::uint64_t{0} << bits;
  return static_cast<std::int64_t>(raw);
}

// Whether `value` fits the type's bits (as signed or unsigned).
bool FitsType(std::int64_t value, DataType type) {
  const std::size_t bits = 8 * SizeOf(type);
  if (bits == 64 || type == DataType::kReal32) return true;
  if (type == DataType::kBoolean) return value == 0 || value == 1;
  if (IsSigned(type)) {
    const std::int64_t limit = std::int64_t{1} << (bits - 1);
    return value >= -limit && value < limit;
  }
  return value >= 0 && value < (std::int64_t{1} << bits);
}

bool IsString(DataType type) { return SizeOf(type) == 0; }

}  // namespace

Status ObjectDictionary::Add(ObjectSpec spec) {
  const std::string where = ObjectText(spec.index, spec.subindex) + " (" + spec.name + ")";
  if (entries_.contains(Key(spec.index, spec.subindex))) {
    return Status::InvalidArgument(where + " is already in the object dictionary");
  }
  if (spec.minimum && spec.maximum && *spec.minimum > *spec.maximum) {
    return Status::InvalidArgument(where + ": minimum " + std::to_string(*spec.minimum) +
                                   " exceeds maximum " + std::to_string(*spec.maximum));
  }
  ObjectEntry entry;
  if (IsString(spec.type)) {
    spec.capacity = std::max(spec.capacity, spec.text.size());
    if (spec.capacity > kSdoMaxBytes) {
      return Status::InvalidArgument(where + ": capacity " + std::to_string(spec.capacity) +
                                     " bytes exceeds the " + std::to_string(kSdoMaxBytes) +
                                     " one SDO transfer carries here");
    }
    entry.value = SdoData::Text(spec.text);
  } else {
    if (!FitsType(spec.value, spec.type) || (spec.minimum && spec.value < *spec.minimum) ||
        (spec.maximum && spec.value > *spec.maximum)) {
      return Status::InvalidArgument(where + ": initial value " + std::to_string(spec.value) +
                                     " is outside its " + std::string(DataTypeName(spec.type)) +
                                     " type or range");
    }
    entry.value = SdoData::Unsigned(static_cast<std::uint64_t>(spec.value), SizeOf(spec.type));
  }
  entry.spec = std::move(spec);
  const std::uint32_t key = Key(entry.spec.index, entry.spec.subindex);
  entries_.emplace(key, std::move(entry));
  return Status::Ok();
}

const ObjectEntry* ObjectDictionary::Find(std::uint16_t index, std::uint8_t subindex) const {
  const auto it = entries_.find(Key(index, subindex));
  return it == entries_.end() ? nullptr : &it->second;
}

bool ObjectDictionary::HasIndex(std::uint16_t index) const {
  const auto it = entries_.lower_bound(Key(index, 0));
  return it != entries_.end() && (it->first >> 8) == index;
}

std::uint32_t ObjectDictionary::Locate(std::uint16_t index, std::uint8_t subindex,
                                       const ObjectEntry** entry) const {
  *entry = Find(index, subindex);
  if (*entry != nullptr) return 0;
  return HasIndex(index) ? sdo_abort::kSubindexDoesNotExist : sdo_abort::kObjectDoesNotExist;
}

std::uint32_t ObjectDictionary::Read(std::uint16_t index, std::uint8_t subindex,
                                     SdoData* value) const {
  const ObjectEntry* entry = nullptr;
  if (std::uint32_t abort = Locate(index, subindex, &entry)) return abort;
  if (entry->spec.access == Access::kWriteOnly) return sdo_abort::kReadOfWriteOnly;
  *value = entry->value;
  return 0;
}

std::uint32_t ObjectDictionary::Write(std::uint16_t index, std::uint8_t subindex,
                                      std::span<const std::uint8_t> bytes) {
  const ObjectEntry* found = nullptr;
  if (std::uint32_t abort = Locate(index, subindex, &found)) return abort;
  ObjectEntry& entry = entries_.find(Key(index, subindex))->second;
  const ObjectSpec& spec = entry.spec;
  if (spec.access == Access::kReadOnly || spec.access == Access::kConst) {
    return sdo_abort::kWriteOfReadOnly;
  }
  if (IsString(spec.type)) {
    if (bytes.size() > spec.capacity) return sdo_abort::kLengthTooHigh;
    entry.value.Assign(bytes);
    return 0;
  }
  const std::size_t size = SizeOf(spec.type);
  if (bytes.size() > size) return sdo_abort::kLengthTooHigh;
  if (bytes.size() < size) return sdo_abort::kLengthTooLow;
  if (spec.type != DataType::kReal32) {
    const std::int64_t value = NumberFromBytes(bytes, IsSigned(spec.type));
    const bool above_int64 = spec.type == DataType::kUnsigned64 && value < 0;
    if (spec.type == DataType::kBoolean && value > 1) return sdo_abort::kInvalidValue;
    if (spec.maximum && (above_int64 || value > *spec.maximum)) return sdo_abort::kValueTooHigh;
    if (spec.minimum && !above_int64 && value < *spec.minimum) return sdo_abort::kValueTooLow;
  }
  entry.value.Assign(bytes);
  return 0;
}

Status ObjectDictionary::Set(std::uint16_t index, std::uint8_t subindex, std::int64_t value) {
  const auto it = entries_.find(Key(index, subindex));
  if (it == entries_.end()) {
    return Status::NotFound(ObjectText(index, subindex) + " is not in the object dictionary");
  }
  ObjectEntry& entry = it->second;
  if (IsString(entry.spec.type) || !FitsType(value, entry.spec.type)) {
    return Status::InvalidArgument(ObjectText(index, subindex) + " (" + entry.spec.name + ", " +
                                   std::string(DataTypeName(entry.spec.type)) + ") cannot hold " +
                                   std::to_string(value));
  }
  entry.value = SdoData::Unsigned(static_cast<std::uint64_t>(value), SizeOf(entry.spec.type));
  return Status::Ok();
}

Result<std::int64_t> ObjectDictionary::Get(std::uint16_t index, std::uint8_t subindex) const {
  const ObjectEntry* entry = Find(index, subindex);
  if (entry == nullptr) {
    return Status::NotFound(ObjectText(index, subindex) + " is not in the object dictionary");
  }
  if (IsString(entry->spec.type)) {
    return Status::InvalidArgument(ObjectText(index, subindex) + " (" + entry->spec.name +
                                   ") is a string, not a number");
  }
  return NumberOf(*entry);
}

std::int64_t ObjectDictionary::NumberOf(const ObjectEntry& entry) {
  if (IsString(entry.spec.type)) return 0;
  return NumberFromBytes(entry.value.bytes(), IsSigned(entry.spec.type));
}

}  // namespace plexus::canopen
