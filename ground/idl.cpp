#include "idl.hpp"

#include <cctype>
#include <cstring>
#include <stdexcept>

namespace alight::ground {

// ---- Tokens ------------------------------------------------------------------------------

namespace {

struct Token {
  enum Kind { kIdent, kNumber, kString, kPunct, kEnd } kind = kEnd;
  std::string text;
  int line = 0;
};

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  int line = 1;
  size_t i = 0;
  const size_t n = s.size();
  bool line_start = true;
  while (i < n) {
    char c = s[i];
    if (c == '\n') {
      ++line, ++i, line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '#' && line_start) {  // preprocessor line: #include, guards
      while (i < n && s[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < n && s[i + 1] == '/') {
      while (i < n && s[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && s[i + 1] == '*') {
      i += 2;
      while (i + 1 < n && !(s[i] == '*' && s[i + 1] == '/')) {
        if (s[i] == '\n') ++line;
        ++i;
      }
      i += 2;
      continue;
    }
    Token t;
    t.line = line;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' || (c == ':' && i + 1 < n && s[i + 1] == ':')) {
      size_t j = i;
      while (j < n && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_' ||
                       (s[j] == ':' && j + 1 < n && s[j + 1] == ':'))) {
        j += s[j] == ':' ? 2 : 1;
      }
      t.kind = Token::kIdent;
      t.text = s.substr(i, j - i);
      if (t.text.rfind("::", 0) == 0) t.text = t.text.substr(2);
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '-' && i + 1 < n && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
      size_t j = i + 1;
      while (j < n && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '.' ||
                       ((s[j] == '-' || s[j] == '+') && (s[j - 1] == 'e' || s[j - 1] == 'E'))))
        ++j;
      t.kind = Token::kNumber;
      t.text = s.substr(i, j - i);
      i = j;
    } else if (c == '"' || c == '\'') {
      size_t j = i + 1;
      while (j < n && s[j] != c) j += s[j] == '\\' ? 2 : 1;
      t.kind = Token::kString;
      t.text = s.substr(i + 1, j - i - 1);
      i = j + 1;
    } else {
      t.kind = Token::kPunct;
      t.text = std::string(1, c);
      ++i;
    }
    out.push_back(std::move(t));
  }
  Token end;
  end.line = line;
  out.push_back(end);
  return out;
}

struct ParseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// How deep modules, sequences, arrays and structs may nest, in the text and in
/// a decoded sample: far beyond any real message (a ROS 2 message nests a few
/// levels), and within the stack (a schema arrives from any peer on the
/// domain: 30000 nested modules overflowed it).
constexpr int kMaxNesting = 64;

}  // namespace

// ---- Parser -------------------------------------------------------------------------------

class IdlParser {
 public:
  IdlParser(IdlSchema& schema, std::vector<Token> tokens) : schema_(schema), t_(std::move(tokens)) {}

  void parse_all() {
    while (peek().kind != Token::kEnd) definition();
  }

 private:
  const Token& peek(size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  Token next() { return t_[pos_ < t_.size() - 1 ? pos_++ : pos_]; }
  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError("line " + std::to_string(peek().line) + ": " + what + " (at '" + peek().text + "')");
  }
  bool is(const char* text) const { return peek().kind != Token::kEnd && peek().kind != Token::kString && peek().text == text; }
  void expect(const char* text) {
    if (!is(text)) fail(std::string("expected '") + text + "'");
    next();
  }
  std::string ident() {
    if (peek().kind != Token::kIdent) fail("expected a name");
    return next().text;
  }

  void annotations() {
    while (is("@")) {
      next();
      ident();
      if (is("(")) skip_balanced("(", ")");
    }
  }
  void skip_balanced(const char* open, const char* close) {
    int depth = 0;
    do {
      if (is(open)) ++depth;
      else if (is(close)) --depth;
      if (peek().kind == Token::kEnd) fail("unbalanced");
      next();
    } while (depth > 0);
  }

  std::string scoped(const std::string& n) const {
    std::string s;
    for (const std::string& m : scope_) s += m + "::";
    return s + n;
  }

