// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/yaml_proto.hpp"

#include <google/protobuf/descriptor.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "duet/cfg/expression.hpp"
#include "duet/error.hpp"

namespace duet::cfg {
namespace {

namespace pb = google::protobuf;

std::string where(const std::string& origin, const YAML::Node& node, const std::string& path) {
  std::ostringstream s;
  s << origin;
  const YAML::Mark m = node.Mark();
  if (m.line >= 0) s << ':' << (m.line + 1) << ':' << (m.column + 1);
  s << ": " << (path.empty() ? "(top level)" : path);
  return s.str();
}

[[noreturn]] void fail(const std::string& origin, const YAML::Node& node, const std::string& path,
                       const std::string& what) {
  throw ConfigError(where(origin, node, path) + ": " + what);
}

std::string shown(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

std::string type_name(const pb::FieldDescriptor* f) {
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
    case pb::FieldDescriptor::CPPTYPE_FLOAT: return "a finite number";
    case pb::FieldDescriptor::CPPTYPE_INT32:
    case pb::FieldDescriptor::CPPTYPE_INT64: return "an integer";
    case pb::FieldDescriptor::CPPTYPE_UINT32:
    case pb::FieldDescriptor::CPPTYPE_UINT64: return "a non-negative integer";
    case pb::FieldDescriptor::CPPTYPE_BOOL: return "true or false";
    case pb::FieldDescriptor::CPPTYPE_STRING: return "a string";
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      std::string names;
      const pb::EnumDescriptor* e = f->enum_type();
      for (int i = 0; i < e->value_count(); ++i) {
        if (e->value(i)->number() == 0) continue;
        std::string n = e->value(i)->name();
        for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        names += (names.empty() ? "" : "|") + n;
      }
      return "one of " + names;
    }
    case pb::FieldDescriptor::CPPTYPE_MESSAGE: return "a mapping";
  }
  return "?";
}

template <typename Int>
Int parse_int(const std::string& origin, const YAML::Node& node, const std::string& path,
              const pb::FieldDescriptor* f) {
  const std::string& s = node.Scalar();
  errno = 0;
  char* end = nullptr;
  if constexpr (std::is_signed_v<Int>) {
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno != 0 || v < std::numeric_limits<Int>::min() ||
        v > std::numeric_limits<Int>::max())
      fail(origin, node, path, "expected " + type_name(f) + " in range, got " + shown(node));
    return static_cast<Int>(v);
  } else {
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (s.empty() || s[0] == '-' || *end != '\0' || errno != 0 || v > std::numeric_limits<Int>::max())
      fail(origin, node, path, "expected " + type_name(f) + " in range, got " + shown(node));
    return static_cast<Int>(v);
  }
}

double parse_double(const std::string& origin, const YAML::Node& node, const std::string& path) {
  std::string lower = node.Scalar();
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
    fail(origin, node, path, "expected a finite number, got " + shown(node));
  const std::optional<double> v = evaluate_number(node.Scalar());
  if (!v) fail(origin, node, path, "expected a number (or an expression like -pi/2), got " + shown(node));
  if (!std::isfinite(*v)) fail(origin, node, path, "expected a finite number, got " + shown(node));
  return *v;
}

