// SPDX-License-Identifier: Apache-2.0
#include "duet/security/pki.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <ctime>
#include <memory>
#include <vector>

namespace duet::security {
namespace {

// Owning handles: every OpenSSL object is freed on every path, errors included.
struct Free {
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(X509_NAME* p) const { X509_NAME_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(BIGNUM* p) const { BN_free(p); }
};
template <typename T>
using Own = std::unique_ptr<T, Free>;

// The reason OpenSSL queued for the last failure, cleared from its queue.
[[noreturn]] void fail(const std::string& what) {
  std::string reason;
  for (unsigned long e = ERR_get_error(); e != 0; e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    reason = buf;  // the first queued is the root cause, the last the outermost: keep the last, it reads best
  }
  throw SecurityError(what + (reason.empty() ? "" : ": " + reason));
}
template <typename T>
T* check(T* p, const std::string& what) {
  if (!p) fail(what);
  return p;
}
void check(int ok, const std::string& what) {
  if (ok != 1) fail(what);
}

Own<BIO> memory(const std::string& s) {
  return Own<BIO>(check(BIO_new_mem_buf(s.data(), static_cast<int>(s.size())), "BIO_new_mem_buf"));
}
std::string text_of(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

Own<X509> read_cert(const std::string& pem, const char* what) {
  Own<BIO> b = memory(pem);
  return Own<X509>(check(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr), std::string("reading the ") + what + " certificate"));
}
Own<EVP_PKEY> read_key(const std::string& pem) {
  Own<BIO> b = memory(pem);
  return Own<EVP_PKEY>(check(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr), "reading a private key"));
}

// "CN=a,OU=b,O=c" → an X509_NAME with the entries in certificate order (the reverse of RFC 2253's).
Own<X509_NAME> parse_subject(const std::string& rfc2253) {
  std::vector<std::pair<std::string, std::string>> parts;
  std::size_t at = 0;
  while (at < rfc2253.size()) {
    std::size_t comma = rfc2253.find(',', at);
    if (comma == std::string::npos) comma = rfc2253.size();
    const std::string item = rfc2253.substr(at, comma - at);
    const std::size_t eq = item.find('=');
    DUET_THROW_UNLESS(SecurityError, eq != std::string::npos && eq > 0 && eq + 1 < item.size(), "subject '", rfc2253,
                      "': expected KEY=VALUE items separated by commas, got '", item, "'");
    parts.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    at = comma + 1;
  }
  DUET_THROW_UNLESS(SecurityError, !parts.empty(), "subject: empty");
  Own<X509_NAME> name(check(X509_NAME_new(), "X509_NAME_new"));
  for (auto it = parts.rbegin(); it != parts.rend(); ++it)
    check(X509_NAME_add_entry_by_txt(name.get(), it->first.c_str(), MBSTRING_UTF8,
                                     reinterpret_cast<const unsigned char*>(it->second.c_str()), -1, -1, 0),
          "subject item '" + it->first + "=" + it->second + "'");
  return name;
}

std::string rfc2253(const X509_NAME* name) {
  Own<BIO> b(check(BIO_new(BIO_s_mem()), "BIO_new"));
  X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return text_of(b.get());
}

Own<EVP_PKEY> new_key() { return Own<EVP_PKEY>(check(EVP_EC_gen("P-256"), "generating an ECDSA P-256 key")); }

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = check(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), std::string("extension ") + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  check(ok, "X509_add_ext");
}

Credentials make_certificate(const std::string& subject, const Validity& v, EVP_PKEY* key, X509* issuer_cert,
                             EVP_PKEY* issuer_key, bool is_ca) {
  DUET_THROW_UNLESS(SecurityError, v.not_after_s > v.not_before_s, "validity: not_after (", v.not_after_s,
                    ") must be later than not_before (", v.not_before_s, ")");
  Own<X509> cert(check(X509_new(), "X509_new"));
  check(X509_set_version(cert.get(), 2), "X509_set_version");
  // A random 127-bit serial: unique without a serial file in the keystore.
  Own<BIGNUM> serial(check(BN_new(), "BN_new"));
  check(BN_rand(serial.get(), 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY), "BN_rand");
  check(BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(cert.get())) != nullptr ? 1 : 0, "serial number");
  check(ASN1_TIME_set(X509_getm_notBefore(cert.get()), static_cast<time_t>(v.not_before_s)) != nullptr ? 1 : 0, "notBefore");
  check(ASN1_TIME_set(X509_getm_notAfter(cert.get()), static_cast<time_t>(v.not_after_s)) != nullptr ? 1 : 0, "notAfter");
  Own<X509_NAME> name = parse_subject(subject);
  check(X509_set_subject_name(cert.get(), name.get()), "X509_set_subject_name");
  check(X509_set_issuer_name(cert.get(), issuer_cert ? X509_get_subject_name(issuer_cert) : name.get()), "X509_set_issuer_name");
  check(X509_set_pubkey(cert.get(), key), "X509_set_pubkey");
  X509* issuer = issuer_cert ? issuer_cert : cert.get();
  add_extension(cert.get(), issuer, NID_basic_constraints, is_ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(cert.get(), issuer, NID_key_usage, is_ca ? "critical,keyCertSign,cRLSign,digitalSignature" : "critical,digitalSignature,keyAgreement");
  add_extension(cert.get(), issuer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer_key, EVP_sha256()) <= 0) fail("signing the certificate of '" + subject + "'");
  Credentials c;
  Own<BIO> kb(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(PEM_write_bio_PrivateKey(kb.get(), key, nullptr, nullptr, 0, nullptr, nullptr), "PEM_write_bio_PrivateKey");
  c.key_pem = text_of(kb.get());
  Own<BIO> cb(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(PEM_write_bio_X509(cb.get(), cert.get()), "PEM_write_bio_X509");
  c.cert_pem = text_of(cb.get());
  return c;
}

std::int64_t seconds_of(const ASN1_TIME* t) {
  struct tm tm {};
  if (ASN1_TIME_to_tm(t, &tm) != 1) fail("reading a certificate time");
  return static_cast<std::int64_t>(timegm(&tm));
}

}  // namespace

Validity validity_from_now(int days) {
  DUET_THROW_UNLESS(SecurityError, days >= 1 && days <= 36500, "--days: ", days, ", expected 1..36500");
  const std::int64_t now = static_cast<std::int64_t>(std::time(nullptr));
  return {now - 3600, now + static_cast<std::int64_t>(days) * 86400};
}

Credentials make_ca(const std::string& subject, const Validity& v) {
  Own<EVP_PKEY> key = new_key();
  return make_certificate(subject, v, key.get(), nullptr, key.get(), true);
}

Credentials issue_identity(const Credentials& ca, const std::string& subject, const Validity& v) {
  Own<X509> ca_cert = read_cert(ca.cert_pem, "CA");
  Own<EVP_PKEY> ca_key = read_key(ca.key_pem);
  Own<EVP_PKEY> key = new_key();
  return make_certificate(subject, v, key.get(), ca_cert.get(), ca_key.get(), false);
}

std::string subject_of(const std::string& cert_pem) {
  Own<X509> c = read_cert(cert_pem, "identity");
  return rfc2253(X509_get_subject_name(c.get()));
}

Validity validity_of(const std::string& cert_pem) {
  Own<X509> c = read_cert(cert_pem, "identity");
  return {seconds_of(X509_get0_notBefore(c.get())), seconds_of(X509_get0_notAfter(c.get()))};
}

std::string verify_certificate(const std::string& cert_pem, const std::string& ca_cert_pem, std::int64_t now_s) {
  try {
    Own<X509> cert = read_cert(cert_pem, "identity");
    Own<X509> ca = read_cert(ca_cert_pem, "CA");
    Own<X509_STORE> store(check(X509_STORE_new(), "X509_STORE_new"));
    check(X509_STORE_add_cert(store.get(), ca.get()), "X509_STORE_add_cert");
    Own<X509_STORE_CTX> ctx(check(X509_STORE_CTX_new(), "X509_STORE_CTX_new"));
    check(X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr), "X509_STORE_CTX_init");
    X509_STORE_CTX_set_time(ctx.get(), 0, static_cast<time_t>(now_s));
    if (X509_verify_cert(ctx.get()) == 1) return "";
    return X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get()));
  } catch (const SecurityError& e) {
    return e.what();
  }
}

