// The IDL parser (core/src/reflect/idl_parser.cpp) on arbitrary text, beside the repository's
// common.idl so that `#include "common.idl"` and its types resolve. Every error must name its
// place ("file:line:column: ..."), and every type parsed must keep the guarantees of the code
// built on the parser: WriteIdl's text parses back to the same type (reflect/idl_writer.h), and
// its default sample round-trips through CDR and text.
#include <charconv>
#include <cstring>
#include <set>
#include <utility>

#include "fuzz_support.h"
#include "reflect/idl_parser.h"
#include "reflect/idl_writer.h"

namespace {

using plexus::fuzz::Broken;
using plexus::reflect::Type;

// Structurally equal: the same tree of kinds, names, bounds, lengths, members, extensibility and
// enumerators (not the locations).
bool SameType(const Type* a, const Type* b, std::set<std::pair<const Type*, const Type*>>& seen) {
  if (a == nullptr || b == nullptr) return a == b;
  if (!seen.insert({a, b}).second) return true;  // already being compared, higher up
  if (a->kind != b->kind || a->name != b->name || a->primitive != b->primitive ||
      a->wide != b->wide || a->bound != b->bound || a->length != b->length ||
      a->extensibility != b->extensibility || a->members.size() != b->members.size()) {
    return false;
  }
  if (!SameType(a->element, b->element, seen) || !SameType(a->base, b->base, seen)) return false;
  for (std::size_t i = 0; i < a->members.size(); ++i) {
    const auto& x = a->members[i];
    const auto& y = b->members[i];
    if (x.name != y.name || x.key != y.key || !SameType(x.type, y.type, seen)) return false;
  }
  if (a->enumerators.size() != b->enumerators.size()) return false;
  for (std::size_t i = 0; i < a->enumerators.size(); ++i) {
    if (a->enumerators[i].name != b->enumerators[i].name ||
        a->enumerators[i].value != b->enumerators[i].value) {
      return false;
    }
  }
  return true;
}

// "file:line:column: " with a known file and positive numbers.
bool NamesItsPlace(const std::string& error) {
  for (const char* file : {"fuzz_input.idl:", "common.idl:"}) {
    if (!error.starts_with(file)) continue;
    const char* at = error.data() + std::strlen(file);
    const char* end = error.data() + error.size();
    for (int field = 0; field < 2; ++field) {
      int number = 0;
      const auto [next, ec] = std::from_chars(at, end, number);
      if (ec != std::errc() || number < 1 || next == end || *next != ':') return false;
      at = next + 1;
    }
    return at != end && *at == ' ';
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const plexus::reflect::IdlParseResult parsed =
      plexus::reflect::ParseIdl({{"fuzz_input.idl", std::string(plexus::fuzz::AsText(data, size))},
                                 plexus::fuzz::RepositoryIdl("common.idl")});
  for (const std::string& error : parsed.errors) {
    if (!NamesItsPlace(error)) Broken("an error that does not name its place: " + error);
  }
  for (const std::string& name : parsed.registry.TypeNames()) {
    const Type* type = parsed.registry.Find(name);
    if (type == nullptr) Broken("TypeNames lists " + name + ", which Find does not know");
    if ((type->kind != plexus::reflect::TypeKind::kStruct &&
         type->kind != plexus::reflect::TypeKind::kEnum) ||
        type->name != name) {
      continue;  // a typedef: its type is checked under its own name
    }
    const std::string written = plexus::reflect::WriteIdl(*type);
    const plexus::reflect::IdlParseResult reparsed =
        plexus::reflect::ParseIdl({{"x.idl", written}});
    if (!reparsed.errors.empty()) {
      Broken("WriteIdl(" + name + ") does not parse: " + reparsed.errors[0] + "\n--- IDL:\n" +
             written);
    }
    std::set<std::pair<const Type*, const Type*>> seen;
    if (!SameType(type, reparsed.registry.Find(name), seen)) {
      Broken("WriteIdl(" + name + ") parses to another type\n--- IDL:\n" + written);
    }
    if (type->kind == plexus::reflect::TypeKind::kStruct &&
        plexus::fuzz::DefaultFits(*type, 4096)) {
      const plexus::reflect::Value sample = plexus::reflect::DefaultValue(*type);
      plexus::fuzz::CheckCdrRoundTrip(*type, sample, plexus::reflect::Endianness::kBig);
      plexus::fuzz::CheckTextRoundTrip(*type, sample);
    }
  }
  return 0;
}
