// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/number.hpp"

#include <cmath>

#include "duet/error.hpp"

namespace duet::cfg {

double parse_number(const std::string& what, const std::string& text, double lo, double hi) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  DUET_THROW_UNLESS(ConfigError, !text.empty() && used == text.size() && std::isfinite(x), what, ": expected a finite number, got '",
                    text, "'");
  DUET_THROW_UNLESS(ConfigError, x >= lo && x <= hi, what, ": ", text, ", expected ", lo, "..", hi);
  return x;
}

int parse_integer(const std::string& what, const std::string& text, int lo, int hi) {
  const double x = parse_number(what, text, -HUGE_VAL, HUGE_VAL);
  DUET_THROW_UNLESS(ConfigError, x == std::floor(x) && x >= lo && x <= hi, what, ": ", text, ", expected an integer ", lo, "..", hi);
  return static_cast<int>(x);
}

}  // namespace duet::cfg
