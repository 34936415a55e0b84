// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two XML documents of DDS-Security's builtin access control (OMG DDS-Security 1.1, §9.4.1): the governance
// (how a domain is protected) and one permissions document per identity (what it may publish and subscribe).
#include <string>
#include <vector>

#include "duet/security/pki.hpp"

namespace duet::security {

/// What one identity may do: DDS topic names or fnmatch patterns ("duet/assist/*"), on the given domains.
struct Grant {
  std::string name;                    ///< the identity (grant name)
  std::string subject;                 ///< its certificate subject, RFC 2253
  std::vector<std::string> publish;    ///< empty: publishes nothing
  std::vector<std::string> subscribe;  ///< empty: subscribes to nothing
};

/// Governance for `domains`: unauthenticated participants refused, join access control on, discovery, liveliness,
/// RTPS messages and every topic's metadata and data encrypted (AES-GCM), read and write access control on every topic.
std::string governance_xml(const std::vector<int>& domains);

/// Permissions of one identity on `domains`, valid over `v`, everything not granted denied.
std::string permissions_xml(const Grant& g, const std::vector<int>& domains, const Validity& v);

}  // namespace duet::security
