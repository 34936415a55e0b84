// SPDX-License-Identifier: Apache-2.0
#include "duet/security/documents.hpp"

#include <ctime>

namespace duet::security {
namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string domains_xml(const std::vector<int>& domains, const std::string& indent) {
  DUET_THROW_UNLESS(SecurityError, !domains.empty(), "security documents: no domain given");
  std::string x = indent + "<domains>\n";
  for (const int d : domains) {
    DUET_THROW_UNLESS(SecurityError, d >= 0 && d <= 232, "security documents: domain ", d, ", expected 0..232");
    x += indent + "  <id>" + std::to_string(d) + "</id>\n";
  }
  return x + indent + "</domains>\n";
}

// XML Schema dateTime in UTC, as both vendors parse it.
std::string date_time(std::int64_t s) {
  const time_t t = static_cast<time_t>(s);
  struct tm tm {};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string topics_xml(const char* what, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string x = std::string("        <") + what + ">\n          <topics>\n";
  for (const auto& t : topics) x += "            <topic>" + escape(t) + "</topic>\n";
  return x + "          </topics>\n        </" + what + ">\n";
}

constexpr const char* kHead =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
    "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/";

}  // namespace

std::string governance_xml(const std::vector<int>& domains) {
  std::string x = std::string(kHead) + "omg_shared_ca_governance.xsd\">\n  <domain_access_rules>\n    <domain_rule>\n";
  x += domains_xml(domains, "      ");
  x +=
      "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      "      <enable_join_access_control>true</enable_join_access_control>\n"
      "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
      "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
      "      <topic_access_rules>\n"
      "        <topic_rule>\n"
      "          <topic_expression>*</topic_expression>\n"
      "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      "          <enable_read_access_control>true</enable_read_access_control>\n"
      "          <enable_write_access_control>true</enable_write_access_control>\n"
      "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
      "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
      "        </topic_rule>\n"
      "      </topic_access_rules>\n"
      "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return x;
}

std::string permissions_xml(const Grant& g, const std::vector<int>& domains, const Validity& v) {
  DUET_THROW_UNLESS(SecurityError, !g.name.empty() && !g.subject.empty(), "permissions: a grant needs a name and a subject");
  std::string x = std::string(kHead) + "omg_shared_ca_permissions.xsd\">\n  <permissions>\n";
  x += "    <grant name=\"" + escape(g.name) + "\">\n";
  x += "      <subject_name>" + escape(g.subject) + "</subject_name>\n";
  x += "      <validity>\n        <not_before>" + date_time(v.not_before_s) + "</not_before>\n        <not_after>" +
       date_time(v.not_after_s) + "</not_after>\n      </validity>\n";
  if (!g.publish.empty() || !g.subscribe.empty()) {
    x += "      <allow_rule>\n" + domains_xml(domains, "        ");
    x += topics_xml("publish", g.publish) + topics_xml("subscribe", g.subscribe);
    x += "      </allow_rule>\n";
  }
  x += "      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
  return x;
}

}  // namespace duet::security
