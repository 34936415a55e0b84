// SPDX-License-Identifier: Apache-2.0
// The keystore's keys, certificates and signed documents, checked with the OpenSSL library and, independently of
// Duet's code, with the `openssl` command line tool.
#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "duet/security/keystore.hpp"

namespace fs = std::filesystem;
using namespace duet::security;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("duet_security_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}
std::int64_t now() { return static_cast<std::int64_t>(std::time(nullptr)); }

}  // namespace

TEST(Pki, AnIdentityVerifiesAgainstItsCaOnlyWithinItsValidity) {
  const Credentials ca = make_ca("CN=Test CA,O=duet", validity_from_now(10));
  const Credentials other = make_ca("CN=Other CA,O=elsewhere", validity_from_now(10));
  const Credentials id = issue_identity(ca, "CN=arm_left,OU=assist_reach,O=duet", validity_from_now(2));
  EXPECT_EQ(subject_of(id.cert_pem), "CN=arm_left,OU=assist_reach,O=duet");
  EXPECT_EQ(verify_certificate(id.cert_pem, ca.cert_pem, now()), "");
  EXPECT_NE(verify_certificate(id.cert_pem, other.cert_pem, now()), "");
  EXPECT_NE(verify_certificate(id.cert_pem, ca.cert_pem, now() + 3 * 86400).find("expired"), std::string::npos);
  const Validity v = validity_of(id.cert_pem);
  EXPECT_NEAR(static_cast<double>(v.not_after_s - v.not_before_s), 2 * 86400 + 3600, 2);
}

TEST(Pki, BadInputIsAnErrorNotACrash) {
  EXPECT_THROW(validity_from_now(0), SecurityError);
  EXPECT_THROW(make_ca("no equals sign", validity_from_now(1)), SecurityError);
  EXPECT_THROW(make_ca("", validity_from_now(1)), SecurityError);
  EXPECT_THROW(make_ca("CN=x", Validity{10, 5}), SecurityError);
  EXPECT_THROW(subject_of("-----BEGIN CERTIFICATE-----\nnot base64\n-----END CERTIFICATE-----\n"), SecurityError);
  EXPECT_THROW(smime_verify("garbage", make_ca("CN=x", validity_from_now(1)).cert_pem), SecurityError);
  EXPECT_NE(verify_certificate("", "", now()), "");
}

TEST(Pki, ASignedDocumentVerifiesOnlyUnchangedAndAgainstItsSigner) {
  const Credentials ca = make_ca("CN=Test CA,O=duet", validity_from_now(10));
  const std::string doc = governance_xml({44});
  const std::string signed_doc = smime_sign(doc, ca);
  EXPECT_NE(signed_doc.find("multipart/signed"), std::string::npos);
  // The content comes back as the document (S/MIME text mode turns line ends into CRLF on the wire, and back).
  std::string back = smime_verify(signed_doc, ca.cert_pem);
  EXPECT_NE(back.find("<rtps_protection_kind>ENCRYPT</rtps_protection_kind>"), std::string::npos);
  EXPECT_THROW(smime_verify(signed_doc, make_ca("CN=Other,O=x", validity_from_now(1)).cert_pem), SecurityError);
  std::string tampered = signed_doc;
  const std::size_t at = tampered.find("<id>44</id>");
  ASSERT_NE(at, std::string::npos);
  tampered.replace(at, 11, "<id>45</id>");
  EXPECT_THROW(smime_verify(tampered, ca.cert_pem), SecurityError);
}

TEST(Documents, PermissionsNameTheSubjectTheTopicsTheDomainsAndDenyTheRest) {
  Grant g{"arm_left", "CN=arm_left,OU=d,O=duet", {"duet/r/arm_left/state", "duet/r/arm_left/health"}, {"duet/r/arm_left/command"}};
  const std::string x = permissions_xml(g, {44, 45}, Validity{0, 86400});
  EXPECT_NE(x.find("<subject_name>CN=arm_left,OU=d,O=duet</subject_name>"), std::string::npos);
  EXPECT_NE(x.find("<not_before>1970-01-01T00:00:00</not_before>"), std::string::npos);
  EXPECT_NE(x.find("<not_after>1970-01-02T00:00:00</not_after>"), std::string::npos);
  EXPECT_NE(x.find("<id>44</id>"), std::string::npos);
  EXPECT_NE(x.find("<id>45</id>"), std::string::npos);
  EXPECT_NE(x.find("<publish>\n          <topics>\n            <topic>duet/r/arm_left/state</topic>"), std::string::npos);
  EXPECT_NE(x.find("<subscribe>\n          <topics>\n            <topic>duet/r/arm_left/command</topic>"), std::string::npos);
  EXPECT_NE(x.find("<default>DENY</default>"), std::string::npos);
  // A read-only identity has no publish section at all.
  const std::string ro = permissions_xml(Grant{"view", "CN=view", {}, {"duet/*"}}, {44}, Validity{0, 1});
  EXPECT_EQ(ro.find("<publish>"), std::string::npos);
  EXPECT_THROW(permissions_xml(g, {}, Validity{0, 1}), SecurityError);
  EXPECT_THROW(permissions_xml(g, {300}, Validity{0, 1}), SecurityError);
}

