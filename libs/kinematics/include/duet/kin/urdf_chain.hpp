// SPDX-License-Identifier: Apache-2.0
#pragma once
// Serial chains from URDF (via urdfdom): the joints on the path from `base_link` to `tip_link`.
#include <string>

#include "duet/kin/serial_chain.hpp"

namespace duet::kin {

/// Loads the chain between two links of a URDF file. Fixed joints are folded into the next moving joint's
/// fixed transform (or into the effector after the last one); revolute, continuous and prismatic joints
/// about any axis become chain joints with their URDF limits (continuous: no position limits).
/// Throws ModelError naming the file and the link/joint on a missing file, a parse failure, unknown links,
/// a base that is not an ancestor of the tip, or floating/planar joints on the path.
SerialChain load_urdf_chain(const std::string& path, const std::string& base_link, const std::string& tip_link,
                            const dq::DualQuaternion& reference_frame = dq::DualQuaternion::identity(),
                            const dq::DualQuaternion& effector = dq::DualQuaternion::identity());

/// Same, from URDF text already in memory; `origin` names it in error messages.
SerialChain urdf_chain_from_string(const std::string& xml, const std::string& origin, const std::string& base_link,
                                   const std::string& tip_link,
                                   const dq::DualQuaternion& reference_frame = dq::DualQuaternion::identity(),
                                   const dq::DualQuaternion& effector = dq::DualQuaternion::identity());

}  // namespace duet::kin
