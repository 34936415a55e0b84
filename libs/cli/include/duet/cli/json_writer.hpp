// SPDX-License-Identifier: Apache-2.0
#pragma once
// Minimal JSON output for the CLI: numbers with 17 significant digits (round-trip exact), matrices as
// nested row-major lists.
#include <Eigen/Core>
#include <string>

namespace duet::cli {

class JsonObject {
 public:
  void add(const std::string& key, double v);
  void add(const std::string& key, const std::string& raw_json);
  template <typename Derived>
  void add_vector(const std::string& key, const Eigen::MatrixBase<Derived>& v) {
    add(key, vector_json(v.derived().template cast<double>().eval()));
  }
  template <typename Derived>
  void add_matrix(const std::string& key, const Eigen::MatrixBase<Derived>& m) {
    add(key, matrix_json(m.derived().template cast<double>().eval()));
  }
  std::string str() const { return "{" + body_ + "}"; }

  static std::string number(double v);
  static std::string vector_json(const Eigen::VectorXd& v);
  static std::string matrix_json(const Eigen::MatrixXd& m);

 private:
  std::string body_;
};

}  // namespace duet::cli