bool key_matches_certificate(const std::string& key_pem, const std::string& cert_pem) {
  try {
    Own<X509> cert = read_cert(cert_pem, "identity");
    Own<EVP_PKEY> key = read_key(key_pem);
    return X509_check_private_key(cert.get(), key.get()) == 1;
  } catch (const SecurityError&) {
    return false;
  }
}

std::string smime_sign(const std::string& document, const Credentials& signer) {
  Own<X509> cert = read_cert(signer.cert_pem, "signer");
  Own<EVP_PKEY> key = read_key(signer.key_pem);
  const int flags = PKCS7_DETACHED | PKCS7_TEXT;
  Own<BIO> in = memory(document);
  Own<PKCS7> p7(check(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags), "signing a document (PKCS7_sign)"));
  Own<BIO> content = memory(document);  // the detached content is written again beside its signature
  Own<BIO> out(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(SMIME_write_PKCS7(out.get(), p7.get(), content.get(), flags), "SMIME_write_PKCS7");
  return text_of(out.get());
}

std::string smime_verify(const std::string& smime, const std::string& ca_cert_pem) {
  Own<BIO> in = memory(smime);
  BIO* content_raw = nullptr;
  Own<PKCS7> p7(check(SMIME_read_PKCS7(in.get(), &content_raw), "reading an S/MIME document"));
  Own<BIO> content(content_raw);
  Own<X509> ca = read_cert(ca_cert_pem, "permissions CA");
  Own<X509_STORE> store(check(X509_STORE_new(), "X509_STORE_new"));
  check(X509_STORE_add_cert(store.get(), ca.get()), "X509_STORE_add_cert");
  Own<BIO> out(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT), "verifying an S/MIME signature");
  return text_of(out.get());
}

}  // namespace duet::security
