#include "herding_recording/cdr_decoder.hpp"

#include <cctype>
#include <cstring>
#include <set>
#include <sstream>

namespace herding_recording {

namespace {

struct Token {
  std::string text;
  int line;
};

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      i += 2;
      while (i + 1 < s.size() && !(s[i] == '*' && s[i + 1] == '/')) {
        if (s[i] == '\n') ++line;
        ++i;
      }
      i += 2;
    } else if (c == '#') {  // preprocessor line
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '@') {
      std::size_t j = i + 1;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      out.push_back({s.substr(i, j - i), line});
      i = j;
    } else if (c == ':' && i + 1 < s.size() && s[i + 1] == ':') {
      out.push_back({"::", line});
      i += 2;
    } else if (c == '"') {
      std::size_t j = i + 1;
      while (j < s.size() && s[j] != '"') ++j;
      out.push_back({s.substr(i, j + 1 - i), line});
      i = j + 1;
    } else {
      out.push_back({std::string(1, c), line});
      ++i;
    }
  }
  return out;
}

const std::map<std::string, std::size_t>& primitive_sizes() {
  static const std::map<std::string, std::size_t> kSizes = {
      {"boolean", 1}, {"char", 1},   {"octet", 1},  {"int8", 1},   {"uint8", 1}, {"int16", 2},
      {"uint16", 2},  {"short", 2},  {"int32", 4},  {"uint32", 4}, {"long", 4},  {"float", 4},
      {"int64", 8},   {"uint64", 8}, {"double", 8}, {"string", 4},
  };
  return kSizes;
}

std::string join(const std::vector<std::string>& scope, const std::string& name) {
  std::string out;
  for (const auto& s : scope) out += s + "::";
  return out + name;
}

// A struct member as written, its type name not yet resolved.
struct PendingMember {
  std::string type_name;
  bool sequence;
  std::size_t array;
  std::string name;
  int line;
};

struct PendingStruct {
  std::string name;  // scoped
  std::vector<PendingMember> members;
  std::vector<std::string> scope;  // where it was declared, for name lookup
};

// The structs of an IDL text, in order, by recursive descent over its tokens.
class IdlParser {
 public:
  explicit IdlParser(std::vector<Token> tokens) : tokens_(std::move(tokens)) {}
  std::vector<PendingStruct> parse();

 private:
  [[noreturn]] void err(const std::string& what) const;
  void expect(const std::string& t);
  bool next_is(const std::string& t) const { return i_ < tokens_.size() && tokens_[i_].text == t; }
  std::string scoped_name();
  void skip_annotation();
  void module();
  void close_brace();
  void struct_definition();
  PendingMember member();

  std::vector<Token> tokens_;
  std::size_t i_ = 0;
  std::vector<std::string> scope_;
  // Braces opened by modules vs other constructs, to pop the scope right.
  std::vector<bool> brace_is_module_;
  std::vector<PendingStruct> structs_;
};

std::vector<PendingStruct> IdlParser::parse() {
  while (i_ < tokens_.size()) {
    const std::string& t = tokens_[i_].text;
    if (t[0] == '@') {
      skip_annotation();
    } else if (t == "module") {
      module();
    } else if (t == "}") {
      close_brace();
    } else if (t == "const") {
      while (i_ < tokens_.size() && tokens_[i_].text != ";") ++i_;
      expect(";");
    } else if (t == "struct") {
      struct_definition();
    } else if (t == ";") {
      ++i_;
    } else {
      err("unsupported IDL construct '" + t + "'");
    }
  }
  return std::move(structs_);
}

void IdlParser::err(const std::string& what) const {
  const int line =
      i_ < tokens_.size() ? tokens_[i_].line : (tokens_.empty() ? 0 : tokens_.back().line);
  throw CdrError("IDL line " + std::to_string(line) + ": " + what);
}

void IdlParser::expect(const std::string& t) {
  if (!next_is(t)) err("expected '" + t + "'");
  ++i_;
}

std::string IdlParser::scoped_name() {
  std::string n;
  if (next_is("::")) {
    n = "::";
    ++i_;
  }
  if (i_ >= tokens_.size()) err("expected a name");
  n += tokens_[i_++].text;
  while (next_is("::")) {
    ++i_;
    if (i_ >= tokens_.size()) err("expected a name after '::'");
    n += "::" + tokens_[i_++].text;
  }
  return n;
}

void IdlParser::skip_annotation() {
  const std::string a = tokens_[i_].text;
  if (a == "@appendable" || a == "@mutable") {
    err(a + " structs use XCDR2, which this decoder (and XCDR1 peers) do not read");
  }
  ++i_;
  if (next_is("(")) {
    int depth = 0;
    do {
      if (tokens_[i_].text == "(") ++depth;
      if (tokens_[i_].text == ")") --depth;
      ++i_;
    } while (i_ < tokens_.size() && depth > 0);
  }
}

