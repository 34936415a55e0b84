// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/urdf_chain.hpp"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "duet/error.hpp"

namespace duet::kin {

using dq::DualQuaternion;

namespace {

DualQuaternion to_dq(const urdf::Pose& pose) {
  dq::Quaternion r{pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z};
  r = (1.0 / dq::norm(r)) * r;
  return dq::from_rotation_translation(r, {0.0, pose.position.x, pose.position.y, pose.position.z});
}

// urdfdom reports through console_bridge, straight to the console: its lines would precede Duet's own error (issue
// #11, class 9). While parsing, its messages are captured instead and the first error goes into Duet's message.
class CapturedUrdfLog final : public console_bridge::OutputHandler {
 public:
  CapturedUrdfLog() { console_bridge::useOutputHandler(this); }
  ~CapturedUrdfLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedUrdfLog(const CapturedUrdfLog&) = delete;
  CapturedUrdfLog& operator=(const CapturedUrdfLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

// Offset of the first byte that is not part of well-formed UTF-8 (RFC 3629: no overlongs, no surrogates, at most
// U+10FFFF) or is a NUL, or npos. Debian's TinyXML 2.6.2, which urdfdom parses with, trusts a UTF-8 lead byte's
// length and reads past the end of the text when the sequence is cut short (a heap-buffer-overflow found by
// fuzz/urdf_chain_fuzz.cpp, issue #17): such text never reaches it.
std::size_t first_invalid_utf8(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = b[i];
    if (c == 0) return i;
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) len = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    else return i;
    if (i + len > n || b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string::npos;
}

}  // namespace

// The largest joint origin offset a URDF may give (m).
constexpr double kMaxOffsetM = 1e3;

SerialChain urdf_chain_from_string(const std::string& xml, const std::string& origin, const std::string& base_link,
                                   const std::string& tip_link, const DualQuaternion& reference_frame,
                                   const DualQuaternion& effector) {
  const std::size_t bad = first_invalid_utf8(xml);
  DUET_THROW_UNLESS(ModelError, bad == std::string::npos, origin, ": not valid UTF-8 at byte ", bad, " (a URDF is UTF-8 text)");
  urdf::ModelInterfaceSharedPtr model;
  std::string urdf_error;
  {
    CapturedUrdfLog capture;
    model = urdf::parseURDF(xml);
    urdf_error = capture.first_error;
  }
  DUET_THROW_UNLESS(ModelError, model != nullptr, origin, ": not a valid URDF (urdfdom: ",
                    urdf_error.empty() ? std::string("could not parse it") : urdf_error, ")");
  DUET_THROW_UNLESS(ModelError, model->getLink(base_link) != nullptr, origin, ": base_link '", base_link,
                    "' is not a link of robot '", model->getName(), "'");
  DUET_THROW_UNLESS(ModelError, model->getLink(tip_link) != nullptr, origin, ": tip_link '", tip_link,
                    "' is not a link of robot '", model->getName(), "'");
  // Walk from the tip up to the base.
  std::vector<urdf::JointConstSharedPtr> path;
  // Bounded by the number of links: a cycle of parent joints (which urdfdom lets through when the cycle is apart
  // from the root's tree) would otherwise loop for ever — found by fuzz/urdf_chain_fuzz.cpp.
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  for (urdf::LinkConstSharedPtr link = model->getLink(tip_link); link->name != base_link;) {
    const urdf::JointConstSharedPtr j = link->parent_joint;
    DUET_THROW_UNLESS(ModelError, j != nullptr, origin, ": base_link '", base_link,
                      "' is not an ancestor of tip_link '", tip_link, "'");
    DUET_THROW_UNLESS(ModelError, path.size() < links.size(), origin, ": the parent joints above tip_link '", tip_link,
                      "' form a cycle (through joint '", j->name, "')");
    path.push_back(j);
    link = model->getLink(j->parent_link_name);
    DUET_THROW_UNLESS(ModelError, link != nullptr, origin, ": joint '", j->name, "' names parent link '", j->parent_link_name,
                      "', which does not exist");
  }
  std::reverse(path.begin(), path.end());

  std::vector<Joint> joints;
  DualQuaternion fixed = DualQuaternion::identity();  // fixed joints since the last moving one
  for (const urdf::JointConstSharedPtr& uj : path) {
    const urdf::Pose& pose = uj->parent_to_joint_origin_transform;
    for (double v : {pose.position.x, pose.position.y, pose.position.z, pose.rotation.x, pose.rotation.y, pose.rotation.z,
                     pose.rotation.w, uj->axis.x, uj->axis.y, uj->axis.z})
      DUET_THROW_UNLESS(ModelError, std::isfinite(v), origin, ": joint '", uj->name, "': origin or axis ", v, ", expected finite numbers");
    // A joint offset beyond a kilometre is no robot, and at ~1e38 m (found by fuzzing) the pose's dual part swamps
    // the unit-norm check: refused with the number, like a non-finite one.
    for (double v : {pose.position.x, pose.position.y, pose.position.z})
      DUET_THROW_UNLESS(ModelError, std::abs(v) <= kMaxOffsetM, origin, ": joint '", uj->name, "': origin xyz component ", v,
                        " m, expected at most ", kMaxOffsetM, " m in magnitude");
    const DualQuaternion o = to_dq(pose);
    if (uj->type == urdf::Joint::FIXED) {
      fixed = fixed * o;
      continue;
    }
    Joint j;
    j.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::kRevolute;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::kPrismatic;
        break;
      default:
        throw ModelError(detail::concat(origin, ": joint '", uj->name,
                                        "' is floating or planar; only fixed, revolute, continuous and "
                                        "prismatic joints can be part of a serial chain"));
    }
    j.pre = fixed * o;
    fixed = DualQuaternion::identity();
    j.axis = Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    DUET_THROW_UNLESS(ModelError, j.axis.norm() > 1e-9, origin, ": joint '", uj->name, "' has a zero axis");
    j.axis.normalize();
    if (uj->limits) {
      DUET_THROW_UNLESS(ModelError, !std::isnan(uj->limits->lower) && !std::isnan(uj->limits->upper) && !std::isnan(uj->limits->velocity),
                        origin, ": joint '", uj->name, "': limit NaN");
      DUET_THROW_UNLESS(ModelError, uj->type == urdf::Joint::CONTINUOUS || uj->limits->lower <= uj->limits->upper, origin, ": joint '",
                        uj->name, "': lower limit ", uj->limits->lower, " above upper ", uj->limits->upper);
      if (uj->type != urdf::Joint::CONTINUOUS) {
        j.limits.lower = uj->limits->lower;
        j.limits.upper = uj->limits->upper;
      }
      if (uj->limits->velocity > 0.0) j.limits.velocity = uj->limits->velocity;
    }
    joints.push_back(std::move(j));
  }
  DUET_THROW_UNLESS(ModelError, !joints.empty(), origin, ": no moving joint between '", base_link, "' and '",
                    tip_link, "'");
  try {
    return SerialChain(origin, std::move(joints), reference_frame, fixed * effector);
  } catch (const ArgumentError& e) {
    throw ModelError(e.what());
  }
}

SerialChain load_urdf_chain(const std::string& path, const std::string& base_link, const std::string& tip_link,
                            const DualQuaternion& reference_frame, const DualQuaternion& effector) {
  std::ifstream in(path);
  DUET_THROW_UNLESS(ModelError, in.good(), path, ": cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return urdf_chain_from_string(ss.str(), path, base_link, tip_link, reference_frame, effector);
}

}  // namespace duet::kin
