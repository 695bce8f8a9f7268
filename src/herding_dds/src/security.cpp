#include "herding_dds/security.hpp"

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

namespace herding_dds {
namespace {
std::string plugin(const char* name) {
  const char* dir = std::getenv("HERDING_DDS_SECURITY_PLUGINS");
  return std::string(dir && *dir ? dir : HERDING_DDS_SECURITY_PLUGIN_DIR) + "/libdds_security_" +
         name + ".so";
}
std::string file_uri(const std::string& path) { return "file:" + path; }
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
      throw std::runtime_error("DDS Security (" + std::string(kSecurityDirEnv) + "=" + f.dir +
                               ", " + kIdentityEnv + "=" + f.identity + "): cannot read " + p +
                               " (make the files with tools/make-security)");
    }
  }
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
