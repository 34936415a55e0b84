// SPDX-License-Identifier: Apache-2.0
#pragma once
// Numbers typed by a user outside a file (command-line flags): all of the word, finite, within [lo, hi] — "nan"
// would otherwise fail every later comparison, and "1e300" overflow the int it goes into.
#include <string>

namespace duet::cfg {

/// Throws ConfigError "<what>: expected a finite number, got '<text>'" or "<what>: <text>, expected <lo>..<hi>".
double parse_number(const std::string& what, const std::string& text, double lo, double hi);
/// A whole number in [lo, hi] ("<what>: <text>, expected an integer <lo>..<hi>").
int parse_integer(const std::string& what, const std::string& text, int lo, int hi);

}  // namespace duet::cfg
