// SPDX-License-Identifier: Apache-2.0
#pragma once
// A keystore on disk, laid out as SROS2 lays out its own (so that its tools and habits carry over):
//   KEYSTORE/public/ca.cert.pem            the CA (identity CA and permissions CA in one)
//   KEYSTORE/private/ca.key.pem            its key (0600) — keep this directory off the robot
//   KEYSTORE/enclaves/<group>/<identity>/  one per participant identity, everything its participant needs:
//       cert.pem key.pem identity_ca.cert.pem permissions_ca.cert.pem governance.p7s permissions.p7s permissions.xml
// A group is a deployment's name; an identity a component instance (or recorder, view, launch).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "duet/security/documents.hpp"
#include "duet/security/pki.hpp"

namespace duet::security {

class Keystore {
 public:
  explicit Keystore(std::filesystem::path root) : root_(std::move(root)) {}

  /// Creates the CA. Refuses (SecurityError) when the keystore has one already: a new CA would orphan every identity.
  void init(int days);
  /// The CA's key and certificate. Throws SecurityError naming the missing file.
  Credentials ca() const;
  /// The CA's certificate only (public/: what a robot host holds; the key stays off it).
  std::string ca_certificate() const;

  /// Issues one enclave per grant under enclaves/<group>/ (replacing an older one of the same name): a fresh key,
  /// a certificate of subject "CN=<name>,OU=<group>,O=duet", the governance of `domains` and the grant's
  /// permissions, both signed by the CA. `grant.subject` is filled in. Returns the enclave directories.
  std::vector<std::filesystem::path> issue(const std::string& group, const std::vector<int>& domains,
                                           std::vector<Grant> grants, int days);

  std::filesystem::path enclave(const std::string& group, const std::string& identity) const {
    return root_ / "enclaves" / group / identity;
  }
  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

/// The files of an enclave a DDS participant is given.
struct EnclaveFiles {
  std::filesystem::path identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};
/// The file names inside an enclave directory (no check).
EnclaveFiles enclave_files(const std::filesystem::path& dir);

/// Empty when the enclave at `dir` is usable at `now_s`: every file present, the private key the certificate's, the
/// certificate issued by the identity CA and within its validity, both documents signed by the permissions CA, the
/// permissions naming the certificate's subject and (domain >= 0) both documents covering `domain`. Else the first
/// reason. `trusted_ca_pem` (the keystore's own CA certificate): the enclave's two CA copies must be it — an enclave
/// whose every file agrees with its own copied CA is still refused when that CA is not the keystore's.
std::string check_enclave(const std::filesystem::path& dir, std::int64_t now_s, int domain = -1,
                          const std::string& trusted_ca_pem = "");

}  // namespace duet::security