void IdlParser::module() {
  ++i_;
  if (i_ >= tokens_.size()) err("module without a name");
  scope_.push_back(tokens_[i_++].text);
  expect("{");
  brace_is_module_.push_back(true);
}

void IdlParser::close_brace() {
  ++i_;
  if (brace_is_module_.empty()) err("unbalanced '}'");
  brace_is_module_.pop_back();
  scope_.pop_back();
  if (next_is(";")) ++i_;
}

void IdlParser::struct_definition() {
  ++i_;
  if (i_ >= tokens_.size()) err("struct without a name");
  const std::string name = join(scope_, tokens_[i_++].text);
  if (next_is(";")) {  // forward declaration
    ++i_;
    return;
  }
  if (next_is(":")) err("struct inheritance not supported");
  expect("{");
  std::vector<PendingMember> members;
  while (i_ < tokens_.size() && tokens_[i_].text != "}") members.push_back(member());
  expect("}");
  if (next_is(";")) ++i_;
  structs_.push_back({name, std::move(members), scope_});
}

PendingMember IdlParser::member() {
  while (i_ < tokens_.size() && tokens_[i_].text[0] == '@') skip_annotation();
  PendingMember m{};
  m.line = tokens_[i_].line;
  if (tokens_[i_].text == "sequence") {
    ++i_;
    expect("<");
    m.type_name = scoped_name();
    if (next_is(",")) i_ += 2;  // bounded sequence
    expect(">");
    m.sequence = true;
  } else {
    m.type_name = scoped_name();
    if (m.type_name == "unsigned") {
      m.type_name = "u" + scoped_name();  // unsigned long/short -> ulong/ushort
      if (m.type_name == "ulong") m.type_name = "uint32";
      if (m.type_name == "ushort") m.type_name = "uint16";
    }
    if (m.type_name == "string" && next_is("<")) i_ += 3;  // bounded string<N>
  }
  if (i_ >= tokens_.size()) err("member without a name");
  m.name = tokens_[i_++].text;
  if (next_is("[")) {
    ++i_;
    m.array = static_cast<std::size_t>(std::stoul(tokens_[i_++].text));
    expect("]");
  }
  expect(";");
  return m;
}

}  // namespace

