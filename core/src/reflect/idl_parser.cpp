#include "reflect/idl_parser.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <utility>

namespace plexus::reflect {
namespace {

using internal::IdlSource;

enum class TokenKind { kIdentifier, kInteger, kFloat, kString, kChar, kPunct, kInclude, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  // Identifier, punctuation, the decoded string literal, or the file an #include names.
  std::string text;
  std::int64_t integer = 0;  // kInteger, kChar
  double real = 0.0;         // kFloat
  int line = 1;
  int column = 1;
};

// A file cannot be parsed past a syntax error, so it unwinds to the file's parse.
struct SyntaxError {
  int line;
  int column;
  std::string message;
};

// Input this deeply nested (parentheses, sequences, modules) is not IDL anyone writes; the limit
// keeps hostile input from exhausting the stack.
constexpr int kMaxNesting = 64;

bool IsIdentifierStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsIdentifierChar(char c) { return IsIdentifierStart(c) || IsDigit(c); }

class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  std::vector<Token> Tokenize() {
    std::vector<Token> tokens;
    while (true) {
      SkipSpaceAndComments();
      Token token;
      token.line = line_;
      token.column = column_;
      if (AtEnd()) {
        tokens.push_back(std::move(token));
        return tokens;
      }
      if (at_line_start_ && Peek() == '#') {
        if (Directive(token)) tokens.push_back(std::move(token));
        continue;
      }
      at_line_start_ = false;
      const char c = Peek();
      if (IsIdentifierStart(c) && !(c == 'L' && (Peek(1) == '"' || Peek(1) == '\''))) {
        token.kind = TokenKind::kIdentifier;
        while (!AtEnd() && IsIdentifierChar(Peek())) token.text += Take();
      } else if (IsDigit(c) || (c == '.' && IsDigit(Peek(1)))) {
        Number(token);
      } else if (c == '"' || c == '\'' || c == 'L') {
        if (c == 'L') Take();  // wide literals are read as narrow ones
        Quoted(token);
      } else {
        Punct(token);
      }
      tokens.push_back(std::move(token));
    }
  }

 private:
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }
  char Take() {
    const char c = text_[pos_++];
    if (c == '\n') {
      ++line_;
      column_ = 1;
      at_line_start_ = true;
    } else {
      ++column_;
    }
    return c;
  }
  [[noreturn]] void Fail(int line, int column, std::string message) const {
    throw SyntaxError{line, column, std::move(message)};
  }

