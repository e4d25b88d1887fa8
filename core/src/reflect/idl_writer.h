// Type -> OMG IDL text: the schema a recording stores with its samples (the MCAP `omgidl` schema
// encoding, which Foxglove and PlotJuggler parse) and that `plexus play` parses back with
// ParseIdl (reflect/idl_parser.h).
//
// The text is self-contained: it defines the root and every struct and enum it uses,
// transitively (member types, element types, base structs), each once, every definition after
// the ones it uses, inside `module a { module b { ... }; };` blocks spelled from its scoped name.
// Kept: @final / @appendable / @mutable (written on every struct, so that a reader with another
// default agrees), @key, inheritance (`struct B : A`, with only B's own members), bounded
// strings and sequences, multi-dimensional arrays (`double grid[2][3];`). Typedefs and constants
// are not kept, since a Type does not remember them: a `Vec3 v;` member is written `double v[3];`
// and a bound is written as its value. Integers are spelled `short`, `long`, `long long` (and
// unsigned), the classic IDL names every parser knows; only int8 / uint8 keep their IDL 4 names.
// Enumerators are written in order without @value, as Plexus (fastddsgen 2.3) numbers them by
// position. A sequence of arrays, which IDL cannot spell inline, gets a typedef named after the
// struct (`typedef double Track_array1[3];` for `sequence<double[3]> track` in Track).
// References to other types are fully scoped without a leading "::" (`plexus::msg::SampleHeader`),
// the form every IDL reader resolves.
//
// Guarantee: ParseIdl({{"x.idl", WriteIdl(t)}}).registry.Find(t.name) is structurally equal to t.
//
// Example:
//   WriteIdl(*registry.Find("plexus::msg::Scalar")) ==
//     "module plexus { module msg {\n"
//     "\n"
//     "@final\n"
//     "struct SampleHeader {\n"
//     "  unsigned long long stamp_ns;\n"
//     "  unsigned long long seq;\n"
//     "};\n"
//     "\n"
//     "@final\n"
//     "struct Scalar {\n"
//     "  plexus::msg::SampleHeader header;\n"
//     "  double value;\n"
//     "};\n"
//     "\n"
//     "}; };\n"
#pragma once

#include <string>

#include "reflect/type.h"

namespace plexus::reflect {

// The IDL defining `root` (a struct or an enum; for any other kind, the structs and enums it
// uses).
std::string WriteIdl(const Type& root);

}  // namespace plexus::reflect
