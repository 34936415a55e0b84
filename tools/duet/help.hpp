// SPDX-License-Identifier: Apache-2.0
#pragma once
// What `duet --help` and `duet help VERB` print: every verb once, grouped by what a user is doing (model, run,
// observe, record, secure, measure), each with its options and an example.
#include <ostream>
#include <string>
#include <vector>

namespace duet::tool {

/// The grouped overview (`duet --help`): one line per verb, under its group.
void print_overview(std::ostream& out);
/// `duet help VERB [SUB]`: the verb's synopsis, what it does and an example; false (nothing printed) when unknown.
bool print_verb_help(const std::vector<std::string>& words, std::ostream& out);

}  // namespace duet::tool
