#include "dds/id_filter.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

namespace gaitcast::dds {

namespace {

// idl/gaitcast.idl: the types whose readers filter, and their first member. A test serializes
// one sample of each (tests/integration/test_id_filter.cpp), so reordering the IDL fails it.
constexpr std::array<std::pair<std::string_view, std::string_view>, 6> kIdFields{{
    {"gaitcast::msg::JointState", "subject_id"},
    {"gaitcast::msg::SensedGaitEvent", "subject_id"},
    {"gaitcast::msg::GaitState", "subject_id"},
    {"gaitcast::msg::GaitEvents", "subject_id"},
    {"gaitcast::msg::HorizonRequest", "client_id"},
    {"gaitcast::msg::HorizonReply", "client_id"},
}};

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

struct Token {
  enum Kind { kIdent, kEquals, kString, kParam, kEnd } kind;
  std::string text;  // identifier, string contents, or parameter index digits
};

class Lexer {
 public:
  explicit Lexer(std::string_view s) : s_(s) {}

  bool next(Token& t, std::string& error) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (pos_ == s_.size()) {
      t = {Token::kEnd, {}};
      return true;
    }
    const char c = s_[pos_];
    if (c == '=') {
      ++pos_;
      t = {Token::kEquals, "="};
      return true;
    }
    if (c == '\'') {
      const std::size_t close = s_.find('\'', pos_ + 1);
      if (close == std::string_view::npos) return fail(error, "unterminated string literal");
      t = {Token::kString, std::string(s_.substr(pos_ + 1, close - pos_ - 1))};
      pos_ = close + 1;
      return true;
    }
    if (c == '%') {
      std::size_t end = pos_ + 1;
      while (end < s_.size() && std::isdigit(static_cast<unsigned char>(s_[end]))) ++end;
      if (end == pos_ + 1 || end - pos_ > 3) return fail(error, "'%' must be followed by a parameter index 0-99");
      t = {Token::kParam, std::string(s_.substr(pos_ + 1, end - pos_ - 1))};
      pos_ = end;
      return true;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t end = pos_;
      while (end < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[end])) || s_[end] == '_')) ++end;
      t = {Token::kIdent, std::string(s_.substr(pos_, end - pos_))};
      pos_ = end;
      return true;
    }
    return fail(error, std::string("unexpected character '") + c + "'");
  }

 private:
  bool fail(std::string& error, std::string message) {
    error = std::move(message) + " at offset " + std::to_string(pos_);
    return false;
  }
  std::string_view s_;
  std::size_t pos_ = 0;
};

// A %n parameter as DDSSQL takes string parameters: a quoted literal.
bool parameter_value(const std::string& index, const std::vector<std::string>& parameters, std::string& value,
                     std::string& error) {
  const std::size_t i = static_cast<std::size_t>(std::stoi(index));
  if (i >= parameters.size()) {
    error = "parameter %" + index + " not given (" + std::to_string(parameters.size()) + " parameters)";
    return false;
  }
  const std::string& p = parameters[i];
  if (p.size() < 2 || p.front() != '\'' || p.back() != '\'' || p.find('\'', 1) != p.size() - 1) {
    error = "parameter %" + index + " must be a single-quoted string, e.g. 'c1'";
    return false;
  }
  value = p.substr(1, p.size() - 2);
  return true;
}

}  // namespace

std::optional<std::string> id_field_of(std::string_view type_name) {
  for (const auto& [type, field] : kIdFields) {
    if (type == type_name) return std::string(field);
  }
  return std::nullopt;
}

bool like_match(std::string_view pattern, std::string_view text) {
  // Iterative wildcard match with backtracking to the last '%': O(|pattern| * |text|) worst case.
  std::size_t p = 0, t = 0, star = std::string_view::npos, resume = 0;
  while (t < text.size()) {
    if (p < pattern.size() && (pattern[p] == '_' || pattern[p] == text[t])) {
      ++p;
      ++t;
    } else if (p < pattern.size() && pattern[p] == '%') {
      star = p++;
      resume = t;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      t = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '%') ++p;
  return p == pattern.size();
}

std::optional<std::string_view> leading_string(const std::uint8_t* data, std::size_t length) {
  // RTPS encapsulation identifiers: 0x0000 CDR_BE, 0x0001 CDR_LE, 0x0006 PLAIN_CDR2_BE,
  // 0x0007 PLAIN_CDR2_LE. For a @final struct the first member follows at once in all four.
  if (data == nullptr || length < 8 || data[0] != 0) return std::nullopt;
  bool little = false;
  switch (data[1]) {
    case 0x00: case 0x06: little = false; break;
    case 0x01: case 0x07: little = true; break;
    default: return std::nullopt;
  }
  const std::uint8_t* n = data + 4;
  const std::uint32_t size = little ? (std::uint32_t{n[0]} | std::uint32_t{n[1]} << 8 | std::uint32_t{n[2]} << 16 |
                                       std::uint32_t{n[3]} << 24)
                                    : (std::uint32_t{n[3]} | std::uint32_t{n[2]} << 8 | std::uint32_t{n[1]} << 16 |
                                       std::uint32_t{n[0]} << 24);
  if (size > length - 8) return std::nullopt;
  std::string_view s(reinterpret_cast<const char*>(data + 8), size);
  if (!s.empty() && s.back() == '\0') s.remove_suffix(1);  // CDR counts the terminating NUL
  return s;
}

bool IdFilterSpec::matches(std::string_view id) const {
  for (const auto& e : equals) {
    if (e == id) return true;
  }
  for (const auto& p : patterns) {
    if (like_match(p, id)) return true;
  }
  return false;
}

std::optional<IdFilterSpec> parse_id_filter(std::string_view expression, const std::vector<std::string>& parameters,
                                            std::string& error) {
  Lexer lex(expression);
  IdFilterSpec spec;
  Token t;
  auto next = [&] { return lex.next(t, error); };
  if (!next()) return std::nullopt;
  for (;;) {
    if (t.kind != Token::kIdent) {
      error = "expected a field name";
      return std::nullopt;
    }
    if (spec.field.empty()) {
      spec.field = t.text;
    } else if (t.text != spec.field) {
      error = "every term must test the same field ('" + spec.field + "', not '" + t.text + "')";
      return std::nullopt;
    }
    if (!next()) return std::nullopt;
    bool like = false;
    if (t.kind == Token::kIdent && iequals(t.text, "LIKE")) {
      like = true;
    } else if (t.kind != Token::kEquals) {
      error = "expected '=' or LIKE after '" + spec.field + "'";
      return std::nullopt;
    }
    if (!next()) return std::nullopt;
    std::string value;
    if (t.kind == Token::kString) {
      value = t.text;
    } else if (t.kind == Token::kParam) {
      if (!parameter_value(t.text, parameters, value, error)) return std::nullopt;
    } else {
      error = "expected a 'string' or a %n parameter";
      return std::nullopt;
    }
    (like ? spec.patterns : spec.equals).push_back(std::move(value));
    if (!next()) return std::nullopt;
    if (t.kind == Token::kEnd) break;
    if (t.kind != Token::kIdent || !iequals(t.text, "OR")) {
      error = "expected OR or the end of the expression";
      return std::nullopt;
    }
    if (!next()) return std::nullopt;
  }
  return spec;
}

}  // namespace gaitcast::dds