  void SkipSpaceAndComments() {
    while (!AtEnd()) {
      const char c = Peek();
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
        Take();
      } else if (c == '/' && Peek(1) == '/') {
        while (!AtEnd() && Peek() != '\n') Take();
      } else if (c == '/' && Peek(1) == '*') {
        const int line = line_;
        const int column = column_;
        Take();
        Take();
        while (!(Peek() == '*' && Peek(1) == '/')) {
          if (AtEnd()) Fail(line, column, "unterminated /* comment");
          Take();
        }
        Take();
        Take();
      } else {
        return;
      }
    }
  }

  // A preprocessor line. Only #include means something here; it becomes a kInclude token.
  bool Directive(Token& token) {
    std::string line;
    while (!AtEnd() && Peek() != '\n') {
      if (Peek() == '\\' && Peek(1) == '\n') {
        Take();
        Take();
        continue;
      }
      line += Take();
    }
    std::string_view rest(line);
    rest.remove_prefix(1);  // '#'
    auto skip_space = [&rest] {
      while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
    };
    skip_space();
    if (!rest.starts_with("include")) return false;
    rest.remove_prefix(7);
    skip_space();
    const char close = rest.starts_with('"') ? '"' : rest.starts_with('<') ? '>' : '\0';
    const std::size_t end = close == '\0' ? std::string_view::npos : rest.find(close, 1);
    if (end == std::string_view::npos) {
      Fail(token.line, token.column, "malformed #include: expected \"file\" or <file>");
    }
    token.kind = TokenKind::kInclude;
    token.text = std::string(rest.substr(1, end - 1));
    return true;
  }

  void Number(Token& token) {
    const std::size_t start = pos_;
    bool is_float = false;
    if (Peek() == '0' && (Peek(1) == 'x' || Peek(1) == 'X')) {
      Take();
      Take();
      while (!AtEnd() && std::isxdigit(static_cast<unsigned char>(Peek()))) Take();
    } else {
      while (IsDigit(Peek())) Take();
      if (Peek() == '.') {
        is_float = true;
        Take();
        while (IsDigit(Peek())) Take();
      }
      if (Peek() == 'e' || Peek() == 'E') {
        is_float = true;
        Take();
        if (Peek() == '+' || Peek() == '-') Take();
        while (IsDigit(Peek())) Take();
      }
    }
    const std::string_view spelling = text_.substr(start, pos_ - start);
    if (IsIdentifierChar(Peek()) || Peek() == '.') {
      if (Peek() == 'd' || Peek() == 'D') {
        Fail(token.line, token.column, "fixed-point literals are not supported");
      }
      Fail(token.line, token.column, "malformed number \"" + std::string(spelling) + "\"");
    }
    const char* first = spelling.data();
    const char* last = first + spelling.size();
    std::from_chars_result parsed{};
    if (is_float) {
      token.kind = TokenKind::kFloat;
      parsed = std::from_chars(first, last, token.real);
    } else {
      token.kind = TokenKind::kInteger;
      int base = 10;
      if (spelling.size() > 1 && spelling[0] == '0') {
        const bool hex = spelling[1] == 'x' || spelling[1] == 'X';
        base = hex ? 16 : 8;
        first += hex ? 2 : 1;
      }
      parsed = std::from_chars(first, last, token.integer, base);
    }
    if (parsed.ec == std::errc::result_out_of_range) {
      Fail(token.line, token.column, "number " + std::string(spelling) + " is out of range");
    }
    if (parsed.ec != std::errc() || parsed.ptr != last) {
      Fail(token.line, token.column, "malformed number \"" + std::string(spelling) + "\"");
    }
  }

  // A string or character literal, escapes decoded.
  void Quoted(Token& token) {
    const char quote = Take();
    std::string value;
    while (Peek() != quote) {
      if (AtEnd() || Peek() == '\n') {
        Fail(token.line, token.column,
             quote == '"' ? "unterminated string literal" : "unterminated character literal");
      }
      char c = Take();
      if (c == '\\') c = Escape();
      value += c;
    }
    Take();
    if (quote == '"') {
      token.kind = TokenKind::kString;
      token.text = std::move(value);
      return;
    }
    if (value.size() != 1) {
      Fail(token.line, token.column, "a character literal holds exactly one character");
    }
    token.kind = TokenKind::kChar;
    token.integer = static_cast<unsigned char>(value[0]);
  }

  char Escape() {
    const int line = line_;
    const int column = column_ - 1;
    const char c = AtEnd() ? '\0' : Take();
    switch (c) {
      case 'n':
        return '\n';
      case 't':
        return '\t';
      case 'v':
        return '\v';
      case 'b':
        return '\b';
      case 'r':
        return '\r';
      case 'f':
        return '\f';
      case 'a':
        return '\a';
      case '\\':
        return '\\';
      case '?':
        return '?';
      case '\'':
        return '\'';
      case '"':
        return '"';
      case 'x': {
        int value = 0;
        int digits = 0;
        while (digits < 2 && std::isxdigit(static_cast<unsigned char>(Peek()))) {
          const char h = Take();
          value = value * 16 + (IsDigit(h) ? h - '0' : (h | 0x20) - 'a' + 10);
          ++digits;
        }
        if (digits == 0) Fail(line, column, "\\x escape without hex digits");
        return static_cast<char>(value);
      }
      default:
        if (c >= '0' && c <= '7') {
          int value = c - '0';
          for (int digits = 1; digits < 3 && Peek() >= '0' && Peek() <= '7'; ++digits) {
            value = value * 8 + (Take() - '0');
          }
          return static_cast<char>(value);
        }
        Fail(line, column, "unknown escape sequence in literal");
    }
  }

  void Punct(Token& token) {
    static constexpr std::string_view kTwo[] = {"::", "<<", ">>"};
    static constexpr std::string_view kOne = "{}()[]<>;:,=@+-*/%~|&^";
    token.kind = TokenKind::kPunct;
    for (std::string_view two : kTwo) {
      if (text_.substr(pos_).starts_with(two)) {
        token.text = std::string(two);
        Take();
        Take();
        return;
      }
    }
    const char c = Peek();
    if (kOne.find(c) == std::string_view::npos) {
      const bool printable = c > ' ' && c < 0x7f;
      char hex[8];
      std::snprintf(hex, sizeof(hex), "0x%02x", static_cast<unsigned char>(c));
      Fail(token.line, token.column,
           "unexpected character " + (printable ? "'" + std::string(1, c) + "'" : hex));
    }
    token.text = std::string(1, Take());
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
  bool at_line_start_ = true;
};

// Words that cannot name anything: the IDL 4.2 keywords (7.2.4) that fastddsgen 2.3 reserves. It
// lets alias, connector, getter, mirrorport, port, porttype, setter and typename name members,
// and so does this parser.
bool IsKeyword(std::string_view word) {
  static constexpr std::string_view kKeywords[] = {
      "abstract",   "any",         "attribute", "bitfield", "bitmask",    "bitset",    "boolean",
      "case",       "char",        "component", "const",    "consumes",   "context",   "custom",
      "default",    "double",      "emits",     "enum",     "eventtype",  "exception", "factory",
      "FALSE",      "finder",      "fixed",     "float",    "getraises",  "home",      "import",
      "in",         "inout",       "interface", "local",    "long",       "manages",   "map",
      "module",     "multiple",    "native",    "Object",   "octet",      "oneway",    "out",
      "primarykey", "private",     "provides",  "public",   "publishes",  "raises",    "readonly",
      "setraises",  "sequence",    "short",     "string",   "struct",     "supports",  "switch",
      "TRUE",       "truncatable", "typedef",   "typeid",   "typeprefix", "unsigned",  "union",
      "uses",       "ValueBase",   "valuetype", "void",     "wchar",      "wstring",   "int8",
      "uint8",      "int16",       "int32",     "int64",    "uint16",     "uint32",    "uint64"};
  return std::find(std::begin(kKeywords), std::end(kKeywords), word) != std::end(kKeywords);
}

