// SPDX-License-Identifier: Apache-2.0
#include "duet/cli/query_json.hpp"

#include <cctype>
#include <cstdlib>
#include <set>

#include "duet/error.hpp"

namespace duet::cli {
namespace {

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  [[noreturn]] void fail(const std::string& why) const { throw ConfigError("column " + std::to_string(at_ + 1) + ": " + why); }
  void ws() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\r' || s_[at_] == '\n')) ++at_;
  }
  bool peek(char c) {
    ws();
    return at_ < s_.size() && s_[at_] == c;
  }
  void expect(char c, const char* what) {
    if (!peek(c)) fail(std::string("expected ") + what + (at_ < s_.size() ? ", got '" + shown() + "'" : ", got the end of the line"));
    ++at_;
  }
  std::string shown() const {
    std::string c(1, s_[at_]);
    return std::isprint(static_cast<unsigned char>(s_[at_])) ? c : "\\x" + hex(static_cast<unsigned char>(s_[at_]));
  }
  static std::string hex(unsigned v) {
    const char* d = "0123456789abcdef";
    return {d[v >> 4], d[v & 15]};
  }
  std::string string() {
    expect('"', "a string");
    std::string out;
    while (at_ < s_.size() && s_[at_] != '"') {
      const char c = s_[at_];
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c == '\\') {
        if (++at_ >= s_.size()) fail("unfinished escape");
        const char e = s_[at_];
        const char* simple = "\"\\/bfnrt";
        if (e == 'u') {
          if (at_ + 4 >= s_.size()) fail("unfinished \\u escape");
          for (int i = 1; i <= 4; ++i)
            if (!std::isxdigit(static_cast<unsigned char>(s_[at_ + static_cast<std::size_t>(i)]))) fail("bad \\u escape");
          out += "\\u" + s_.substr(at_ + 1, 4);  // kept as written: keys are compared, never shown decoded
          at_ += 5;
          continue;
        }
        bool ok = false;
        for (const char* p = simple; *p; ++p) ok = ok || *p == e;
        if (!ok) fail(std::string("bad escape '\\") + e + "'");
        out += e;
        ++at_;
        continue;
      }
      out += c;
      ++at_;
    }
    if (at_ >= s_.size()) fail("unterminated string");
    ++at_;
    return out;
  }
  // A JSON number exactly as the grammar allows: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
  double number() {
    ws();
    const std::size_t start = at_;
    if (at_ < s_.size() && s_[at_] == '-') ++at_;
    const auto digits = [&] {
      const std::size_t d = at_;
      while (at_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[at_]))) ++at_;
      return at_ - d;
    };
    if (at_ < s_.size() && s_[at_] == '0') ++at_;
    else if (digits() == 0) {
      at_ = start;
      if (at_ < s_.size() && s_[at_] == '"') fail("a string where a number is expected (write 1, not \"1\")");
      if (at_ < s_.size() && s_[at_] == '[') fail("a nested list where a number is expected");
      fail(at_ < s_.size() ? "expected a number, got '" + shown() + "'" : "expected a number, got the end of the line");
    }
    if (at_ < s_.size() && s_[at_] == '.') {
      ++at_;
      if (digits() == 0) fail("expected digits after '.'");
    }
    if (at_ < s_.size() && (s_[at_] == 'e' || s_[at_] == 'E')) {
      ++at_;
      if (at_ < s_.size() && (s_[at_] == '+' || s_[at_] == '-')) ++at_;
      if (digits() == 0) fail("expected digits in the exponent");
    }
    return std::strtod(s_.substr(start, at_ - start).c_str(), nullptr);  // may be ±inf (1e999): the caller checks
  }
  bool end() {
    ws();
    return at_ >= s_.size();
  }

 private:
  const std::string& s_;
  std::size_t at_{0};
};

}  // namespace

std::vector<double> parse_query_q(const std::string& line) {
  Reader r(line);
  std::vector<double> q;
  std::set<std::string> keys;
  r.expect('{', "'{' (a JSON object {\"q\": [numbers]})");
  if (!r.peek('}')) {
    for (;;) {
      const std::string key = r.string();
      if (!keys.insert(key).second) r.fail("key '" + key + "' appears twice");
      if (key != "q") r.fail("unknown key '" + key + "' (expected q)");
      r.expect(':', "':'");
      r.expect('[', "'[' (q is a list of numbers)");
      if (!r.peek(']')) {
        for (;;) {
          q.push_back(r.number());
          if (r.peek(']')) break;
          r.expect(',', "',' or ']'");
          if (r.peek(']')) r.fail("trailing comma in q");
        }
      }
      r.expect(']', "']'");
      if (r.peek('}')) break;
      r.expect(',', "',' or '}'");
      if (r.peek('}')) r.fail("trailing comma in the object");
    }
  }
  r.expect('}', "'}'");
  if (!r.end()) r.fail("unexpected text after the object");
  if (keys.empty()) throw ConfigError("column 1: missing key 'q'");
  return q;
}

}  // namespace duet::cli