  void definition() {
    annotations();
    if (is(";")) {
      next();
      return;
    }
    if (is("module")) {
      next();
      if (scope_.size() == static_cast<size_t>(kMaxNesting)) fail("modules nested more than " + std::to_string(kMaxNesting) + " deep");
      scope_.push_back(ident());
      expect("{");
      while (!is("}")) {
        if (peek().kind == Token::kEnd) fail("module not closed");
        definition();
      }
      expect("}");
      expect(";");
      scope_.pop_back();
    } else if (is("struct")) {
      next();
      IdlStruct st;
      st.name = scoped(ident());
      if (is(";")) {  // forward declaration
        next();
        return;
      }
      if (is(":")) fail("struct inheritance is not supported");
      expect("{");
      // Every member takes at least a byte of a sample, so that a sample's size
      // bounds the values decoded from it (a billion empty structs took none).
      if (is("}")) fail("a struct needs at least one member");
      while (!is("}")) {
        annotations();
        IdlType type = type_spec();
        for (;;) {
          IdlMember m;
          m.name = ident();
          m.type = type;
          array_dims(m.type);
          annotations();
          st.members.push_back(std::move(m));
          if (is(",")) {
            next();
            continue;
          }
          break;
        }
        expect(";");
      }
      expect("}");
      expect(";");
      schema_.structs_[st.name] = std::move(st);
    } else if (is("enum")) {
      next();
      std::string name = scoped(ident());
      std::vector<std::string> values;
      expect("{");
      while (!is("}")) {
        annotations();
        values.push_back(ident());
        if (is(",")) next();
      }
      expect("}");
      expect(";");
      schema_.enums_[name] = std::move(values);
    } else if (is("typedef")) {
      next();
      IdlType type = type_spec();
      std::string name = scoped(ident());
      array_dims(type);
      expect(";");
      schema_.typedefs_[name] = std::move(type);
    } else if (is("const")) {
      constant();
    } else {
      fail("expected module, struct, enum, typedef or const");
    }
  }

  /// `const TYPE NAME = VALUE;`, kept for the module it is in. A constant of a type
  /// this reader does not know is passed over, as the decoder needs no constant.
  void constant() {
    next();
    const size_t start = pos_;
    IdlConstant c;
    try {
      c.type = type_spec();
      c.name = ident();
      expect("=");
    } catch (const ParseError&) {
      pos_ = start;
      c.name.clear();
    }
    // The value as written (a literal, or an expression of literals).
    while (!is(";")) {
      if (peek().kind == Token::kEnd) fail("constant not closed");
      c.value += next().text;
    }
    next();
    if (c.name.empty()) return;
    std::string module;
    for (const std::string& m : scope_) module += (module.empty() ? "" : "::") + m;
    schema_.constants_[module].push_back(std::move(c));
  }

  size_t bound() {
    if (peek().kind != Token::kNumber) fail("expected a bound");
    return std::stoul(next().text);
  }

  void array_dims(IdlType& type) {
    while (is("[")) {
      next();
      if (peek().kind != Token::kNumber) fail("expected an array size");
      const size_t n = std::stoul(peek().text);
      if (n == 0) fail("an array size must be positive");
      if (type.dims.size() == static_cast<size_t>(kMaxNesting)) fail("more than " + std::to_string(kMaxNesting) + " array dimensions");
      type.dims.push_back(n);
      next();
      expect("]");
    }
  }