// Definitions IDL has and this parser does not support.
bool IsUnsupportedDefinition(std::string_view word) {
  static constexpr std::string_view kWords[] = {
      "union",  "bitset",   "bitmask", "interface", "exception", "valuetype",
      "native", "abstract", "local",   "custom",    "eventtype", "component",
      "home",   "import",   "typeid",  "typeprefix"};
  return std::find(std::begin(kWords), std::end(kWords), word) != std::end(kWords);
}

std::string_view BaseName(std::string_view path) {
  const std::size_t slash = path.find_last_of("/\\");
  return slash == std::string_view::npos ? path : path.substr(slash + 1);
}

struct Annotations {
  bool key = false;
  std::optional<Extensibility> extensibility;
};

class Parser {
 public:
  Parser(const std::vector<IdlSource>& sources, IdlParseResult& result)
      : sources_(sources), result_(result), states_(sources.size(), FileState::kUnparsed) {}

  void Run() {
    for (std::size_t i = 0; i < sources_.size(); ++i) ParseSource(i);
  }

 private:
  enum class FileState { kUnparsed, kParsing, kParsed };

  // Sets a string member for the duration of a scope.
  class ScopedString {
   public:
    ScopedString(std::string& target, std::string value) : target_(target), saved_(target) {
      target_ = std::move(value);
    }
    ~ScopedString() { target_ = std::move(saved_); }
    ScopedString(const ScopedString&) = delete;
    ScopedString& operator=(const ScopedString&) = delete;

   private:
    std::string& target_;
    std::string saved_;
  };

  class NestingGuard {
   public:
    NestingGuard(Parser& parser, const Token& at) : parser_(parser) {
      if (++parser_.nesting_ > kMaxNesting) {
        parser_.Fail(at, "nested more than " + std::to_string(kMaxNesting) + " levels deep");
      }
    }
    ~NestingGuard() { --parser_.nesting_; }
    NestingGuard(const NestingGuard&) = delete;
    NestingGuard& operator=(const NestingGuard&) = delete;

   private:
    Parser& parser_;
  };

  // --- Files ------------------------------------------------------------------------------------

  void ParseSource(std::size_t index) {
    if (states_[index] != FileState::kUnparsed) return;  // done, or including itself (a cycle)
    states_[index] = FileState::kParsing;
    // An #include parses another file in the middle of this one, in the includer's scope, as
    // the preprocessor would paste it.
    const IdlSource* saved_file = file_;
    std::vector<Token>* saved_tokens = tokens_;
    const std::size_t saved_pos = pos_;
    const std::size_t saved_scope = scope_.size();
    const int saved_nesting = nesting_;
    std::vector<Token> tokens;
    file_ = &sources_[index];
    try {
      tokens = Lexer(file_->text).Tokenize();
      tokens_ = &tokens;
      pos_ = 0;
      ParseDefinitions(/*in_module=*/false);
    } catch (const SyntaxError& error) {
      result_.errors.push_back(Location(error.line, error.column) + ": " + error.message);
    }
    file_ = saved_file;
    tokens_ = saved_tokens;
    pos_ = saved_pos;
    scope_.resize(saved_scope);
    nesting_ = saved_nesting;
    states_[index] = FileState::kParsed;
  }

  void Include(const Token& token) {
    auto by = [this](auto matches) {
      return std::find_if(sources_.begin(), sources_.end(), matches) - sources_.begin();
    };
    std::size_t index = by([&token](const IdlSource& source) { return source.file == token.text; });
    if (index == sources_.size()) {
      index = by([&token](const IdlSource& source) {
        return BaseName(source.file) == BaseName(token.text);
      });
    }
    if (index == sources_.size()) {
      Report(token, "cannot include \"" + token.text + "\": it is not among the IDL sources");
      return;
    }
    ParseSource(index);
  }

  // --- Definitions ------------------------------------------------------------------------------

  void ParseDefinitions(bool in_module) {
    while (true) {
      const Token& token = Peek();
      if (token.kind == TokenKind::kEnd) {
        if (in_module) Fail(token, "unexpected end of file: a module is missing its '}'");
        return;
      }
      if (in_module && IsPunct(token, "}")) return;
      if (token.kind == TokenKind::kInclude) {
        Include(Next());
        continue;
      }
      ParseDefinition();
    }
  }

  void ParseDefinition() {
    const Annotations annotations = ParseAnnotations();
    const Token& token = Next();
    std::string what;
    if (IsWord(token, "module")) {
      what = ParseModule();
    } else if (IsWord(token, "struct")) {
      what = ParseStruct(annotations);
    } else if (IsWord(token, "enum")) {
      what = ParseEnum();
    } else if (IsWord(token, "typedef")) {
      what = ParseTypedef();
    } else if (IsWord(token, "const")) {
      what = ParseConst();
    } else if (token.kind == TokenKind::kIdentifier && IsUnsupportedDefinition(token.text)) {
      // Reported, and skipped so that the rest of the file still counts.
      Report(token, "\"" + token.text + "\" definitions are not supported");
      SkipDefinition();
      what = token.text;
    } else {
      Fail(token, "expected a definition (module, struct, enum, typedef or const), found " +
                      Describe(token));
    }
    ExpectPunct(";", "after " + what);
  }

