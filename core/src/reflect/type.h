// Type descriptions of IDL message types, for code that handles samples without knowing their C++
// type at compile time: the CSV recorder, field paths in config-driven tests, `topic echo` and
// `topic pub`, recording schemas. A TypeRegistry is normally built from IDL text
// (reflect/idl_parser.h); its Types form a tree (structs point to their member types) whose nodes
// all belong to the registry.
//
// Example:
//   const reflect::Type* scalar = registry.Find("plexus::msg::Scalar");
//   for (const reflect::Member& m : scalar->members) ...  // header (struct), value (double)
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace plexus::reflect {

enum class TypeKind { kPrimitive, kString, kEnum, kStruct, kArray, kSequence };

// IDL's fixed-size types. short/long/long long are kInt16/kInt32/kInt64 (and unsigned alike).
enum class Primitive {
  kBool,
  kChar,
  kWChar,
  kOctet,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
};

// How a struct may evolve (XTypes). Plexus' fastddsgen 2.3 encodes all three as plain XCDR1
// CDR, so this is recorded for schemas and compatibility checks, not used in decoding.
enum class Extensibility { kFinal, kAppendable, kMutable };

struct Type;

struct Member {
  std::string name;
  const Type* type = nullptr;
  bool key = false;  // @key
};

struct Enumerator {
  std::string name;
  std::uint32_t value = 0;
};

// One node of a type tree. Which fields are meaningful depends on `kind`, as noted on each.
// Multi-dimensional arrays are nested arrays: `double m[2][3]` is an array of 2 arrays of 3
// doubles, which is both how CDR lays them out and how a Value holds them.
struct Type {
  TypeKind kind = TypeKind::kPrimitive;
  // Structs and enums: the fully scoped name ("plexus::msg::Scalar"), which is also the DDS type
  // name. Other kinds: the IDL spelling ("double", "string<64>", "sequence<double, 5>",
  // "double[2][3]"); fixed-size integers are spelled int8 ... uint64.
  std::string name;
  Primitive primitive = Primitive::kBool;  // kPrimitive
  bool wide = false;                       // kString: wstring
  std::uint32_t bound = 0;                 // kString (characters), kSequence: 0 = unbounded
  std::uint32_t length = 0;                // kArray
  const Type* element = nullptr;           // kArray, kSequence
  const Type* base = nullptr;              // kStruct: the struct it inherits from, if any
  // kStruct: in CDR order, the base struct's members first.
  std::vector<Member> members;
  // kStruct. Unannotated structs are appendable, the XTypes 1.3 default.
  Extensibility extensibility = Extensibility::kAppendable;
  std::vector<Enumerator> enumerators;  // kEnum
  std::string location;                 // kStruct, kEnum: "file:line:column" of the definition
};

// The CDR size of a primitive, which is also its alignment (XCDR1). wchar is 4 bytes, as Fast CDR
// writes it.
std::size_t PrimitiveSize(Primitive primitive);
bool IsInteger(Primitive primitive);  // int8 ... uint64 and octet
bool IsSigned(Primitive primitive);   // int8, int16, int32, int64
// Whether an integer value is within the range of an integer primitive.
bool IntegerFits(Primitive primitive, std::int64_t value);
bool IntegerFits(Primitive primitive, std::uint64_t value);

// "header, value": the members of a struct, or the enumerators of an enum, for error messages.
std::string MemberNames(const Type& struct_type);
std::string EnumeratorNames(const Type& enum_type);

// Anonymous types with their IDL spelling filled in, for TypeRegistry::Intern.
Type PrimitiveType(Primitive primitive);
Type StringType(std::uint32_t bound, bool wide);
Type SequenceType(const Type& element, std::uint32_t bound);
Type ArrayType(const Type& element, std::uint32_t length);

// The value of an IDL `const`. Integers of every width are held as int64_t.
using Constant = std::variant<std::int64_t, double, std::string, bool>;

// Owns every Type node. Move-only: Types point at each other, and moving keeps them in place.
class TypeRegistry {
 public:
  TypeRegistry() = default;
  TypeRegistry(const TypeRegistry&) = delete;
  TypeRegistry& operator=(const TypeRegistry&) = delete;
  TypeRegistry(TypeRegistry&&) = default;
  TypeRegistry& operator=(TypeRegistry&&) = default;

  // The struct, enum or typedef of that fully scoped name (a leading "::" is allowed), or nullptr.
  const Type* Find(std::string_view scoped_name) const;
  const Constant* FindConstant(std::string_view scoped_name) const;
  // Every name Find() knows, sorted.
  std::vector<std::string> TypeNames() const;

  // Building, as the IDL parser does.
  // The registry's node for an anonymous type (not a struct or enum), keyed by its name, so that
  // every `sequence<double>` is the same node.
  const Type* Intern(Type type);
  // Adds a struct or enum under type.name; nullptr if that name is taken.
  const Type* Add(Type type);
  // Makes `scoped_name` (a typedef) name `type`; false if the name is taken.
  bool AddAlias(std::string scoped_name, const Type* type);
  bool AddConstant(std::string scoped_name, Constant value);

 private:
  const Type* Own(Type type);

  std::vector<std::unique_ptr<Type>> nodes_;
  std::map<std::string, const Type*, std::less<>> named_;
  std::map<std::string, const Type*, std::less<>> anonymous_;
  std::map<std::string, Constant, std::less<>> constants_;
};

}  // namespace plexus::reflect