class CdrDecoder::Stream {
 public:
  Stream(const std::uint8_t* data, std::size_t size) : p_(data), size_(size) {}
  void align(std::size_t n) {
    const std::size_t a = std::min<std::size_t>(n, 8);
    pos_ = (pos_ + a - 1) / a * a;
  }
  const std::uint8_t* take(std::size_t n) {
    if (pos_ + n > size_) {
      throw CdrError("payload too short: need " + std::to_string(n) + " bytes at offset " +
                     std::to_string(pos_ + 4) + ", have " +
                     std::to_string(size_ - std::min(pos_, size_)));
    }
    const std::uint8_t* q = p_ + pos_;
    pos_ += n;
    return q;
  }
  template <typename T>
  T read() {
    align(sizeof(T));
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  std::size_t pos() const { return pos_; }
  std::size_t size() const { return size_; }
  // Nesting of structs being decoded: a schema whose type contains itself would recurse
  // until the stack ran out, and a recording's schema is input like any other.
  void enter_struct(const std::string& name) {
    constexpr int kMaxNesting = 64;
    if (++nesting_ > kMaxNesting) {
      throw CdrError("structs nested deeper than " + std::to_string(kMaxNesting) + " at " + name +
                     " (a type that contains itself?)");
    }
  }
  void leave_struct() { --nesting_; }

 private:
  int nesting_ = 0;
  const std::uint8_t* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

CdrDecoder::CdrDecoder(const std::string& idl_text) {
  const std::vector<PendingStruct> pending = IdlParser(tokenize(idl_text)).parse();
  // Resolve member type names now that every struct is known.
  for (const auto& p : pending) structs_[p.name];
  for (const auto& p : pending) {
    Struct& s = structs_[p.name];
    for (const auto& m : p.members) {
      TypeRef ref;
      ref.sequence = m.sequence;
      ref.array = m.array;
      std::string tn = m.type_name;
      if (tn == "long") tn = "int32";
      if (tn == "short") tn = "int16";
      if (tn == "bool") tn = "boolean";
      if (primitive_sizes().count(tn)) {
        ref.name = tn;
      } else {
        ref.name = resolve(tn, p.scope);
        if (ref.name.empty()) {
          throw CdrError("IDL line " + std::to_string(m.line) + ": unknown type '" + m.type_name +
                         "' of member '" + m.name + "'");
        }
      }
      s.members.push_back({m.name, ref});
    }
  }
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") + 1 - b);
}

// "pkg/Type" or "pkg/msg/Type" -> "pkg/msg/Type"; a bare "Type" is of `package`.
std::string msg_type_name(const std::string& type, const std::string& package) {
  const auto slash = type.find('/');
  if (slash == std::string::npos) return package + "/msg/" + type;
  if (type.find('/', slash + 1) != std::string::npos) return type;
  return type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
}

}  // namespace

CdrDecoder CdrDecoder::of_schema(const std::string& encoding, const std::string& name,
                                 const std::string& data) {
  if (encoding == "omgidl") return CdrDecoder(data);
  if (encoding == "ros2msg") {
    CdrDecoder d;
    d.parse_ros2msg(name, data);
    return d;
  }
  throw CdrError("schema encoding '" + encoding + "' is neither ros2msg nor omgidl");
}

// Sections split by a line of '=' and a "MSG: pkg/Type" line, the first one `root_type`'s.
// Field lines are "type name [default]"; "type NAME=value" lines are constants.
void CdrDecoder::parse_ros2msg(const std::string& root_type, const std::string& text) {
  struct Pending {
    std::string struct_name, member, type;
    std::size_t line;
  };
  std::vector<Pending> pending;
  std::string current = msg_type_name(root_type, "");
  if (current.find("/msg/") == std::string::npos || current.rfind("/", 0) == 0) {
    throw CdrError("ros2msg schema name '" + root_type + "' is not pkg/msg/Type");
  }
  structs_[current];
  std::istringstream in(text);
  std::string raw;
  std::size_t line_no = 0;
  bool expect_msg_line = false;
  const auto fail = [&](const std::string& what) {
    throw CdrError("ros2msg " + current + " line " + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (expect_msg_line) {
      if (line.rfind("MSG:", 0) != 0) fail("expected 'MSG: pkg/Type' after the '=' line");
      const std::string dep = trim(line.substr(4));
      current = msg_type_name(dep, "");
      if (dep.find('/') == std::string::npos) fail("'" + dep + "' is not pkg/Type");
      if (structs_.count(current)) fail("second definition of " + current);
      structs_[current];
      line_no = 0;
      expect_msg_line = false;
      continue;
    }
    if (line.empty()) continue;
    if (line.find_first_not_of('=') == std::string::npos && line.size() >= 3) {
      expect_msg_line = true;
      continue;
    }
    const auto space = line.find_first_of(" \t");
    if (space == std::string::npos) fail("'" + line + "' is not 'type name'");
    const std::string type = line.substr(0, space);
    std::string rest = trim(line.substr(space));
    const auto name_end = rest.find_first_of(" \t=");
    const std::string name = rest.substr(0, name_end);
    if (name_end != std::string::npos && trim(rest.substr(name_end)).rfind('=', 0) == 0) {
      continue;  // a constant: not on the wire
    }
    pending.push_back({current, name, type, line_no});
  }
  if (expect_msg_line) fail("ends after a '=' line");
  for (const Pending& p : pending) {
    structs_[p.struct_name].members.push_back(
        {p.member, ros2msg_type(p.type, p.struct_name, p.member, p.line)});
  }
}

// A field's type: "base", "base[]", "base[N]" or "base[<=N]"; base a primitive, a bounded
// string or a message of this schema (bare names are of the field's own package).
CdrDecoder::TypeRef CdrDecoder::ros2msg_type(const std::string& type,
                                             const std::string& struct_name,
                                             const std::string& member, std::size_t line) const {
  static const std::map<std::string, std::string> kPrimitive = {
      {"bool", "boolean"},   {"byte", "octet"},   {"char", "uint8"},    {"float32", "float"},
      {"float64", "double"}, {"int8", "int8"},    {"uint8", "uint8"},   {"int16", "int16"},
      {"uint16", "uint16"},  {"int32", "int32"},  {"uint32", "uint32"}, {"int64", "int64"},
      {"uint64", "uint64"},  {"string", "string"}};
  const auto fail = [&](const std::string& what) {
    throw CdrError("ros2msg " + struct_name + " line " + std::to_string(line) + ": " + what);
  };
  TypeRef ref;
  std::string base = type;
  const auto bracket = base.find('[');
  if (bracket != std::string::npos) {
    const auto close = base.find(']', bracket);
    if (close == std::string::npos || close + 1 != base.size()) {
      fail("bad array type '" + type + "'");
    }
    const std::string bound = base.substr(bracket + 1, close - bracket - 1);
    base = base.substr(0, bracket);
    if (bound.empty() || bound.rfind("<=", 0) == 0) {
      ref.sequence = true;
    } else {
      if (bound.size() > 9 || bound.find_first_not_of("0123456789") != std::string::npos) {
        fail("bad array length '" + bound + "'");
      }
      ref.array = static_cast<std::size_t>(std::stoul(bound));
      if (ref.array == 0) fail("array length 0");
    }
  }
  if (base.rfind("string<=", 0) == 0) base = "string";  // bounded string: same on the wire
  if (const auto prim = kPrimitive.find(base); prim != kPrimitive.end()) {
    ref.name = prim->second;
  } else if (base == "wstring") {
    fail("wstring is not supported");
  } else {
    ref.name = msg_type_name(base, struct_name.substr(0, struct_name.find('/')));
    if (!structs_.count(ref.name)) {
      fail("type '" + base + "' of field '" + member + "' has no MSG: section");
    }
  }
  return ref;
}

std::string CdrDecoder::resolve(const std::string& name,
                                const std::vector<std::string>& scope) const {
  if (name.rfind("::", 0) == 0) {
    const std::string n = name.substr(2);
    return structs_.count(n) ? n : "";
  }
  // Innermost scope outwards, as IDL name lookup does.
  for (std::size_t depth = scope.size() + 1; depth-- > 0;) {
    const std::string candidate =
        join(std::vector<std::string>(scope.begin(), scope.begin() + depth), name);
    if (structs_.count(candidate)) return candidate;
  }
  return "";
}

std::vector<std::string> CdrDecoder::struct_names() const {
  std::vector<std::string> out;
  for (const auto& [n, s] : structs_) out.push_back(n);
  return out;
}

nlohmann::json CdrDecoder::decode_type(const TypeRef& t, Stream& s, bool element) const {
  if (!element && t.sequence) {
    const auto n = s.read<std::uint32_t>();
    if (n > s.size()) throw CdrError("sequence length " + std::to_string(n) + " exceeds payload");
    nlohmann::json arr = nlohmann::json::array();
    for (std::uint32_t k = 0; k < n; ++k) arr.push_back(decode_type(t, s, true));
    return arr;
  }
  if (!element && t.array > 0) {
    nlohmann::json arr = nlohmann::json::array();
    for (std::size_t k = 0; k < t.array; ++k) arr.push_back(decode_type(t, s, true));
    return arr;
  }
  const std::string& n = t.name;
  if (n == "boolean") {
    const auto v = s.read<std::uint8_t>();
    if (v > 1) throw CdrError("boolean byte " + std::to_string(v) + " is neither 0 nor 1");
    return v == 1;
  }
  if (n == "uint8" || n == "octet" || n == "char") return s.read<std::uint8_t>();
  if (n == "int8") return s.read<std::int8_t>();
  if (n == "int16") return s.read<std::int16_t>();
  if (n == "uint16") return s.read<std::uint16_t>();
  if (n == "int32") return s.read<std::int32_t>();
  if (n == "uint32") return s.read<std::uint32_t>();
  if (n == "int64") return s.read<std::int64_t>();
  if (n == "uint64") return s.read<std::uint64_t>();
  if (n == "float") return s.read<float>();
  if (n == "double") return s.read<double>();
  if (n == "string") {
    const auto len = s.read<std::uint32_t>();
    if (len == 0) throw CdrError("string length 0 (CDR strings carry their NUL)");
    const std::uint8_t* p = s.take(len);
    if (p[len - 1] != 0) throw CdrError("string not NUL-terminated");
    return std::string(reinterpret_cast<const char*>(p), len - 1);
  }
  return decode_struct(n, s);
}

nlohmann::json CdrDecoder::decode_struct(const std::string& name, Stream& s) const {
  const auto it = structs_.find(name);
  if (it == structs_.end()) throw CdrError("unknown struct '" + name + "'");
  s.enter_struct(name);
  nlohmann::json obj = nlohmann::json::object();
  for (const auto& m : it->second.members) obj[m.name] = decode_type(m.type, s, false);
  s.leave_struct();
  return obj;
}

nlohmann::json CdrDecoder::decode(const std::string& type_name, const std::uint8_t* data,
                                  std::size_t size) const {
  if (size < 4) throw CdrError("payload shorter than its encapsulation header");
  if (data[0] != 0x00 || data[1] != 0x01) {
    throw CdrError("encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
                   " is not CDR_LE (0,1)");
  }
  std::string n = type_name;
  if (n.rfind("::", 0) == 0) n = n.substr(2);
  if (n.find('/') != std::string::npos) n = msg_type_name(n, "");
  Stream s(data + 4, size - 4);
  nlohmann::json out = decode_struct(n, s);
  // XCDR1 writers may pad the payload to a multiple of 4; anything more is a type mismatch.
  const std::size_t rest = s.size() - s.pos();
  if (rest > 3) {
    throw CdrError(std::to_string(rest) + " bytes left after decoding " + type_name);
  }
  return out;
}

}  // namespace herding_recording