  std::string ParseModule() {
    const Token& name = ExpectName("a module name");
    NestingGuard nesting(*this, name);
    ExpectPunct("{", "after module " + name.text);
    scope_.push_back(name.text);
    ParseDefinitions(/*in_module=*/true);
    scope_.pop_back();
    Next();  // '}'
    return "module " + Scoped(name.text);
  }

  std::string ParseStruct(const Annotations& annotations) {
    const Token& name_token = ExpectName("a struct name");
    Type type;
    type.kind = TypeKind::kStruct;
    type.name = Scoped(name_token.text);
    type.extensibility = annotations.extensibility.value_or(Extensibility::kAppendable);
    type.location = Location(name_token);
    std::string what = "struct " + type.name;
    if (IsPunct(Peek(), ";")) {
      Report(name_token, "forward declarations are not supported (" + what + ")");
      return what;
    }
    ScopedString context(context_, what);
    bool broken = false;
    if (ConsumePunct(":")) {
      const Token& base_token = Peek();
      const Type* base = ParseTypeSpec();
      if (base != nullptr && base->kind != TypeKind::kStruct) {
        Report(base_token, "base type " + base->name + " is not a struct");
        base = nullptr;
      }
      broken = base == nullptr;
      if (base != nullptr) {
        type.base = base;
        type.members = base->members;
      }
    }
    ExpectPunct("{", "to open " + what);
    while (!IsPunct(Peek(), "}")) {
      const Annotations member_annotations = ParseAnnotations();
      const Type* member_type = ParseTypeSpec();
      do {
        const Token& member_name = ExpectName("a member name");
        const Type* declared = ParseArrayDimensions(member_type);
        if (declared == nullptr) {
          broken = true;
        } else if (std::any_of(type.members.begin(), type.members.end(),
                               [&](const Member& m) { return m.name == member_name.text; })) {
          Report(member_name, "duplicate member \"" + member_name.text + "\"");
          broken = true;
        } else {
          type.members.push_back({member_name.text, declared, member_annotations.key});
        }
      } while (ConsumePunct(","));
      ExpectPunct(";", "after a member");
    }
    Next();  // '}'
    if (!broken && Define(name_token, type.name)) result_.registry.Add(std::move(type));
    return what;
  }

  std::string ParseEnum() {
    const Token& name_token = ExpectName("an enum name");
    Type type;
    type.kind = TypeKind::kEnum;
    type.name = Scoped(name_token.text);
    type.location = Location(name_token);
    std::string what = "enum " + type.name;
    ScopedString context(context_, what);
    ExpectPunct("{", "to open " + what);
    bool broken = false;
    do {
      // @value is ignored, as fastddsgen 2.3 ignores it: enumerators count from 0.
      ParseAnnotations();
      const Token& enumerator = ExpectName("an enumerator");
      if (std::any_of(type.enumerators.begin(), type.enumerators.end(),
                      [&](const Enumerator& e) { return e.name == enumerator.text; })) {
        Report(enumerator, "duplicate enumerator \"" + enumerator.text + "\"");
        broken = true;
      }
      type.enumerators.push_back(
          {enumerator.text, static_cast<std::uint32_t>(type.enumerators.size())});
    } while (ConsumePunct(","));
    ExpectPunct("}", "to close " + what);
    if (!broken && Define(name_token, type.name)) result_.registry.Add(std::move(type));
    return what;
  }

  std::string ParseTypedef() {
    ScopedString context(context_, "a typedef");
    const Type* type = ParseTypeSpec();
    std::string what = "typedef";
    do {
      const Token& name = ExpectName("a typedef name");
      what = "typedef " + Scoped(name.text);
      const Type* declared = ParseArrayDimensions(type);
      if (declared != nullptr && Define(name, Scoped(name.text))) {
        result_.registry.AddAlias(Scoped(name.text), declared);
      }
    } while (ConsumePunct(","));
    return what;
  }

  std::string ParseConst() {
    const Token& type_token = Peek();
    const Type* type = [this] {
      ScopedString context(context_, "a const");
      return ParseTypeSpec();
    }();
    const Token& name = ExpectName("a constant name");
    const std::string scoped = Scoped(name.text);
    std::string what = "const " + scoped;
    ScopedString context(context_, what);
    ExpectPunct("=", "in " + what);
    const Token& value_token = Peek();
    std::optional<Constant> value = ParseConstExpr();
    if (type == nullptr || !value) return what;
    value = ConvertConstant(type_token, *type, value_token, std::move(*value));
    if (value && Define(name, scoped)) result_.registry.AddConstant(scoped, std::move(*value));
    return what;
  }

