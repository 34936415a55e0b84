// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/expression.hpp"

#include <cctype>
#include <charconv>
#include <numbers>

namespace duet::cfg {
namespace {

// factor := 'pi' | decimal
std::optional<double> factor(const std::string& s, std::size_t& i) {
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  if (s.compare(i, 2, "pi") == 0) {
    i += 2;
    return std::numbers::pi;
  }
  double v = 0.0;
  const char* begin = s.data() + i;
  const auto [ptr, ec] = std::from_chars(begin, s.data() + s.size(), v);
  if (ec != std::errc() || ptr == begin) return std::nullopt;
  i += static_cast<std::size_t>(ptr - begin);
  return v;
}

}  // namespace

std::optional<double> evaluate_number(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  double sign = 1.0;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) {
    if (s[i] == '-') sign = -1.0;
    ++i;
  }
  std::optional<double> v = factor(s, i);
  if (!v) return std::nullopt;
  double acc = *v;
  for (;;) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i == s.size()) break;
    const char op = s[i];
    if (op != '*' && op != '/') return std::nullopt;
    ++i;
    const std::optional<double> f = factor(s, i);
    if (!f) return std::nullopt;
    acc = op == '*' ? acc * *f : acc / *f;
  }
  return sign * acc;
}

}  // namespace duet::cfg
