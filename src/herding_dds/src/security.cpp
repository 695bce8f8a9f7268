#include "herding_dds/security.hpp"

#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

namespace herding_dds {
namespace {
std::string plugin(const char* name) {
  const char* dir = std::getenv("HERDING_DDS_SECURITY_PLUGINS");
  return std::string(dir && *dir ? dir : HERDING_DDS_SECURITY_PLUGIN_DIR) + "/libdds_security_" +
         name + ".so";
}
std::string file_uri(const std::string& path) { return "file:" + path; }

std::string where(const SecurityFiles& f) {
  return "DDS Security (" + std::string(kSecurityDirEnv) + "=" + f.dir + ", " + kIdentityEnv + "=" +
         f.identity + "): ";
}

std::string printed(const ASN1_TIME* t) {
  std::unique_ptr<BIO, int (*)(BIO*)> bio(BIO_new(BIO_s_mem()), BIO_free);
  if (!bio || ASN1_TIME_print(bio.get(), t) != 1) return "?";
  char* text = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &text);
  return std::string(text, static_cast<std::size_t>(n));
}

// Peers refuse a certificate outside its validity, and Cyclone's own error does not say why:
// say it here, naming the file and the date.
void check_certificate_validity(const SecurityFiles& f, const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "r"), std::fclose);
  X509* cert = file ? PEM_read_X509(file.get(), nullptr, nullptr, nullptr) : nullptr;
  if (!cert) throw std::runtime_error(where(f) + path + " is not a PEM certificate");
  std::unique_ptr<X509, void (*)(X509*)> owned(cert, X509_free);
  const ASN1_TIME* not_after = X509_get0_notAfter(cert);
  const ASN1_TIME* not_before = X509_get0_notBefore(cert);
  if (X509_cmp_current_time(not_after) < 0) {
    throw std::runtime_error(where(f) + "the certificate " + path + " expired on " +
                             printed(not_after) + "; peers refuse it (renew: tools/make-security " +
                             f.dir + " --renew, docs/reliability.md)");
  }
  if (X509_cmp_current_time(not_before) > 0) {
    throw std::runtime_error(where(f) + "the certificate " + path + " is valid only from " +
                             printed(not_before) + " (is this machine's clock right?)");
  }
}

// The permissions' <validity> (make-security writes UTC as YYYY-MM-DDTHH:MM:SS, which orders
// as text): past not_after every peer's access control refuses the identity.
void check_permissions_validity(const SecurityFiles& f, const std::string& path) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto value = [&](const std::string& tag) -> std::string {
    const std::string open = "<" + tag + ">", close = "</" + tag + ">";
    const std::size_t a = text.find(open);
    if (a == std::string::npos) return {};
    const std::size_t b = text.find(close, a);
    return b == std::string::npos ? std::string()
                                  : text.substr(a + open.size(), b - a - open.size());
  };
  const std::string not_after = value("not_after");
  const std::string not_before = value("not_before");
  char now[32];
  const std::time_t t = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&t, &utc);
  std::strftime(now, sizeof now, "%Y-%m-%dT%H:%M:%S", &utc);
  if (!not_after.empty() && not_after < now) {
    throw std::runtime_error(where(f) + "the permissions " + path + " expired on " + not_after +
                             " UTC; peers refuse them (renew: tools/make-security " + f.dir +
                             " --renew, docs/reliability.md)");
  }
  if (!not_before.empty() && not_before > now) {
    throw std::runtime_error(where(f) + "the permissions " + path + " are valid only from " +
                             not_before + " UTC (is this machine's clock right?)");
  }
}
}  // namespace

std::optional<SecurityFiles> security_from_environment() {
  const char* dir = std::getenv(kSecurityDirEnv);
  if (!dir || !*dir) return std::nullopt;
  const char* identity = std::getenv(kIdentityEnv);
  if (!identity || !*identity) {
    throw std::runtime_error(std::string(kSecurityDirEnv) + " is set but " + kIdentityEnv +
                             " is not: which identity should this process present?");
  }
  SecurityFiles f{dir, identity};
  check_security_files(f);
  return f;
}

void check_security_files(const SecurityFiles& f) {
  const std::string id = f.dir + "/" + f.identity;
  for (const std::string& p :
       {f.dir + "/ca.pem", f.dir + "/governance.p7s", id + "/cert.pem", id + "/key.pem",
        id + "/permissions.p7s", plugin("auth"), plugin("ac"), plugin("crypto")}) {
    if (::access(p.c_str(), R_OK) != 0) {
      throw std::runtime_error(where(f) + "cannot read " + p +
                               " (make the files with tools/make-security)");
    }
  }
  check_certificate_validity(f, id + "/cert.pem");
  check_permissions_validity(f, id + "/permissions.p7s");
}

void apply_security(dds_qos_t* qos, const SecurityFiles& f) {
  const std::string id = f.dir + "/" + f.identity;
  const std::string ca = file_uri(f.dir + "/ca.pem");
  const std::pair<std::string, std::string> props[] = {
      {"dds.sec.auth.library.path", plugin("auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", plugin("crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", plugin("ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", ca},
      {"dds.sec.auth.identity_certificate", file_uri(id + "/cert.pem")},
      {"dds.sec.auth.private_key", file_uri(id + "/key.pem")},
      {"dds.sec.access.permissions_ca", ca},
      {"dds.sec.access.governance", file_uri(f.dir + "/governance.p7s")},
      {"dds.sec.access.permissions", file_uri(id + "/permissions.p7s")},
  };
  for (const auto& [k, v] : props) dds_qset_prop(qos, k.c_str(), v.c_str());
  // The CA's revocation list (make-security --revoke): peers presenting a revoked
  // certificate fail authentication here, whatever permissions they still hold.
  const std::string crl = f.dir + "/crl.pem";
  if (::access(crl.c_str(), R_OK) == 0) {
    dds_qset_prop(qos, "org.eclipse.cyclonedds.sec.auth.crl", file_uri(crl).c_str());
  }
}

}  // namespace herding_dds
