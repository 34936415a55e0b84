// SPDX-License-Identifier: Apache-2.0
#pragma once
// The public-key pieces of DDS-Security's builtin plugins (PKI-DH authentication, signed permissions), made with
// the OpenSSL library: ECDSA P-256 keys, X.509 certificates, S/MIME signatures of XML documents. PEM text in and
// out, so that callers decide where files go.
#include <cstdint>
#include <string>

#include "duet/error.hpp"

namespace duet::security {

/// A key, a certificate or a signature that cannot be made, read or verified; says which and why (OpenSSL's reason).
class SecurityError : public Error {
 public:
  using Error::Error;
};

/// A key and its certificate, PEM encoded.
struct Credentials {
  std::string key_pem;   ///< PKCS#8 private key
  std::string cert_pem;  ///< X.509 v3 certificate
};

/// Validity window in seconds since the Unix epoch (UTC).
struct Validity {
  std::int64_t not_before_s{0};
  std::int64_t not_after_s{0};
};
/// From an hour ago (clocks of a robot's computers differ) to `days` from now. Throws SecurityError for days outside 1..36500.
Validity validity_from_now(int days);

/// A self-signed certificate authority (basicConstraints CA:TRUE, keyCertSign), subject `subject` in RFC 2253 form
/// ("CN=duet CA,O=duet"). Used as both the identity CA and the permissions CA.
Credentials make_ca(const std::string& subject, const Validity& v);

/// A participant's identity, signed by `ca`: subject `subject` (RFC 2253, e.g. "CN=arm_left,OU=assist_reach,O=duet").
Credentials issue_identity(const Credentials& ca, const std::string& subject, const Validity& v);

/// The certificate's subject in RFC 2253 form, exactly as a permissions document's <subject_name> must give it.
std::string subject_of(const std::string& cert_pem);
/// Seconds since the epoch of notBefore / notAfter.
Validity validity_of(const std::string& cert_pem);

/// Empty when `cert_pem` was issued by `ca_cert_pem` and is valid at `now_s`; else the reason (expired, other CA, ...).
std::string verify_certificate(const std::string& cert_pem, const std::string& ca_cert_pem, std::int64_t now_s);

/// Whether `key_pem` is the private key of `cert_pem`'s public key (false for unreadable input).
bool key_matches_certificate(const std::string& key_pem, const std::string& cert_pem);

/// `document` signed by `signer` as clear-signed S/MIME (multipart/signed, text/plain content), the format both
/// DDS vendors read for governance and permissions files (what `openssl smime -sign -text` writes).
std::string smime_sign(const std::string& document, const Credentials& signer);
/// The signed content of an S/MIME document when its signature verifies against `ca_cert_pem`; throws SecurityError otherwise.
std::string smime_verify(const std::string& smime, const std::string& ca_cert_pem);

}  // namespace duet::security
