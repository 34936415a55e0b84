// SPDX-License-Identifier: Apache-2.0
#include "duet/cli/json_writer.hpp"

#include <cstdio>

namespace duet::cli {

std::string JsonObject::number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string JsonObject::vector_json(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? "," : "") + number(v[i]);
  return s + "]";
}

std::string JsonObject::matrix_json(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) s += (r ? "," : "") + vector_json(m.row(r).transpose());
  return s + "]";
}

void JsonObject::add(const std::string& key, double v) { add(key, number(v)); }

void JsonObject::add(const std::string& key, const std::string& raw) {
  if (!body_.empty()) body_ += ",";
  body_ += "\"" + key + "\":" + raw;
}

}  // namespace duet::cli
