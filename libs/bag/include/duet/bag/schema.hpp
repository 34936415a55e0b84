// SPDX-License-Identifier: Apache-2.0
#pragma once
// The schema of a recorded channel: encoding `omgidl`, name `duet::msg::<Type>`, data = the whole Duet IDL file
// (one self-contained text; Foxglove's parser resolves the named type in it). Messages are `cdr`.
#include <string>

namespace duet::bag {

/// idl/duet/msg/duet_msgs.idl as built into this binary.
const char* duet_idl_text();

inline constexpr const char* kSchemaEncoding = "omgidl";
inline constexpr const char* kMessageEncoding = "cdr";

}  // namespace duet::bag
