// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: URDF loading (issue #17). The input's first line names the base and tip links ("BASE TIP"), the
// rest is the URDF text; urdf_chain_from_string either builds a chain or throws ModelError/ConfigError — never a
// crash, a hang or a chain whose pose is not a unit dual quaternion. A chain that loads is evaluated at q = 0 and at
// the joint limits' midpoint: pose and Jacobian finite. Seeds: config/robots/*.urdf (scripts/fuzz). Built by scripts/fuzz.
#include <cmath>
#include <cstdint>
#include <string>

#include "duet/error.hpp"
#include "duet/kin/urdf_chain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = in.find('\n');
  if (nl == std::string::npos) return 0;
  const std::string names = in.substr(0, nl);
  const std::size_t sp = names.find(' ');
  if (sp == std::string::npos) return 0;
  try {
    const duet::kin::SerialChain c =
        duet::kin::urdf_chain_from_string(in.substr(nl + 1), "fuzz.urdf", names.substr(0, sp), names.substr(sp + 1),
                                          duet::dq::DualQuaternion::identity(), duet::dq::DualQuaternion::identity());
    Eigen::VectorXd q = Eigen::VectorXd::Zero(c.dof());
    for (int pass = 0; pass < 2; ++pass) {
      const duet::dq::DualQuaternion x = c.fkm(q);
      if (!duet::dq::is_unit(x, 1e-6)) __builtin_trap();
      const auto J = c.pose_jacobian(q);
      for (Eigen::Index i = 0; i < J.size(); ++i)
        if (!std::isfinite(J.data()[i])) __builtin_trap();
      const Eigen::VectorXd lo = c.lower_limits(), hi = c.upper_limits();
      for (int i = 0; i < c.dof(); ++i) q[i] = std::isfinite(lo[i]) && std::isfinite(hi[i]) ? 0.5 * (lo[i] + hi[i]) : 0.3;
    }
  } catch (const duet::Error&) {
  }
  return 0;
}
