// SPDX-License-Identifier: Apache-2.0
#include "duet/security/keystore.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fstream>
#include <sstream>

namespace duet::security {
namespace fs = std::filesystem;
namespace {

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  DUET_THROW_UNLESS(SecurityError, f.good(), p.string(), ": cannot read (run `duet keys init` / `duet keys issue`)");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Written beside and renamed over: a reader never sees half a key. Keys are 0600 from their creation on: the file
// is made new here with that mode (a stale or planted .tmp is removed, never reused — whoever opened it before keeps
// reading only what it held), not made with the umask's mode and narrowed afterwards.
void write(const fs::path& p, const std::string& text, bool secret) {
  fs::create_directories(p.parent_path());
  const fs::path tmp = p.string() + ".tmp";
  DUET_THROW_UNLESS(SecurityError, ::unlink(tmp.c_str()) == 0 || errno == ENOENT, tmp.string(), ": cannot remove: ", std::strerror(errno));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, secret ? 0600 : 0644);
  DUET_THROW_UNLESS(SecurityError, fd >= 0, tmp.string(), ": cannot create: ", std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw SecurityError(tmp.string() + ": write failed: " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  DUET_THROW_UNLESS(SecurityError, ::fsync(fd) == 0 && ::close(fd) == 0, tmp.string(), ": write failed: ", std::strerror(errno));
  fs::rename(tmp, p);
}

const fs::path kCaCert = fs::path("public") / "ca.cert.pem";
const fs::path kCaKey = fs::path("private") / "ca.key.pem";

}  // namespace

void Keystore::init(int days) {
  DUET_THROW_UNLESS(SecurityError, !fs::exists(root_ / kCaKey) && !fs::exists(root_ / kCaCert), (root_ / kCaCert).string(),
                    ": the keystore has a CA already (a new one would invalidate every identity it issued)");
  const Credentials ca = make_ca("CN=Duet CA,O=duet", validity_from_now(days));
  fs::create_directories(root_ / "private");
  fs::permissions(root_ / "private", fs::perms::owner_all, fs::perm_options::replace);
  write(root_ / kCaKey, ca.key_pem, true);
  write(root_ / kCaCert, ca.cert_pem, false);
}

Credentials Keystore::ca() const { return {read(root_ / kCaKey), read(root_ / kCaCert)}; }

std::string Keystore::ca_certificate() const { return read(root_ / kCaCert); }

std::vector<fs::path> Keystore::issue(const std::string& group, const std::vector<int>& domains, std::vector<Grant> grants,
                                      int days) {
  DUET_THROW_UNLESS(SecurityError, !group.empty() && group.find('/') == std::string::npos && group != "." && group != "..",
                    "group '", group, "': expected a plain name");
  const Credentials ca = this->ca();
  const Validity v = validity_from_now(days);
  const std::string governance = smime_sign(governance_xml(domains), ca);
  std::vector<fs::path> dirs;
  for (Grant& g : grants) {
    DUET_THROW_UNLESS(SecurityError, !g.name.empty() && g.name.find('/') == std::string::npos, "identity '", g.name,
                      "': expected a plain name");
    g.subject = "CN=" + g.name + ",OU=" + group + ",O=duet";
    const Credentials id = issue_identity(ca, g.subject, v);
    const std::string permissions = permissions_xml(g, domains, v);
    const EnclaveFiles f = enclave_files(enclave(group, g.name));
    write(f.private_key, id.key_pem, true);
    write(f.certificate, id.cert_pem, false);
    write(f.identity_ca, ca.cert_pem, false);
    write(f.permissions_ca, ca.cert_pem, false);
    write(f.governance, governance, false);
    write(f.permissions, smime_sign(permissions, ca), false);
    write(enclave(group, g.name) / "permissions.xml", permissions, false);  // for people to read; DDS reads the .p7s
    dirs.push_back(enclave(group, g.name));
  }
  return dirs;
}

EnclaveFiles enclave_files(const fs::path& dir) {
  return {dir / "identity_ca.cert.pem", dir / "cert.pem",       dir / "key.pem",
          dir / "permissions_ca.cert.pem", dir / "governance.p7s", dir / "permissions.p7s"};
}

std::string check_enclave(const fs::path& dir, std::int64_t now_s, int domain, const std::string& trusted_ca_pem) {
  const EnclaveFiles f = enclave_files(dir);
  for (const fs::path& p : {f.identity_ca, f.certificate, f.private_key, f.permissions_ca, f.governance, f.permissions})
    if (!fs::is_regular_file(p)) return p.string() + ": missing (run `duet keys issue`)";
  try {
    if (!trusted_ca_pem.empty())
      for (const fs::path& p : {f.identity_ca, f.permissions_ca})
        if (read(p) != trusted_ca_pem) return p.string() + ": not the keystore's CA (an enclave issued by another keystore)";
    if (!key_matches_certificate(read(f.private_key), read(f.certificate)))
      return f.private_key.string() + ": not the private key of " + f.certificate.filename().string() + " (a key of another enclave?)";
    if (const std::string why = verify_certificate(read(f.certificate), read(f.identity_ca), now_s); !why.empty())
      return f.certificate.string() + ": " + why;
    const std::string ca = read(f.permissions_ca);
    const std::string governance = smime_verify(read(f.governance), ca);
    const std::string permissions = smime_verify(read(f.permissions), ca);
    const std::string id = "<id>" + std::to_string(domain) + "</id>";
    if (domain >= 0 && governance.find(id) == std::string::npos)
      return f.governance.string() + ": does not cover DDS domain " + std::to_string(domain);
    if (domain >= 0 && permissions.find(id) == std::string::npos)
      return f.permissions.string() + ": does not cover DDS domain " + std::to_string(domain);
    const std::string subject = subject_of(read(f.certificate));
    if (permissions.find("<subject_name>" + subject + "</subject_name>") == std::string::npos)
      return f.permissions.string() + ": does not name the certificate's subject " + subject;
  } catch (const SecurityError& e) {
    return dir.string() + ": " + e.what();
  }
  return "";
}

}  // namespace duet::security
