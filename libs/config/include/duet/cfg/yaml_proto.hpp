// SPDX-License-Identifier: Apache-2.0
#pragma once
// YAML configuration validated against Protobuf schemas (docs/architecture.md; the way Envoy validates YAML).
// Unknown keys, wrong types, non-finite or out-of-range numbers, duplicate oneof members and unknown enum
// names are ConfigErrors of the form
//   robots/lwr4.yaml:7:10: dh.alpha[3]: expected a number, got 'pi/x'
#include <google/protobuf/message.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

namespace duet::cfg {

/// Fills `msg` from `node`. `origin` (a file name) and `path` (the field path so far) prefix messages.
/// Throws ConfigError.
void yaml_to_message(const YAML::Node& node, google::protobuf::Message& msg, const std::string& origin,
                     const std::string& path = "");

/// Parses YAML text (`origin` names it) into `msg`. Throws ConfigError, also for YAML syntax errors.
void parse_yaml(const std::string& text, google::protobuf::Message& msg, const std::string& origin);

/// The largest configuration file read (16 MiB): every file of config/ is a few kB; a bigger one is a mistake.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{16} << 20;

/// Reads and parses a YAML file into `msg`. Throws ConfigError (missing file, syntax, schema).
void load_yaml_file(const std::string& path, google::protobuf::Message& msg);

template <typename M>
M load_yaml_file(const std::string& path) {
  M m;
  load_yaml_file(path, m);
  return m;
}

}  // namespace duet::cfg

namespace duet::cfg {

/// Instance and robot names become parts of DDS topic names (duet/<robot>/<instance>/state): a letter, then
/// letters, digits or '_', at most 64 characters. Throws ConfigError "ORIGIN: FIELD: 'VALUE', expected ..." (the
/// value with control bytes escaped) unless `value` is one.
void check_name(const std::string& value, const std::string& origin, const std::string& field);

/// `s` with control bytes and non-ASCII bytes as \xNN, for echoing input in an error line.
std::string printable(const std::string& s);

}  // namespace duet::cfg
