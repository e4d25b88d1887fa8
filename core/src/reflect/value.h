// A sample of any IDL type as a tree of plain values, as CDR decoding produces it
// (reflect/cdr_decoder.h) and encoding consumes it. How IDL types map onto it:
//   boolean                          bool
//   int8 ... int64                   std::int64_t
//   octet, uint8 ... uint64          std::uint64_t
//   float, double                    double
//   char, wchar, string, wstring     std::string (UTF-8 for the wide ones)
//   enum                             EnumValue
//   array, sequence                  Value::List (an array of arrays is a list of lists)
//   struct                           Value::Struct, the members in IDL order
//
// Example:
//   const reflect::Value* value = sample.FindField("value");
//   double v = std::get<double>(value->data);
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace plexus::reflect {

struct EnumValue {
  std::uint32_t value = 0;
  std::string name;  // the enumerator's name
  bool operator==(const EnumValue&) const = default;
};

struct Field;

struct Value {
  using List = std::vector<Value>;
  using Struct = std::vector<Field>;

  std::variant<bool, std::int64_t, std::uint64_t, double, std::string, EnumValue, List, Struct>
      data;

  // The struct member `name`, or nullptr when there is none or this is not a struct. Fields are
  // usually in member order, so a caller that knows the member's index passes it to look there
  // first.
  const Value* FindField(std::string_view name, std::size_t index_hint = 0) const;
  bool operator==(const Value&) const;
};

struct Field {
  std::string name;
  Value value;
  bool operator==(const Field&) const = default;
};

inline const Value* Value::FindField(std::string_view name, std::size_t index_hint) const {
  const Struct* fields = std::get_if<Struct>(&data);
  if (fields == nullptr) return nullptr;
  if (index_hint < fields->size() && (*fields)[index_hint].name == name) {
    return &(*fields)[index_hint].value;
  }
  for (const Field& field : *fields) {
    if (field.name == name) return &field.value;
  }
  return nullptr;
}

inline bool Value::operator==(const Value& other) const { return data == other.data; }

// What a value holds, for error messages: "a bool", "an unsigned integer", "a list", ...
inline std::string_view KindName(const Value& value) {
  constexpr std::string_view kNames[] = {"a bool",   "a signed integer", "an unsigned integer",
                                         "a double", "a string",         "an enum",
                                         "a list",   "a struct"};
  return kNames[value.data.index()];
}

}  // namespace plexus::reflect