  // Checks the value of a constant against its declared type; integers promote to floats.
  std::optional<Constant> ConvertConstant(const Token& type_token, const Type& type,
                                          const Token& value_token, Constant value) {
    if (type.kind == TypeKind::kString) {
      if (std::holds_alternative<std::string>(value)) return value;
    } else if (type.kind != TypeKind::kPrimitive) {
      Report(type_token, "constants of type " + type.name + " are not supported");
      return std::nullopt;
    } else if (type.primitive == Primitive::kBool) {
      if (std::holds_alternative<bool>(value)) return value;
    } else if (type.primitive == Primitive::kFloat || type.primitive == Primitive::kDouble) {
      if (const auto* integer = std::get_if<std::int64_t>(&value)) {
        return static_cast<double>(*integer);
      }
      if (std::holds_alternative<double>(value)) return value;
    } else if (const auto* integer = std::get_if<std::int64_t>(&value)) {
      // char and wchar constants hold the character's code, like integers.
      const Primitive range = type.primitive == Primitive::kChar    ? Primitive::kUInt8
                              : type.primitive == Primitive::kWChar ? Primitive::kUInt32
                                                                    : type.primitive;
      if (IntegerFits(range, *integer)) return value;
      Report(value_token, "value " + std::to_string(*integer) + " does not fit in " + type.name);
      return std::nullopt;
    }
    Report(value_token, "a constant of type " + type.name + " cannot hold " + ConstantKind(value));
    return std::nullopt;
  }

  // Skips an unsupported definition up to (not including) its ';'.
  void SkipDefinition() {
    int depth = 0;
    while (true) {
      const Token& token = Peek();
      if (token.kind == TokenKind::kEnd) return;  // ExpectPunct reports the missing ';'
      if (depth == 0 && IsPunct(token, ";")) return;
      if (IsPunct(token, "{")) ++depth;
      if (IsPunct(token, "}") && --depth < 0) return;
      Next();
    }
  }

  Annotations ParseAnnotations() {
    Annotations annotations;
    while (ConsumePunct("@")) {
      const Token& name = Next();
      // Annotation names are identifiers; `default` is the one keyword that names one.
      if (name.kind != TokenKind::kIdentifier || (IsKeyword(name.text) && name.text != "default")) {
        Fail(name, "expected an annotation name after '@', found " + Describe(name));
      }
      std::vector<const Token*> arguments;
      if (ConsumePunct("(")) {
        for (int depth = 0; depth > 0 || !IsPunct(Peek(), ")");) {
          const Token& token = Next();
          if (token.kind == TokenKind::kEnd) Fail(token, "unterminated @" + name.text + "(...)");
          if (IsPunct(token, "(")) ++depth;
          if (IsPunct(token, ")")) --depth;
          arguments.push_back(&token);
        }
        Next();  // ')'
      }
      const std::string_view argument =
          arguments.size() == 1 ? std::string_view(arguments[0]->text) : std::string_view();
      if (name.text == "key") {
        annotations.key = arguments.empty() || argument == "TRUE";
      } else if (name.text == "final") {
        annotations.extensibility = Extensibility::kFinal;
      } else if (name.text == "appendable") {
        annotations.extensibility = Extensibility::kAppendable;
      } else if (name.text == "mutable") {
        annotations.extensibility = Extensibility::kMutable;
      } else if (name.text == "extensibility") {
        if (argument == "FINAL") {
          annotations.extensibility = Extensibility::kFinal;
        } else if (argument == "APPENDABLE") {
          annotations.extensibility = Extensibility::kAppendable;
        } else if (argument == "MUTABLE") {
          annotations.extensibility = Extensibility::kMutable;
        } else {
          Report(name, "@extensibility takes FINAL, APPENDABLE or MUTABLE");
        }
      }
      // Every other annotation (@id, @default, @optional, @value, ...) changes nothing in the
      // CDR that fastddsgen 2.3 generates, so it is skipped.
    }
    return annotations;
  }

  // --- Types ------------------------------------------------------------------------------------

