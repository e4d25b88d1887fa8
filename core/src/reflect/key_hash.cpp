#include "reflect/key_hash.h"

#include <algorithm>

#include "reflect/cdr_decoder.h"
#include "reflect/md5.h"

namespace plexus::reflect {

namespace {

std::size_t Align(std::size_t offset, std::size_t alignment) {
  return (offset + alignment - 1) / alignment * alignment;
}

// fastddsgen 2.3's getMaxCdrSerializedSize, from `offset`.
std::size_t MaxSize(const Type& type, std::size_t offset) {
  switch (type.kind) {
    case TypeKind::kPrimitive: {
      const std::size_t size = PrimitiveSize(type.primitive);
      return Align(offset, size) + size;
    }
    case TypeKind::kEnum:
      return Align(offset, 4) + 4;
    case TypeKind::kString: {
      const std::size_t characters = type.bound == 0 ? 255 : type.bound;
      return Align(offset, 4) + 4 + characters * (type.wide ? 4 : 1) + (type.wide ? 0 : 1);
    }
    case TypeKind::kSequence: {
      std::size_t end = Align(offset, 4) + 4;
      const std::size_t elements = type.bound == 0 ? 100 : type.bound;
      for (std::size_t i = 0; i < elements; ++i) end = MaxSize(*type.element, end);
      return end;
    }
    case TypeKind::kArray: {
      std::size_t end = offset;
      for (std::size_t i = 0; i < type.length; ++i) end = MaxSize(*type.element, end);
      return end;
    }
    case TypeKind::kStruct: {
      std::size_t end = offset;
      for (const Member& member : type.members) end = MaxSize(*member.type, end);
      return end;
    }
  }
  return offset;
}

// A struct of only the @key members, so that the encoder lays them out as one CDR stream.
Type KeyStruct(const Type& type) {
  Type key;
  key.kind = TypeKind::kStruct;
  key.name = type.name + "::key";
  key.extensibility = Extensibility::kFinal;
  for (const Member& member : type.members) {
    if (member.key) key.members.push_back(member);
  }
  return key;
}

}  // namespace

bool IsKeyed(const Type& type) {
  return type.kind == TypeKind::kStruct &&
         std::any_of(type.members.begin(), type.members.end(),
                     [](const Member& member) { return member.key; });
}

std::size_t MaxKeySerializedSize(const Type& type) { return MaxSize(KeyStruct(type), 0); }

Result<std::array<std::uint8_t, 16>> KeyHash(const Type& type, const Value& sample,
                                             bool force_md5) {
  const Type key_type = KeyStruct(type);
  const auto* fields = std::get_if<Value::Struct>(&sample.data);
  if (fields == nullptr)
    return Status::InvalidArgument("a sample of " + type.name + " must be a struct");
  Value key{Value::Struct{}};
  auto& key_fields = std::get<Value::Struct>(key.data);
  for (const Member& member : key_type.members) {
    const Value* value = sample.FindField(member.name);
    if (value == nullptr) {
      return Status::InvalidArgument("key member " + member.name + " of " + type.name +
                                     " is missing");
    }
    key_fields.push_back({member.name, *value});
  }
  Result<std::vector<std::uint8_t>> bytes = EncodeCdr(key_type, key, Endianness::kBig);
  if (!bytes.ok()) return bytes.status();
  if (force_md5 || MaxSize(key_type, 0) > 16) return Md5(*bytes);
  std::array<std::uint8_t, 16> hash{};
  std::copy(bytes->begin(), bytes->end(), hash.begin());
  return hash;
}

}  // namespace plexus::reflect