TEST(Keystore, InitIssueAndCheckAnEnclave) {
  const fs::path dir = fresh_dir("issue");
  Keystore ks(dir);
  ks.init(30);
  EXPECT_THROW(ks.init(30), SecurityError);  // never silently replaces the CA
  EXPECT_EQ(fs::status(dir / "private" / "ca.key.pem").permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  const auto dirs = ks.issue("assist_reach", {44}, {Grant{"arm_left", "", {"duet/r/arm_left/state"}, {"duet/r/arm_left/command"}}}, 7);
  ASSERT_EQ(dirs.size(), 1u);
  EXPECT_EQ(check_enclave(dirs[0], now()), "");
  EXPECT_EQ(fs::status(dirs[0] / "key.pem").permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NE(check_enclave(dirs[0], now() + 8 * 86400), "");  // expired
  // Independent check: the openssl tool verifies the certificate chain and both signatures.
  if (std::system("command -v openssl >/dev/null") == 0) {
    const std::string ca = (dir / "public" / "ca.cert.pem").string();
    EXPECT_EQ(std::system(("openssl verify -CAfile " + ca + " " + (dirs[0] / "cert.pem").string() + " >/dev/null").c_str()), 0);
    for (const char* doc : {"governance.p7s", "permissions.p7s"})
      EXPECT_EQ(std::system(("openssl smime -verify -text -CAfile " + ca + " -in " + (dirs[0] / doc).string() +
                             " -out /dev/null 2>/dev/null").c_str()), 0) << doc;
    const std::string subj_cmd = "openssl x509 -noout -subject -nameopt RFC2253 -in " + (dirs[0] / "cert.pem").string();
    FILE* p = ::popen(subj_cmd.c_str(), "r");
    char buf[256] = {0};
    ASSERT_NE(std::fgets(buf, sizeof buf, p), nullptr);
    ::pclose(p);
    EXPECT_EQ(std::string(buf), "subject=CN=arm_left,OU=assist_reach,O=duet\n");
  }
  // A missing file and a permissions document for someone else are named.
  fs::remove(dirs[0] / "governance.p7s");
  EXPECT_NE(check_enclave(dirs[0], now()).find("governance.p7s: missing"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Keystore, AnEnclaveOfAnotherCaIsRefused) {
  const fs::path a = fresh_dir("a"), b = fresh_dir("b");
  Keystore ka(a), kb(b);
  ka.init(30);
  kb.init(30);
  const auto da = ka.issue("d", {44}, {Grant{"x", "", {}, {"duet/*"}}}, 7);
  // The identity of keystore a with the CA of keystore b: the certificate no longer verifies.
  fs::copy_file(b / "public" / "ca.cert.pem", da[0] / "identity_ca.cert.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(check_enclave(da[0], now()), "");
  EXPECT_THROW(Keystore(fresh_dir("none")).issue("d", {44}, {}, 7), SecurityError);
  fs::remove_all(a);
  fs::remove_all(b);
}

// The hostile pass: `keys check` passed an enclave issued by another CA (its own copies of that CA agree with it)
// and a key.pem copied from another enclave; the runtime then failed every handshake.
TEST(Keystore, AKeyOfAnotherEnclaveAndAnEnclaveOfAnotherKeystoreAreRefused) {
  const fs::path a = fresh_dir("trust_a"), b = fresh_dir("trust_b");
  Keystore ka(a), kb(b);
  ka.init(30);
  kb.init(30);
  const auto da = ka.issue("d", {44}, {Grant{"x", "", {}, {"duet/*"}}, Grant{"y", "", {}, {"duet/*"}}}, 7);
  ASSERT_EQ(check_enclave(da[0], now(), 44, ka.ca_certificate()), "");
  fs::copy_file(da[1] / "key.pem", da[0] / "key.pem", fs::copy_options::overwrite_existing);
  const std::string why = check_enclave(da[0], now(), 44, ka.ca_certificate());
  EXPECT_NE(why.find("key.pem: not the private key"), std::string::npos) << why;
  // A complete enclave of keystore b, placed among a's: consistent in itself, not a's.
  const auto db = kb.issue("d", {44}, {Grant{"z", "", {}, {"duet/*"}}}, 7);
  EXPECT_EQ(check_enclave(db[0], now(), 44), "") << "self-consistent";
  const std::string other = check_enclave(db[0], now(), 44, ka.ca_certificate());
  EXPECT_NE(other.find("not the keystore's CA"), std::string::npos) << other;
  fs::remove_all(a);
  fs::remove_all(b);
}

// A private key is 0600 from its creation: the file is made new with that mode. Today's code opened whatever
// key.pem.tmp was there (planted, or left by a crash) and narrowed its mode after writing — a reader who had it
// open read the key.
TEST(Keystore, APrivateKeyIsNeverWrittenIntoAFileSomeoneElseHoldsOpen) {
  const fs::path dir = fresh_dir("planted");
  Keystore ks(dir);
  ks.init(30);
  const fs::path enclave = ks.enclave("d", "x");
  fs::create_directories(enclave);
  { std::ofstream(enclave / "key.pem.tmp") << "planted\n"; }
  fs::permissions(enclave / "key.pem.tmp", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
  std::ifstream spy(enclave / "key.pem.tmp");
  ASSERT_TRUE(spy.good());
  ks.issue("d", {44}, {Grant{"x", "", {}, {"duet/*"}}}, 7);
  std::stringstream seen;
  seen << spy.rdbuf();
  EXPECT_EQ(seen.str().find("PRIVATE KEY"), std::string::npos) << "the key went into the planted file";
  EXPECT_EQ(fs::status(enclave / "key.pem").permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_FALSE(fs::exists(enclave / "key.pem.tmp"));
  fs::remove_all(dir);
}