  // nullptr after reporting a semantic error (the tokens of the type are consumed either way).
  const Type* ParseTypeSpec() {
    const Token& token = Next();
    if (IsPunct(token, "::")) return ResolveType(ParseScopedName(token));
    if (token.kind != TokenKind::kIdentifier) {
      Fail(token, "expected a type, found " + Describe(token));
    }
    const std::string& word = token.text;
    static const std::map<std::string_view, Primitive> kSimple = {
        {"boolean", Primitive::kBool}, {"char", Primitive::kChar},
        {"wchar", Primitive::kWChar},  {"octet", Primitive::kOctet},
        {"int8", Primitive::kInt8},    {"uint8", Primitive::kUInt8},
        {"int16", Primitive::kInt16},  {"uint16", Primitive::kUInt16},
        {"int32", Primitive::kInt32},  {"uint32", Primitive::kUInt32},
        {"int64", Primitive::kInt64},  {"uint64", Primitive::kUInt64},
        {"short", Primitive::kInt16},  {"float", Primitive::kFloat},
        {"double", Primitive::kDouble}};
    if (auto it = kSimple.find(word); it != kSimple.end()) return InternPrimitive(it->second);
    if (word == "long") {
      if (ConsumeWord("long")) return InternPrimitive(Primitive::kInt64);
      if (ConsumeWord("double")) {
        Report(token,
               "long double is not supported: no C++ type holds its 16-byte CDR form "
               "portably");
        return nullptr;
      }
      return InternPrimitive(Primitive::kInt32);
    }
    if (word == "unsigned") {
      if (ConsumeWord("short")) return InternPrimitive(Primitive::kUInt16);
      if (ConsumeWord("long")) {
        return InternPrimitive(ConsumeWord("long") ? Primitive::kUInt64 : Primitive::kUInt32);
      }
      Fail(Peek(), "expected short or long after unsigned, found " + Describe(Peek()));
    }
    if (word == "string" || word == "wstring") {
      std::optional<std::uint32_t> bound = 0;
      if (ConsumePunct("<")) {
        bound = ParseBound("string bound", /*in_angles=*/true);
        ExpectCloseAngle(word);
      }
      if (!bound) return nullptr;
      return result_.registry.Intern(StringType(*bound, word == "wstring"));
    }
    if (word == "sequence") {
      NestingGuard nesting(*this, token);
      ExpectPunct("<", "after sequence");
      const Type* element = ParseTypeSpec();
      std::optional<std::uint32_t> bound = 0;
      if (ConsumePunct(",")) bound = ParseBound("sequence bound", /*in_angles=*/true);
      ExpectCloseAngle("sequence");
      if (element == nullptr || !bound) return nullptr;
      return result_.registry.Intern(SequenceType(*element, *bound));
    }
    if (IsKeyword(word)) {
      if (word == "map" || word == "fixed" || word == "any" || word == "Object" ||
          word == "ValueBase") {
        Report(token, "type \"" + word + "\" is not supported");
        if (IsPunct(Peek(), "<")) SkipAngles();
        return nullptr;
      }
      Fail(token, "expected a type, found " + Describe(token));
    }
    return ResolveType(ParseScopedName(token));
  }

  const Type* InternPrimitive(Primitive primitive) {
    return result_.registry.Intern(PrimitiveType(primitive));
  }

  // `name[N][M]` after a declarator name: nested arrays, the outermost dimension first.
  const Type* ParseArrayDimensions(const Type* element) {
    std::vector<std::optional<std::uint32_t>> dimensions;
    while (ConsumePunct("[")) {
      dimensions.push_back(ParseBound("array dimension", /*in_angles=*/false));
      ExpectPunct("]", "after an array dimension");
    }
    const Type* type = element;
    for (auto it = dimensions.rbegin(); it != dimensions.rend() && type != nullptr; ++it) {
      type = *it ? result_.registry.Intern(ArrayType(*type, **it)) : nullptr;
    }
    return type;
  }

  void SkipAngles() {
    int depth = 0;
    do {
      const Token& token = Next();
      if (token.kind == TokenKind::kEnd) Fail(token, "unexpected end of file in '<...>'");
      if (IsPunct(token, "<")) ++depth;
      if (IsPunct(token, ">")) --depth;
      if (IsPunct(token, ">>")) depth -= 2;
    } while (depth > 0);
  }

  // A type name as written, from its first token: "SampleHeader", "::plexus::msg::Scalar".
  struct ScopedName {
    std::string text;
    const Token* token;
  };
  ScopedName ParseScopedName(const Token& first) {
    ScopedName name{"", &first};
    if (IsPunct(first, "::")) {
      name.text = "::";
      name.text += ExpectName("a name after '::'").text;
    } else {
      name.text = first.text;
    }
    while (ConsumePunct("::")) name.text += "::" + ExpectName("a name after '::'").text;
    return name;
  }

  // Relative names resolve as in C++: from the enclosing module outwards.
  template <typename Lookup>
  auto Resolve(const std::string& name, Lookup lookup) -> decltype(lookup(name)) {
    if (name.starts_with("::")) return lookup(name.substr(2));
    for (std::size_t depth = scope_.size() + 1; depth-- > 0;) {
      std::string candidate;
      for (std::size_t i = 0; i < depth; ++i) candidate += scope_[i] + "::";
      if (auto found = lookup(candidate + name)) return found;
    }
    return nullptr;
  }
  const Type* FindType(const std::string& name) {
    return Resolve(name, [this](const std::string& n) { return result_.registry.Find(n); });
  }
  const Constant* FindConstant(const std::string& name) {
    return Resolve(name, [this](const std::string& n) { return result_.registry.FindConstant(n); });
  }

  const Type* ResolveType(const ScopedName& name) {
    if (const Type* type = FindType(name.text)) return type;
    Report(*name.token, FindConstant(name.text) != nullptr
                            ? "\"" + name.text + "\" is a constant, not a type"
                            : "unknown type \"" + name.text + "\"");
    return nullptr;
  }

  // --- Constant expressions (IDL 4.2, 7.4.1.4.3) -----------------------------------------------

  std::optional<std::uint32_t> ParseBound(const std::string& what, bool in_angles) {
    const Token& token = Peek();
    const bool saved = in_angles_;
    in_angles_ = in_angles;
    std::optional<Constant> value = ParseConstExpr();
    in_angles_ = saved;
    if (!value) return std::nullopt;
    const auto* integer = std::get_if<std::int64_t>(&*value);
    if (integer == nullptr) {
      Report(token, what + " must be an integer, not " + ConstantKind(*value));
      return std::nullopt;
    }
    if (*integer < 1 || *integer > std::numeric_limits<std::uint32_t>::max()) {
      Report(token, what + " " + std::to_string(*integer) + " is not within 1..4294967295");
      return std::nullopt;
    }
    return static_cast<std::uint32_t>(*integer);
  }