void set_scalar(const YAML::Node& node, pb::Message& msg, const pb::FieldDescriptor* f, const std::string& origin,
                const std::string& path) {
  const pb::Reflection* r = msg.GetReflection();
  const bool rep = f->is_repeated();
  if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
    pb::Message* sub = rep ? r->AddMessage(&msg, f) : r->MutableMessage(&msg, f);
    yaml_to_message(node, *sub, origin, path);
    return;
  }
  if (!node.IsScalar()) fail(origin, node, path, "expected " + type_name(f) + ", got " + shown(node));
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: {
      const double v = parse_double(origin, node, path);
      rep ? r->AddDouble(&msg, f, v) : r->SetDouble(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_FLOAT: {
      const float v = static_cast<float>(parse_double(origin, node, path));
      rep ? r->AddFloat(&msg, f, v) : r->SetFloat(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_INT32: {
      const auto v = parse_int<std::int32_t>(origin, node, path, f);
      rep ? r->AddInt32(&msg, f, v) : r->SetInt32(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_INT64: {
      const auto v = parse_int<std::int64_t>(origin, node, path, f);
      rep ? r->AddInt64(&msg, f, v) : r->SetInt64(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_UINT32: {
      const auto v = parse_int<std::uint32_t>(origin, node, path, f);
      rep ? r->AddUInt32(&msg, f, v) : r->SetUInt32(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_UINT64: {
      const auto v = parse_int<std::uint64_t>(origin, node, path, f);
      rep ? r->AddUInt64(&msg, f, v) : r->SetUInt64(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_BOOL: {
      const std::string& s = node.Scalar();
      bool v = false;
      if (s == "true" || s == "True" || s == "yes") v = true;
      else if (s == "false" || s == "False" || s == "no") v = false;
      else fail(origin, node, path, "expected true or false, got " + shown(node));
      rep ? r->AddBool(&msg, f, v) : r->SetBool(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_STRING: {
      const std::string& v = node.Scalar();
      rep ? r->AddString(&msg, f, v) : r->SetString(&msg, f, v);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      const pb::EnumDescriptor* e = f->enum_type();
      const pb::EnumValueDescriptor* found = nullptr;
      std::string want = node.Scalar();
      for (char& c : want) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      for (int i = 0; i < e->value_count(); ++i)
        if (e->value(i)->number() != 0 && e->value(i)->name() == want) found = e->value(i);
      if (!found) fail(origin, node, path, "expected " + type_name(f) + ", got " + shown(node));
      rep ? r->AddEnum(&msg, f, found) : r->SetEnum(&msg, f, found);
      break;
    }
    case pb::FieldDescriptor::CPPTYPE_MESSAGE: break;  // handled above
  }
}

}  // namespace

void yaml_to_message(const YAML::Node& node, pb::Message& msg, const std::string& origin, const std::string& path) {
  if (node.IsNull()) return;  // an empty mapping
  if (!node.IsMap()) fail(origin, node, path, "expected a mapping, got " + shown(node));
  const pb::Descriptor* d = msg.GetDescriptor();
  // A repeated key would silently win (or concatenate lists): yaml-cpp keeps every pair, so each is seen here.
  std::map<std::string, int> seen;  // key → its first line
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) fail(origin, it->first, path, "a key must be a plain name, got " + shown(it->first));
    const std::string key = it->first.as<std::string>();
    const std::string sub = path.empty() ? key : path + "." + key;
    if (const auto [first, fresh] = seen.emplace(key, it->first.Mark().line + 1); !fresh)
      fail(origin, it->first, sub, "key '" + key + "' appears twice (first at line " + std::to_string(first->second) + ")");
    const pb::FieldDescriptor* f = d->FindFieldByName(key);
    if (f == nullptr) {
      std::string keys;
      for (int i = 0; i < d->field_count(); ++i) keys += (i ? ", " : "") + d->field(i)->name();
      fail(origin, it->first, sub, "unknown key '" + key + "' (expected one of: " + keys + ")");
    }
    if (const pb::OneofDescriptor* o = f->containing_oneof()) {
      const pb::FieldDescriptor* set = msg.GetReflection()->GetOneofFieldDescriptor(msg, o);
      if (set != nullptr && set != f)
        fail(origin, it->first, sub, "'" + key + "' and '" + set->name() + "' are alternatives (" + o->name() +
                                         "); give only one");
    }
    // A copy: yaml-cpp's iterator hands out a temporary pair, so a reference to it->second dangles (found by the
    // config_yaml fuzzer: stack-use-after-scope on the first robot file it read).
    const YAML::Node value = it->second;
    if (f->is_repeated()) {
      if (!value.IsSequence()) fail(origin, value, sub, "expected a list of " + type_name(f) + ", got " + shown(value));
      for (std::size_t i = 0; i < value.size(); ++i)
        set_scalar(value[i], msg, f, origin, sub + "[" + std::to_string(i) + "]");
    } else {
      set_scalar(value, msg, f, origin, sub);
    }
  }
}

void parse_yaml(const std::string& text, pb::Message& msg, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(detail::concat(origin, ":", e.mark.line + 1, ":", e.mark.column + 1, ": invalid YAML: ", e.msg));
  }
  yaml_to_message(root, msg, origin);
}

void load_yaml_file(const std::string& path, pb::Message& msg) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw ConfigError(path + ": is a directory, expected a YAML file");
  // A device (/dev/zero), a FIFO or a socket would be read forever or block: regular files only.
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw ConfigError(path + ": is not a regular file (a device, FIFO or socket), expected a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) throw ConfigError(path + ": cannot open file");
  // Read at most one byte more than the limit: a file that grows while it is read is refused as well.
  std::string text;
  char chunk[65536];
  while (text.size() <= kMaxConfigFileBytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigFileBytes)
    throw ConfigError(path + ": more than " + std::to_string(kMaxConfigFileBytes >> 20) + " MiB, expected a configuration file");
  parse_yaml(text, msg, path);
}

}  // namespace duet::cfg

namespace duet::cfg {

std::string printable(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      const char* d = "0123456789abcdef";
      out += "\\x";
      out += d[u >> 4];
      out += d[u & 15];
    }
  }
  return out;
}

void check_name(const std::string& value, const std::string& origin, const std::string& field) {
  bool ok = !value.empty() && value.size() <= 64 && std::isalpha(static_cast<unsigned char>(value[0]));
  for (const char c : value) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok)
    throw ConfigError(origin + ": " + field + ": '" + printable(value) +
                      "', expected a name for topics: a letter, then letters, digits or '_' (at most 64)");
}

}  // namespace duet::cfg