  IdlType type_spec(int depth = 0) {
    IdlType t;
    if (is("sequence")) {
      next();
      expect("<");
      if (depth == kMaxNesting) fail("sequences nested more than " + std::to_string(kMaxNesting) + " deep");
      t.kind = Prim::kSequence;
      t.element = std::make_shared<IdlType>(type_spec(depth + 1));
      if (is(",")) {
        next();
        t.bound = bound();
      }
      expect(">");
      return t;
    }
    if (is("string") || is("wstring")) {
      next();
      t.kind = Prim::kString;
      if (is("<")) {
        next();
        t.bound = bound();
        expect(">");
      }
      return t;
    }
    std::string w = ident();
    auto prim = [&](Prim p) {
      t.kind = p;
      return t;
    };
    if (w == "unsigned") {
      std::string v = ident();
      if (v == "short") return prim(Prim::kUint16);
      if (v == "long") {
        if (is("long")) {
          next();
          return prim(Prim::kUint64);
        }
        return prim(Prim::kUint32);
      }
      fail("unknown unsigned type");
    }
    if (w == "long") {
      if (is("long")) {
        next();
        return prim(Prim::kInt64);
      }
      if (is("double")) fail("long double is not supported");
      return prim(Prim::kInt32);
    }
    static const std::map<std::string, Prim> kPrims = {
        {"boolean", Prim::kBool}, {"char", Prim::kChar},     {"wchar", Prim::kChar},    {"octet", Prim::kOctet},
        {"byte", Prim::kOctet},   {"int8", Prim::kInt8},     {"uint8", Prim::kUint8},   {"short", Prim::kInt16},
        {"int16", Prim::kInt16},  {"uint16", Prim::kUint16}, {"int32", Prim::kInt32},   {"uint32", Prim::kUint32},
        {"int64", Prim::kInt64},  {"uint64", Prim::kUint64}, {"float", Prim::kFloat},   {"double", Prim::kDouble},
        {"float32", Prim::kFloat}, {"float64", Prim::kDouble}};
    if (auto it = kPrims.find(w); it != kPrims.end()) return prim(it->second);
    // A name: resolve in the enclosing scopes, innermost first.
    for (size_t k = scope_.size() + 1; k-- > 0;) {
      std::string candidate;
      for (size_t i = 0; i < k; ++i) candidate += scope_[i] + "::";
      candidate += w;
      if (schema_.structs_.count(candidate)) {
        t.kind = Prim::kStruct;
        t.name = candidate;
        return t;
      }
      if (schema_.enums_.count(candidate)) {
        t.kind = Prim::kEnum;
        t.name = candidate;
        return t;
      }
      if (auto it = schema_.typedefs_.find(candidate); it != schema_.typedefs_.end()) return it->second;
    }
    fail("unknown type '" + w + "'");
  }