  // Each level returns nullopt after reporting a semantic error, but still consumes its tokens.
  std::optional<Constant> ParseConstExpr() { return ParseBinary(0); }

  std::optional<Constant> ParseBinary(int level) {
    // Lowest precedence first.
    static const std::vector<std::vector<std::string_view>> kLevels = {
        {"|"}, {"^"}, {"&"}, {"<<", ">>"}, {"+", "-"}, {"*", "/", "%"}};
    if (level == static_cast<int>(kLevels.size())) return ParseUnary();
    std::optional<Constant> left = ParseBinary(level + 1);
    while (true) {
      const Token& op = Peek();
      const auto& ops = kLevels[level];
      if (op.kind != TokenKind::kPunct || std::find(ops.begin(), ops.end(), op.text) == ops.end() ||
          (op.text == ">>" && in_angles_)) {  // `sequence<sequence<long, 3>>` closes, as in C++
        return left;
      }
      Next();
      std::optional<Constant> right = ParseBinary(level + 1);
      left = left && right ? Apply(op, *left, *right) : std::nullopt;
    }
  }

  std::optional<Constant> ParseUnary() {
    const Token& op = Peek();
    if (!IsPunct(op, "-") && !IsPunct(op, "+") && !IsPunct(op, "~")) return ParsePrimary();
    Next();
    NestingGuard nesting(*this, op);
    std::optional<Constant> operand = ParseUnary();
    if (!operand) return std::nullopt;
    if (const auto* integer = std::get_if<std::int64_t>(&*operand)) {
      if (op.text == "+") return operand;
      if (op.text == "~") return ~*integer;
      if (*integer != std::numeric_limits<std::int64_t>::min()) return -*integer;
      Report(op, "integer overflow in constant expression");
      return std::nullopt;
    }
    if (const auto* real = std::get_if<double>(&*operand); real != nullptr && op.text != "~") {
      return op.text == "-" ? -*real : *real;
    }
    Report(op, "operator " + op.text + " cannot be applied to " + ConstantKind(*operand));
    return std::nullopt;
  }

  std::optional<Constant> ParsePrimary() {
    const Token& token = Next();
    switch (token.kind) {
      case TokenKind::kInteger:
      case TokenKind::kChar:
        return token.integer;
      case TokenKind::kFloat:
        return token.real;
      case TokenKind::kString: {
        std::string text = token.text;
        while (Peek().kind == TokenKind::kString) text += Next().text;  // "a" "b" is "ab"
        return text;
      }
      default:
        break;
    }
    if (IsPunct(token, "(")) {
      NestingGuard nesting(*this, token);
      const bool saved = in_angles_;
      in_angles_ = false;
      std::optional<Constant> value = ParseConstExpr();
      in_angles_ = saved;
      ExpectPunct(")", "to close '('");
      return value;
    }
    if (IsWord(token, "TRUE")) return true;
    if (IsWord(token, "FALSE")) return false;
    if (IsPunct(token, "::") || (token.kind == TokenKind::kIdentifier && !IsKeyword(token.text))) {
      const ScopedName name = ParseScopedName(token);
      if (const Constant* constant = FindConstant(name.text)) return *constant;
      Report(token, FindType(name.text) != nullptr
                        ? "\"" + name.text + "\" is a type, not a constant"
                        : "unknown constant \"" + name.text + "\"");
      return std::nullopt;
    }
    Fail(token, "expected a constant expression, found " + Describe(token));
  }

  std::optional<Constant> Apply(const Token& op, const Constant& left, const Constant& right) {
    const std::string& o = op.text;
    const auto* l = std::get_if<std::int64_t>(&left);
    const auto* r = std::get_if<std::int64_t>(&right);
    if (l != nullptr && r != nullptr) {
      std::int64_t result = 0;
      bool overflow = false;
      if (o == "+") {
        overflow = __builtin_add_overflow(*l, *r, &result);
      } else if (o == "-") {
        overflow = __builtin_sub_overflow(*l, *r, &result);
      } else if (o == "*") {
        overflow = __builtin_mul_overflow(*l, *r, &result);
      } else if (o == "/" || o == "%") {
        if (*r == 0) {
          Report(op, "division by zero in constant expression");
          return std::nullopt;
        }
        overflow = *l == std::numeric_limits<std::int64_t>::min() && *r == -1;
        if (!overflow) result = o == "/" ? *l / *r : *l % *r;
      } else if (o == "<<" || o == ">>") {
        if (*r < 0 || *r > 63) {
          Report(op, "shift by " + std::to_string(*r) + " in constant expression");
          return std::nullopt;
        }
        result =
            o == ">>" ? *l >> *r : static_cast<std::int64_t>(static_cast<std::uint64_t>(*l) << *r);
        overflow = o == "<<" && (result >> *r) != *l;
      } else {
        result = o == "&" ? (*l & *r) : o == "|" ? (*l | *r) : (*l ^ *r);
      }
      if (overflow) {
        Report(op, "integer overflow in constant expression");
        return std::nullopt;
      }
      return result;
    }
    if (IsNumber(left) && IsNumber(right) && (o == "+" || o == "-" || o == "*" || o == "/")) {
      const double a = AsDouble(left);
      const double b = AsDouble(right);
      return o == "+" ? a + b : o == "-" ? a - b : o == "*" ? a * b : a / b;
    }
    Report(op, "operator " + o + " cannot be applied to " + ConstantKind(left) + " and " +
                   ConstantKind(right));
    return std::nullopt;
  }

