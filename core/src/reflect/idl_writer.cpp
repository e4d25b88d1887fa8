#include "reflect/idl_writer.h"

#include <cstddef>
#include <set>
#include <string_view>
#include <vector>

namespace plexus::reflect {
namespace {

// Indexed by Primitive.
constexpr std::string_view kPrimitiveSpellings[] = {
    "boolean", "char",           "wchar", "octet",         "int8",      "uint8",
    "short",   "unsigned short", "long",  "unsigned long", "long long", "unsigned long long",
    "float",   "double",
};

constexpr std::string_view kExtensibilityAnnotations[] = {"@final", "@appendable", "@mutable"};

// "a::b::C" -> {"a", "b", "C"}.
std::vector<std::string> SplitScopedName(const std::string& scoped_name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t colons; (colons = scoped_name.find("::", start)) != std::string::npos;) {
    parts.push_back(scoped_name.substr(start, colons - start));
    start = colons + 2;
  }
  parts.push_back(scoped_name.substr(start));
  return parts;
}

class IdlWriter {
 public:
  std::string Run(const Type& root) {
    Visit(root);
    EnterModules({});
    return std::move(out_);
  }

 private:
  // Writes the structs and enums `type` uses, then `type` itself, each once.
  void Visit(const Type& type) {
    switch (type.kind) {
      case TypeKind::kArray:
      case TypeKind::kSequence:
        Visit(*type.element);
        return;
      case TypeKind::kStruct:
        if (!written_.insert(type.name).second) return;
        if (type.base != nullptr) Visit(*type.base);
        for (const Member& member : type.members) Visit(*member.type);
        WriteStruct(type);
        return;
      case TypeKind::kEnum:
        if (written_.insert(type.name).second) WriteEnum(type);
        return;
      case TypeKind::kPrimitive:
      case TypeKind::kString:
        return;
    }
  }

  void WriteStruct(const Type& type) {
    const std::vector<std::string> path = SplitScopedName(type.name);
    EnterModules({path.begin(), path.end() - 1});
    // Members are spelled first: a sequence of arrays adds a typedef, which must come before.
    typedefs_.clear();
    typedef_prefix_ = path.back() + "_array";
    std::string body;
    // The base struct's members come first in `members`, and are declared by the base.
    const std::size_t own_from = type.base != nullptr ? type.base->members.size() : 0;
    for (std::size_t i = own_from; i < type.members.size(); ++i) {
      const Member& member = type.members[i];
      body += member.key ? "  @key " : "  ";
      body += Declaration(*member.type, member.name) + ";\n";
    }
    Separate();
    out_ += typedefs_;
    out_ += kExtensibilityAnnotations[static_cast<std::size_t>(type.extensibility)];
    out_ += "\nstruct " + path.back();
    if (type.base != nullptr) out_ += " : " + type.base->name;
    out_ += " {\n" + body + "};\n";
  }

  void WriteEnum(const Type& type) {
    const std::vector<std::string> path = SplitScopedName(type.name);
    EnterModules({path.begin(), path.end() - 1});
    Separate();
    out_ += "enum " + path.back() + " {\n";
    for (std::size_t i = 0; i < type.enumerators.size(); ++i) {
      out_ += "  " + type.enumerators[i].name + (i + 1 < type.enumerators.size() ? ",\n" : "\n");
    }
    out_ += "};\n";
  }

  // "double grid[2][3]": arrays are written as dimensions after the name.
  std::string Declaration(const Type& type, const std::string& name) {
    const Type* element = &type;
    std::string dimensions;
    while (element->kind == TypeKind::kArray) {
      dimensions += "[" + std::to_string(element->length) + "]";
      element = element->element;
    }
    return Spelling(*element) + " " + name + dimensions;
  }

  std::string Spelling(const Type& type) {
    switch (type.kind) {
      case TypeKind::kPrimitive:
        return std::string(kPrimitiveSpellings[static_cast<std::size_t>(type.primitive)]);
      case TypeKind::kString:  // "string<8>", "wstring"
      case TypeKind::kStruct:
      case TypeKind::kEnum:
        return type.name;
      case TypeKind::kSequence: {
        std::string element = Spelling(*type.element);
        // "> >": fastddsgen 2.3 reads ">>" as a shift.
        if (element.ends_with('>')) element += ' ';
        if (type.bound != 0) element += ", " + std::to_string(type.bound);
        return "sequence<" + element + ">";
      }
      case TypeKind::kArray: {
        // Only as a sequence's element, which IDL can only name through a typedef.
        std::string name = typedef_prefix_ + std::to_string(++typedef_count_);
        const std::string declaration = Declaration(type, name);
        typedefs_ += "typedef " + declaration + ";\n";
        return name;
      }
    }
    return type.name;
  }

  // A blank line between definitions and module lines.
  void Separate() {
    if (!out_.empty()) out_ += "\n";
  }

  // Closes and opens modules so that the next definition is inside `modules`.
  void EnterModules(const std::vector<std::string>& modules) {
    std::size_t common = 0;
    while (common < open_.size() && common < modules.size() && open_[common] == modules[common]) {
      ++common;
    }
    if (open_.size() > common) {
      out_ += "\n";
      for (std::size_t i = common; i < open_.size(); ++i) out_ += i == common ? "};" : " };";
      out_ += "\n";
    }
    if (modules.size() > common) {
      Separate();
      for (std::size_t i = common; i < modules.size(); ++i) {
        out_ += (i == common ? "module " : " module ") + modules[i] + " {";
      }
      out_ += "\n";
    }
    open_ = modules;
  }

  std::string out_;
  std::set<std::string> written_;  // scoped names of the structs and enums already written
  std::vector<std::string> open_;  // the modules open at the end of out_
  std::string typedefs_;           // the typedefs the struct being written needs
  std::string typedef_prefix_;     // "Track_array"
  std::size_t typedef_count_ = 0;  // counts across structs, so that no two typedefs clash
};

}  // namespace

std::string WriteIdl(const Type& root) { return IdlWriter().Run(root); }

}  // namespace plexus::reflect
