// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <filesystem>
#include <string>

namespace duet::testing {

/// A directory of this test process's own for the files its tests write (recordings, logs, rendered deployments):
/// `<temp dir>/duet_<name>_<pid>`, created on first use. Removed when the process ends with every test passed; kept
/// when one failed, its path printed on standard error — a failure's recordings are what its reader needs. (A suite
/// run left 300 MB of recordings in /tmp per run before this.)
std::filesystem::path scratch_dir(const std::string& name);

}  // namespace duet::testing
