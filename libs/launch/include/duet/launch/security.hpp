// SPDX-License-Identifier: Apache-2.0
#pragma once
// What each participant of a deployment may do on DDS, derived from the deployment itself: the permissions
// `duet keys issue` signs. A component publishes only its own state, health (and odometry, wrenches) and reads only
// its own command (and FES) topic; only the planner publishes commands, and only to the subsystems its file names;
// the tools' identities (launch, recorder, view) read and never publish; replay publishes states but no command.
#include <vector>

#include "duet/launch/deployment.hpp"
#include "duet/security/documents.hpp"

namespace duet::launch {

/// One grant per component instance plus launch, recorder, view and replay (subjects left for the keystore).
std::vector<security::Grant> grants_of(const ResolvedDeployment& d);

/// The DDS domains the deployment's components use, ascending, once each.
std::vector<int> domains_of(const ResolvedDeployment& d);

}  // namespace duet::launch
