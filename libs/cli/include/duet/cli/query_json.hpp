// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one JSON shape `duet kinematics` reads per stdin line, {"q": [numbers]}, parsed strictly (RFC 8259):
// issue #11, class 8. Protobuf's JSON parser, used before, flattened nested arrays ([[1,5],2] read as 1,5,2),
// accepted "1" as a number, a trailing comma and a repeated key. Here each of those is an error naming the column
// and the key.
#include <string>
#include <vector>

namespace duet::cli {

/// Parses `line`; throws ConfigError "column C: why" (the caller adds the line number).
std::vector<double> parse_query_q(const std::string& line);

}  // namespace duet::cli
