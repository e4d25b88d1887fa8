#include "reflect/type.h"

#include <limits>
#include <utility>

namespace plexus::reflect {
namespace {

struct PrimitiveInfo {
  const char* name;
  std::size_t size;
  std::int64_t min;
  std::uint64_t max;  // 0 for the non-integers
};

constexpr std::int64_t kI64Min = std::numeric_limits<std::int64_t>::min();
constexpr std::uint64_t kU64Max = std::numeric_limits<std::uint64_t>::max();

// Indexed by Primitive.
constexpr PrimitiveInfo kPrimitives[] = {
    {"boolean", 1, 0, 0},
    {"char", 1, 0, 0},
    {"wchar", 4, 0, 0},
    {"octet", 1, 0, 255},
    {"int8", 1, -128, 127},
    {"uint8", 1, 0, 255},
    {"int16", 2, -32768, 32767},
    {"uint16", 2, 0, 65535},
    {"int32", 4, -2147483648LL, 2147483647},
    {"uint32", 4, 0, 4294967295ULL},
    {"int64", 8, kI64Min, std::numeric_limits<std::int64_t>::max()},
    {"uint64", 8, 0, kU64Max},
    {"float", 4, 0, 0},
    {"double", 8, 0, 0},
};

const PrimitiveInfo& Info(Primitive primitive) {
  return kPrimitives[static_cast<std::size_t>(primitive)];
}

std::string BoundSuffix(std::uint32_t bound) {
  return bound == 0 ? std::string() : "<" + std::to_string(bound) + ">";
}

}  // namespace

std::size_t PrimitiveSize(Primitive primitive) { return Info(primitive).size; }

bool IsInteger(Primitive primitive) { return Info(primitive).max != 0; }

bool IsSigned(Primitive primitive) { return Info(primitive).min < 0; }

bool IntegerFits(Primitive primitive, std::int64_t value) {
  const PrimitiveInfo& info = Info(primitive);
  return value >= info.min && (value < 0 || static_cast<std::uint64_t>(value) <= info.max);
}

bool IntegerFits(Primitive primitive, std::uint64_t value) { return value <= Info(primitive).max; }

std::string MemberNames(const Type& struct_type) {
  std::string names;
  for (const Member& member : struct_type.members) {
    names += (names.empty() ? "" : ", ") + member.name;
  }
  return names;
}

std::string EnumeratorNames(const Type& enum_type) {
  std::string names;
  for (const Enumerator& enumerator : enum_type.enumerators) {
    names += (names.empty() ? "" : ", ") + enumerator.name;
  }
  return names;
}

Type PrimitiveType(Primitive primitive) {
  Type type;
  type.kind = TypeKind::kPrimitive;
  type.primitive = primitive;
  type.name = Info(primitive).name;
  return type;
}

Type StringType(std::uint32_t bound, bool wide) {
  Type type;
  type.kind = TypeKind::kString;
  type.bound = bound;
  type.wide = wide;
  type.name = (wide ? "wstring" : "string") + BoundSuffix(bound);
  return type;
}

Type SequenceType(const Type& element, std::uint32_t bound) {
  Type type;
  type.kind = TypeKind::kSequence;
  type.element = &element;
  type.bound = bound;
  type.name = "sequence<" + element.name +
              (bound == 0 ? std::string() : ", " + std::to_string(bound)) + ">";
  return type;
}

Type ArrayType(const Type& element, std::uint32_t length) {
  Type type;
  type.kind = TypeKind::kArray;
  type.element = &element;
  type.length = length;
  // The outer dimension is written first: an array of 2 `double[3]` is "double[2][3]".
  const Type* innermost = &element;
  while (innermost->kind == TypeKind::kArray) innermost = innermost->element;
  type.name = innermost->name + "[" + std::to_string(length) + "]" +
              element.name.substr(innermost->name.size());
  return type;
}

const Type* TypeRegistry::Find(std::string_view scoped_name) const {
  if (scoped_name.starts_with("::")) scoped_name.remove_prefix(2);
  auto it = named_.find(scoped_name);
  return it == named_.end() ? nullptr : it->second;
}

const Constant* TypeRegistry::FindConstant(std::string_view scoped_name) const {
  if (scoped_name.starts_with("::")) scoped_name.remove_prefix(2);
  auto it = constants_.find(scoped_name);
  return it == constants_.end() ? nullptr : &it->second;
}

std::vector<std::string> TypeRegistry::TypeNames() const {
  std::vector<std::string> names;
  names.reserve(named_.size());
  for (const auto& [name, type] : named_) names.push_back(name);
  return names;
}

const Type* TypeRegistry::Intern(Type type) {
  auto it = anonymous_.find(type.name);
  if (it != anonymous_.end()) return it->second;
  std::string name = type.name;
  const Type* node = Own(std::move(type));
  anonymous_.emplace(std::move(name), node);
  return node;
}

const Type* TypeRegistry::Add(Type type) {
  if (named_.contains(type.name)) return nullptr;
  std::string name = type.name;
  const Type* node = Own(std::move(type));
  named_.emplace(std::move(name), node);
  return node;
}

bool TypeRegistry::AddAlias(std::string scoped_name, const Type* type) {
  return named_.emplace(std::move(scoped_name), type).second;
}

bool TypeRegistry::AddConstant(std::string scoped_name, Constant value) {
  return constants_.emplace(std::move(scoped_name), std::move(value)).second;
}

const Type* TypeRegistry::Own(Type type) {
  nodes_.push_back(std::make_unique<Type>(std::move(type)));
  return nodes_.back().get();
}

}  // namespace plexus::reflect
