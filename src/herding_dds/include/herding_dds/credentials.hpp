// The DDS Security credentials every herding program presents by default (docs/reliability.md):
// the folder is $HERDING_DDS_SECURITY, else the user's cache ($XDG_CACHE_HOME or ~/.cache,
// then /herding/dds-security); identities it lacks are made there on first use by herding_dds'
// make-security (openssl), under a lock on DIR/.lock, so processes started together make them
// once. experiment_runner, robot_bridge and hand-started agents all resolve them here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "herding_dds/security.hpp"

namespace herding_dds {

// $XDG_CACHE_HOME/herding/dds-security, else ~/.cache/..., else /tmp/herding-<uid>/...
std::string default_security_dir();
// `explicit_dir` when not empty, else $HERDING_DDS_SECURITY, else default_security_dir();
// absolute and normalised.
std::string security_dir_or_default(const std::string& explicit_dir);

// Makes sure `dir` holds every one of `identities` (with the CA and governance), running
// make-security DIR [--dogs <dog_ids>] when one is missing. Throws std::runtime_error naming
// the folder and quoting make-security's log when that fails.
void ensure_identities(const std::string& dir, const std::vector<std::string>& identities,
                       const std::vector<std::uint32_t>& dog_ids);

// How a program started by hand joins the bus.
struct ProgramSecurity {
  std::string program;   // for messages: "robot_bridge", "dog_agent", ...
  std::string identity;  // presented unless the environment names one (world, dog_3, ...)
  std::vector<std::uint32_t> dog_ids;  // dogs make-security makes with it (dog_<id>)
  bool insecure = false;               // --insecure
  std::string insecure_risk;           // what anyone on the network can then do, for the warning
};

// Unless `s.insecure`: the credentials of the default folder (made on first use), and
// HERDING_DDS_SECURITY / HERDING_DDS_IDENTITY set for this process, so every participant it
// creates presents them, as experiment_runner sets them for its children (an identity the
// environment already names is kept). With `s.insecure`: both variables unset, a warning
// naming `s.insecure_risk` on stderr, and nullopt. Call before any participant or thread.
std::optional<SecurityFiles> secure_this_program(const ProgramSecurity& s);

}  // namespace herding_dds