  static bool IsNumber(const Constant& value) {
    return std::holds_alternative<std::int64_t>(value) || std::holds_alternative<double>(value);
  }
  static double AsDouble(const Constant& value) {
    if (const auto* integer = std::get_if<std::int64_t>(&value)) {
      return static_cast<double>(*integer);
    }
    return std::get<double>(value);
  }
  static std::string ConstantKind(const Constant& value) {
    constexpr const char* kKinds[] = {"an integer", "a floating-point number", "a string",
                                      "a boolean"};
    return kKinds[value.index()];
  }

  // --- Tokens -----------------------------------------------------------------------------------

  const Token& Peek() const { return (*tokens_)[pos_]; }
  const Token& Next() {
    const Token& token = (*tokens_)[pos_];
    if (token.kind != TokenKind::kEnd) ++pos_;  // the end token stays
    return token;
  }
  static bool IsPunct(const Token& token, std::string_view punct) {
    return token.kind == TokenKind::kPunct && token.text == punct;
  }
  static bool IsWord(const Token& token, std::string_view word) {
    return token.kind == TokenKind::kIdentifier && token.text == word;
  }
  bool ConsumePunct(std::string_view punct) {
    if (!IsPunct(Peek(), punct)) return false;
    Next();
    return true;
  }
  bool ConsumeWord(std::string_view word) {
    if (!IsWord(Peek(), word)) return false;
    Next();
    return true;
  }
  void ExpectPunct(std::string_view punct, const std::string& where) {
    if (!ConsumePunct(punct)) {
      Fail(Peek(),
           "expected '" + std::string(punct) + "' " + where + ", found " + Describe(Peek()));
    }
  }
  // The '>' closing `string<...>` or `sequence<...>`; half of a '>>' when two close at once.
  void ExpectCloseAngle(const std::string& what) {
    Token& token = (*tokens_)[pos_];
    if (IsPunct(token, ">>")) {
      token.text = ">";
      ++token.column;
      return;
    }
    ExpectPunct(">", "to close " + what + "<...>");
  }
  const Token& ExpectName(const std::string& what) {
    const Token& token = Next();
    if (token.kind != TokenKind::kIdentifier || IsKeyword(token.text)) {
      Fail(token, "expected " + what + ", found " + Describe(token));
    }
    return token;
  }
  static std::string Describe(const Token& token) {
    switch (token.kind) {
      case TokenKind::kIdentifier:
        return "\"" + token.text + "\"";
      case TokenKind::kPunct:
        return "'" + token.text + "'";
      case TokenKind::kInteger:
      case TokenKind::kFloat:
        return "a number";
      case TokenKind::kString:
        return "a string literal";
      case TokenKind::kChar:
        return "a character literal";
      case TokenKind::kInclude:
        return "#include";
      case TokenKind::kEnd:
        break;
    }
    return "end of file";
  }

  // --- Names and errors -------------------------------------------------------------------------

  std::string Scoped(const std::string& name) const {
    std::string scoped;
    for (const std::string& module : scope_) scoped += module + "::";
    return scoped + name;
  }

  // Records the definition of a scoped name; false (and an error) when it is taken.
  bool Define(const Token& token, const std::string& scoped) {
    auto [it, inserted] = defined_at_.emplace(scoped, Location(token));
    if (!inserted) Report(token, scoped + " is already defined at " + it->second);
    return inserted;
  }

  std::string Location(int line, int column) const {
    return file_->file + ":" + std::to_string(line) + ":" + std::to_string(column);
  }
  std::string Location(const Token& token) const { return Location(token.line, token.column); }

  [[noreturn]] void Fail(const Token& token, std::string message) const {
    throw SyntaxError{token.line, token.column, std::move(message)};
  }
  // A semantic error: recorded, and parsing goes on.
  void Report(const Token& token, const std::string& message) {
    result_.errors.push_back(Location(token) + ": " + message +
                             (context_.empty() ? "" : " in " + context_));
  }

  const std::vector<IdlSource>& sources_;
  IdlParseResult& result_;
  std::vector<FileState> states_;
  const IdlSource* file_ = nullptr;
  std::vector<Token>* tokens_ = nullptr;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;  // enclosing modules
  std::string context_;             // "struct plexus::msg::Scalar", for semantic errors
  std::map<std::string, std::string> defined_at_;  // scoped name -> "file:line:column"
  int nesting_ = 0;
  bool in_angles_ = false;  // parsing a bound inside <...>
};

}  // namespace

IdlParseResult ParseIdl(const std::vector<IdlSource>& sources) {
  IdlParseResult result;
  Parser(sources, result).Run();
  return result;
}

}  // namespace plexus::reflect
