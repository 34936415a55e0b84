// SPDX-License-Identifier: Apache-2.0
// `duet calibrate ball_in_hoop MEASURES.yaml [-o CALIBRATION.yaml]`: algorithm C.2 of the thesis (libs/hrc) on the
// motion tracker's five measures and the robot hand's pose from its kinematics.
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "duet/cfg/file_paths.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/cli/commands.hpp"
#include "duet/config/calibration.pb.h"
#include "duet/error.hpp"
#include "duet/hrc/ball_in_hoop_calibration.hpp"
#include "duet/kin/robot_description.hpp"
#include "dds_verb.hpp"

namespace duet::cli {
namespace {

// A motion tracker's capture volume is a room: a measure farther than this from its origin is a typo or garbage.
constexpr double kMaxTrackerRangeM = 100.0;

dq::DualQuaternion measure(const google::protobuf::RepeatedField<double>& v, const std::string& file, const char* field) {
  DUET_THROW_UNLESS(ConfigError, v.size() == 8, file, ": ", field, ": ", v.size(),
                    " numbers, expected 8 (a unit dual quaternion [w x y z w' x' y' z'] in the tracker's frame)");
  for (int i = 0; i < 8; ++i) DUET_THROW_UNLESS(ConfigError, std::isfinite(v[i]), file, ": ", field, "[", i, "]: ", v[i], ", expected finite numbers");
  const dq::DualQuaternion x = kin::frame_from_config(v, file, field);
  const double range = dq::translation(x).vec3().stableNorm();  // 1e300 m is 1e300, not inf
  DUET_THROW_UNLESS(ConfigError, range <= kMaxTrackerRangeM, file, ": ", field, ": a translation of ", range, " m, expected at most ",
                    kMaxTrackerRangeM, " m (a point in the tracker's capture volume)");
  return x;
}

// -o names a file to write, never the measures themselves nor a directory; checked before anything is computed.
void check_output(const std::string& output, const std::string& input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  DUET_THROW_UNLESS(ConfigError, !fs::is_directory(output, ec), "-o ", output, ": is a directory, expected a file to write");
  DUET_THROW_UNLESS(ConfigError, !(fs::exists(output, ec) && fs::equivalent(output, input, ec)), "-o ", output,
                    ": is the measures file itself; the calibration goes to another file");
}

void write_atomically(const std::string& output, const std::string& text) {
  const std::string tmp = output + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    f.close();
    if (!f.good()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw Error(output + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, output, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(output + ": cannot write: " + ec.message());
  }
}

std::string yaml_dq(const char* name, const dq::DualQuaternion& x, const char* comment) {
  const Vector8d v = x.vec8();
  std::string s = std::string("# ") + comment + "\n" + name + ": [";
  for (int i = 0; i < 8; ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v[i]);
    s += (i ? ", " : "") + std::string(b);
  }
  return s + "]\n";
}

}  // namespace

int calibrate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  constexpr const char* kUsage = "usage: duet calibrate ball_in_hoop MEASURES.yaml [-o CALIBRATION.yaml]";
  return detail::guarded(err, "calibrate", [&]() -> int {
    DUET_THROW_UNLESS(ConfigError, args.size() >= 2 && args[0] == "ball_in_hoop", kUsage);
    std::string output;
    for (std::size_t i = 2; i < args.size(); ++i) {
      DUET_THROW_UNLESS(ConfigError, args[i] == "-o" && i + 1 < args.size(), "unknown or incomplete option '", args[i], "' (",
                        kUsage, ")");
      output = args[++i];
    }
    const std::string& file = args[1];
    if (!output.empty()) check_output(output, file);
    config::BallInHoopMeasuresFile m;
    cfg::load_yaml_file(file, m);
    DUET_THROW_UNLESS(ConfigError, !m.robot().empty(), file, ": robot: missing (the arm holding the hoop)");
    const std::filesystem::path robot_path = cfg::path_beside(std::filesystem::absolute(file).string(), m.robot());
    const kin::SerialChain arm = [&] {
      try {
        return kin::load_robot(robot_path.string());
      } catch (const ModelError& e) {
        throw ConfigError(file + ": robot: " + e.what());
      }
    }();
    DUET_THROW_UNLESS(ConfigError, m.q_size() == arm.dof(), file, ": q: ", m.q_size(), " joint angles, expected ", arm.dof(),
                      " (", robot_path.string(), ")");
    Eigen::VectorXd q(arm.dof());
    for (int i = 0; i < arm.dof(); ++i) {
      DUET_THROW_UNLESS(ConfigError, std::isfinite(m.q(i)) && m.q(i) >= arm.lower_limits()[i] && m.q(i) <= arm.upper_limits()[i], file,
                        ": q[", i, "]: ", m.q(i), " rad, expected an angle within the joint limits [", arm.lower_limits()[i], ", ",
                        arm.upper_limits()[i], "] of ", robot_path.string());
      q[i] = m.q(i);
    }
    hrc::BallInHoopMeasures ms;
    ms.x_R0_M = measure(m.x_r0_m(), file, "x_R0_M");
    ms.x_elbow_M = measure(m.x_elbow_m(), file, "x_elbow_M");
    ms.x_wrist_M = measure(m.x_wrist_m(), file, "x_wrist_M");
    ms.x_H0_M = measure(m.x_h0_m(), file, "x_H0_M");
    ms.x_Htask_M = measure(m.x_htask_m(), file, "x_Htask_M");
    hrc::BallInHoopCalibration c;
    try {
      c = hrc::calibrate_ball_in_hoop(ms, arm.fkm(q));
    } catch (const ArgumentError& e) {
      throw ConfigError(file + ": " + e.what());  // bad input of this file: exit 2
    }
    const std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    const std::string text = std::string("# Written by `duet calibrate ball_in_hoop ") + file + "` at " + when +
                             " (thesis algorithm C.2; schema BallInHoopCalibrationFile in proto/duet/config/calibration.proto).\n" +
                             yaml_dq("x_T_M", c.x_T_M, "(C.4) the robot's base frame in the tracker's frame: x_R0^M (x_R0^T)*") +
                             yaml_dq("x_task", c.x_task, "(C.6) the ball relative to the hoop: (x_R0^M)* x_Htask^M") +
                             yaml_dq("x_wrist_H", c.x_wrist_H, "(C.5) the wrist relative to the ball: (x_H0^M)* x_wrist^M") +
                             yaml_dq("x_elbow_T", c.x_elbow_T, "the elbow in the robot's base frame: (x_T^M)* x_elbow^M");
    if (output.empty()) {
      out << text;
    } else {
      write_atomically(output, text);
      const dq::Quaternion p = dq::translation(c.x_T_M);
      char line[200];
      std::snprintf(line, sizeof line, "calibrate: the tracker sees the robot's base at (%.3f, %.3f, %.3f) m; written to ", p.x, p.y, p.z);
      out << line << output << '\n';
    }
    return 0;
  });
}

}  // namespace duet::cli