  IdlSchema& schema_;
  std::vector<Token> t_;
  size_t pos_ = 0;
  std::vector<std::string> scope_;
};

std::optional<std::string> IdlSchema::parse(const std::string& text) {
  try {
    IdlParser(*this, tokenize(text)).parse_all();
  } catch (const ParseError& e) {
    return std::string(e.what());
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

const std::vector<IdlConstant>& IdlSchema::constants(const std::string& module) const {
  static const std::vector<IdlConstant> kNone;
  auto it = constants_.find(module);
  return it == constants_.end() ? kNone : it->second;
}

const IdlStruct* IdlSchema::find(const std::string& name) const {
  auto it = structs_.find(name);
  return it == structs_.end() ? nullptr : &it->second;
}

// ---- CDR ------------------------------------------------------------------------------------

class CdrDecoder {
 public:
  CdrDecoder(const IdlSchema& s, const unsigned char* data, size_t size, size_t max_bytes)
      : schema_(s), max_bytes_(max_bytes) {
    if (size < 4) throw std::runtime_error("sample shorter than its encapsulation header");
    if (data[0] != 0 || data[1] > 1)
      throw std::runtime_error("encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
                               " is not plain CDR");
    little_ = data[1] == 1;
    p_ = data + 4;
    n_ = size - 4;
  }

  nlohmann::ordered_json structure(const std::string& name, int depth = 0) {
    const IdlStruct* st = schema_.find(name);
    if (!st) throw std::runtime_error("unknown struct '" + name + "'");
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const IdlMember& m : st->members) j[m.name] = value(m.type, 0, depth);
    return j;
  }

  template <class T>
  T read() {
    align(sizeof(T));
    if (pos_ + sizeof(T) > n_) throw std::runtime_error("sample ends early");
    T v;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (!little_) {
      unsigned char b[sizeof(T)];
      std::memcpy(b, &v, sizeof(T));
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
      std::memcpy(&v, b, sizeof(T));
    }
    return v;
  }

 private:
  void align(size_t a) { pos_ = (pos_ + a - 1) / a * a; }

  // `depth`: the structs, arrays and sequences around this value (typedefs of
  // typedefs nest them beyond what the text does).
  nlohmann::ordered_json value(const IdlType& t, size_t dim, int depth) {
    if (depth > kMaxNesting) throw std::runtime_error("types nested too deeply");
    if (dim < t.dims.size()) {
      const size_t count = t.dims[dim];
      if (dim + 1 == t.dims.size() && (t.kind == Prim::kOctet || t.kind == Prim::kUint8) && count > max_bytes_) {
        if (pos_ + count > n_) throw std::runtime_error("sample ends early");
        pos_ += count;
        return "<" + std::to_string(count) + " bytes>";
      }
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (size_t i = 0; i < count; ++i) a.push_back(value(t, dim + 1, depth + 1));
      return a;
    }
    switch (t.kind) {
      case Prim::kBool: return read<uint8_t>() != 0;
      case Prim::kChar: return std::string(1, static_cast<char>(read<uint8_t>()));
      case Prim::kOctet:
      case Prim::kUint8: return read<uint8_t>();
      case Prim::kInt8: return read<int8_t>();
      case Prim::kInt16: return read<int16_t>();
      case Prim::kUint16: return read<uint16_t>();
      case Prim::kInt32: return read<int32_t>();
      case Prim::kUint32: return read<uint32_t>();
      case Prim::kInt64: return read<int64_t>();
      case Prim::kUint64: return read<uint64_t>();
      case Prim::kFloat: return read<float>();
      case Prim::kDouble: return read<double>();
      case Prim::kString: {
        uint32_t len = read<uint32_t>();
        if (pos_ + len > n_) throw std::runtime_error("string runs past the sample");
        std::string s(reinterpret_cast<const char*>(p_ + pos_), len ? len - 1 : 0);
        pos_ += len;
        return s;
      }
      case Prim::kEnum: {
        uint32_t v = read<uint32_t>();
        auto it = schema_.enums_.find(t.name);
        if (it != schema_.enums_.end() && v < it->second.size()) return it->second[v];
        return v;
      }
      case Prim::kStruct: return structure(t.name, depth + 1);
      case Prim::kSequence: {
        uint32_t count = read<uint32_t>();
        if (count > n_) throw std::runtime_error("sequence longer than the sample");
        const IdlType& e = *t.element;
        if (e.dims.empty() && (e.kind == Prim::kOctet || e.kind == Prim::kUint8) && count > max_bytes_) {
          if (pos_ + count > n_) throw std::runtime_error("sample ends early");
          pos_ += count;
          return "<" + std::to_string(count) + " bytes>";
        }
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (uint32_t i = 0; i < count; ++i) a.push_back(value(e, 0, depth + 1));
        return a;
      }
    }
    return nullptr;
  }

  const IdlSchema& schema_;
  size_t max_bytes_;
  const unsigned char* p_ = nullptr;
  size_t n_ = 0, pos_ = 0;
  bool little_ = true;
};

nlohmann::ordered_json IdlSchema::decode(const std::string& root, const unsigned char* data, size_t size,
                                         size_t max_bytes) const {
  return CdrDecoder(*this, data, size, max_bytes).structure(root);
}

std::optional<int64_t> IdlSchema::stamp_ns(const std::string& root, const unsigned char* data, size_t size) const {
  const IdlStruct* st = find(root);
  if (!st || st->members.empty()) return std::nullopt;
  const IdlType& first = st->members.front().type;
  if (first.kind != Prim::kStruct || !first.dims.empty()) return std::nullopt;
  if (first.name != "std_msgs::msg::Header" && first.name != "builtin_interfaces::msg::Time") return std::nullopt;
  try {
    CdrDecoder d(*this, data, size, 0);
    int32_t sec = d.read<int32_t>();
    uint32_t nsec = d.read<uint32_t>();
    return static_cast<int64_t>(sec) * 1'000'000'000 + nsec;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace alight::ground
