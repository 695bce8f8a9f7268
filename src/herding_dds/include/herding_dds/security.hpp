// DDS Security (authentication, access control, encryption: Cyclone's plugins in Debian's
// libddsc0debian) for every participant of a process, from two environment variables:
// HERDING_DDS_SECURITY, the folder tools/make-security wrote (ca.pem, governance.p7s and
// one folder per identity), and HERDING_DDS_IDENTITY, the identity this process presents
// (world, runner, dog_1, sheep, ...). Unset: an unsecured participant. experiment_runner
// sets both for every child (docs/reliability.md).
#pragma once

#include <dds/dds.h>

#include <optional>
#include <string>

namespace herding_dds {

inline constexpr const char* kSecurityDirEnv = "HERDING_DDS_SECURITY";
inline constexpr const char* kIdentityEnv = "HERDING_DDS_IDENTITY";

struct SecurityFiles {
  std::string dir;       // ca.pem, governance.p7s
  std::string identity;  // <dir>/<identity>/{cert.pem,key.pem,permissions.p7s}
};

// From the environment; nullopt when HERDING_DDS_SECURITY is unset or empty. Throws
// std::runtime_error naming the variable and the file when the identity or a file is missing.
std::optional<SecurityFiles> security_from_environment();
// Checks that every file of `files` exists; throws std::runtime_error naming the first missing.
void check_security_files(const SecurityFiles& files);
// Sets the dds.sec.* properties of `qos` for `files`, and the CA's revocation list when the
// folder has one (crl.pem, make-security --revoke).
void apply_security(dds_qos_t* qos, const SecurityFiles& files);

}  // namespace herding_dds
