// SPDX-License-Identifier: Apache-2.0
#pragma once
// A file named inside a configuration file: as written when absolute, otherwise relative to the folder of the
// file that names it (never to the working directory, so a deployment runs from anywhere). The one rule for
// every `robot:`, `task:`, `config:`, `keystore:`, `calibration:`, `file:` field.
#include <filesystem>
#include <string>

namespace duet::cfg {

/// `name` as written when absolute; otherwise joined to folder `dir` and lexically normalised ("a/./b/../c" → "a/c").
inline std::string path_in(const std::string& dir, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (std::filesystem::path(dir) / p).lexically_normal().string();
}

/// `name` relative to the folder of `file`, as path_in.
inline std::string path_beside(const std::string& file, const std::string& name) {
  return path_in(std::filesystem::path(file).parent_path().string(), name);
}

}  // namespace duet::cfg
