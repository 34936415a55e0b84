// SPDX-License-Identifier: Apache-2.0
#include <cerrno>
#include <cstring>
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>

#include "duet/cli/commands.hpp"
#include "duet/cli/json_writer.hpp"
#include "duet/cli/query_json.hpp"
#include "duet/config/kinematics_query.pb.h"
#include "duet/error.hpp"
#include "duet/kin/cdts.hpp"
#include "duet/kin/mobile_base.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/kin/task_jacobians.hpp"

namespace duet::cli {
namespace {

struct Options {
  std::vector<std::string> robots;
  std::string base;
  double wheel_radius{std::nan("")};
  double track_width{std::nan("")};
};

double parse_positive(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  DUET_THROW_UNLESS(ConfigError, !v.empty() && *end == '\0' && std::isfinite(d) && d > 0, flag, ": expected a positive number (m), got '",
                    v, "'");
  return d;
}

Options parse(const std::vector<std::string>& args) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> const std::string& {
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value");
      return args[++i];
    };
    if (a == "--robot") o.robots.push_back(value());
    else if (a == "--base") o.base = value();
    else if (a == "--wheel-radius") o.wheel_radius = parse_positive(a, value());
    else if (a == "--track-width") o.track_width = parse_positive(a, value());
    else throw ConfigError("unknown argument '" + a + "' (expected --robot, --base, --wheel-radius, --track-width)");
  }
  DUET_THROW_UNLESS(ConfigError, o.base.empty() != o.robots.empty(),
                    "give either one or two --robot FILE or one --base holonomic|differential");
  DUET_THROW_UNLESS(ConfigError, o.robots.size() <= 2, "at most two --robot files (two arms), got ", o.robots.size());
  if (!o.base.empty()) {
    DUET_THROW_UNLESS(ConfigError, o.base == "holonomic" || o.base == "differential", "--base: expected holonomic or differential, got '",
                      o.base, "'");
    DUET_THROW_UNLESS(ConfigError, o.base == "holonomic" || (!std::isnan(o.wheel_radius) && !std::isnan(o.track_width)),
                      "--base differential needs --wheel-radius R and --track-width L (m)");
  }
  return o;
}

// The q vector of one input line, validated: parse errors, unknown fields, non-finite values, wrong size.
Eigen::VectorXd read_q(const std::string& line, std::size_t line_no, int expected) {
  std::vector<double> v;
  try {
    v = parse_query_q(line);
  } catch (const ConfigError& e) {
    throw ConfigError("stdin line " + std::to_string(line_no) + ": expected {\"q\": [numbers]}: " + e.what());
  }
  DUET_THROW_UNLESS(ConfigError, v.size() == static_cast<std::size_t>(expected), "stdin line ", line_no, ": q has ", v.size(),
                    " entries, expected ", expected);
  Eigen::VectorXd q(expected);
  for (int i = 0; i < expected; ++i) {
    const double x = v[static_cast<std::size_t>(i)];
    DUET_THROW_UNLESS(ConfigError, std::isfinite(x), "stdin line ", line_no, ": q[", i, "] is ", x, ", expected a finite number");
    q[i] = x;
  }
  return q;
}

void add_arm(JsonObject& o, const dq::DualQuaternion& x, const Jacobian8& J) {
  o.add_vector("fkm", x.vec8());
  o.add_matrix("pose_jacobian", J);
  o.add_matrix("translation_jacobian", kin::translation_jacobian(J, x));
  o.add_matrix("rotation_jacobian", kin::rotation_jacobian(J));
  o.add_matrix("distance_jacobian", kin::distance_jacobian(J, x));
}

}  // namespace

int kinematics_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out, std::ostream& err) {
  try {
    const Options o = parse(args);
    std::vector<kin::SerialChain> arms;
    for (const std::string& f : o.robots) arms.push_back(kin::load_robot(f));
    std::optional<kin::DifferentialDriveBase> diff;
    if (o.base == "differential") diff.emplace(o.wheel_radius, 0.5 * o.track_width);
    int n = 3;
    if (!arms.empty()) n = arms.size() == 1 ? arms[0].dof() : arms[0].dof() + arms[1].dof();

    std::string line;
    std::size_t line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const Eigen::VectorXd q = read_q(line, line_no, n);
      JsonObject j;
      if (!o.base.empty()) {
        const kin::HolonomicBase hol;
        j.add_vector("fkm", hol.fkm(q).vec8());
        j.add_matrix("pose_jacobian", diff ? diff->pose_jacobian(q) : hol.pose_jacobian(q));
      } else if (arms.size() == 1) {
        dq::DualQuaternion x;
        Jacobian8 J;
        arms[0].fkm_and_jacobian(q, x, J);
        add_arm(j, x, J);
      } else {
        const int n1 = arms[0].dof();
        dq::DualQuaternion x1, x2;
        Jacobian8 Ja1, Ja2, J1, J2;
        arms[0].fkm_and_jacobian(q.head(n1), x1, Ja1);
        arms[1].fkm_and_jacobian(q.tail(arms[1].dof()), x2, Ja2);
        kin::embed_two_arms(Ja1, Ja2, J1, J2);
        // Per-arm quantities: one entry per --robot, in order.
        JsonObject a1, a2;
        add_arm(a1, x1, Ja1);
        add_arm(a2, x2, Ja2);
        j.add("arms", "[" + a1.str() + "," + a2.str() + "]");
        j.add_vector("relative_pose", kin::relative_pose(x1, x2).vec8());
        j.add_vector("absolute_pose", kin::absolute_pose(x1, x2).vec8());
        j.add_matrix("relative_pose_jacobian", kin::relative_pose_jacobian(x1, J1, x2, J2));
        j.add_matrix("absolute_pose_jacobian", kin::absolute_pose_jacobian(x1, J1, x2, J2));
        j.add_matrix("absolute_pose_jacobian_thesis", kin::absolute_pose_jacobian_thesis(x1, J1, x2, J2));
      }
      out << j.str() << '\n' << std::flush;  // whole lines only
      // A write that fails (a full disk, a closed pipe) ends the command with an error, never a silent success.
      if (!out) {
        err << "duet kinematics: writing stdout failed at input line " << line_no << ": " << std::strerror(errno) << '\n';
        return 1;
      }
    }
    return 0;
  } catch (const Error& e) {
    std::string msg = e.what();  // one line, whatever the parser put in its message
    for (char& c : msg)
      if (c == '\n' || c == '\r') c = ' ';
    err << "duet kinematics: " << msg << '\n';
    return 2;
  }
}

}  // namespace duet::cli
