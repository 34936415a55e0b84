// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <optional>
#include <string>

namespace duet::cfg {

/// Evaluates the numbers people write in robot tables: a decimal number, `pi`, or a product/quotient of
/// them with an optional sign (`-pi/2`, `3*pi/4`, `0.5*pi`, `1e-3`). Returns nullopt for anything else
/// (no general expression language: the point is to read D-H tables, not to compute in YAML).
std::optional<double> evaluate_number(const std::string& text);

}  // namespace duet::cfg
