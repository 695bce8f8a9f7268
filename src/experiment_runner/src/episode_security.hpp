// Where a DDS episode's security credentials come from (docs/reliability.md). Every episode
// experiment_runner starts runs on the secured bus unless the user says --insecure: the folder
// is --secure DIR, else $HERDING_DDS_SECURITY, else the user's cache
// ($XDG_CACHE_HOME or ~/.cache, /herding/dds-security). Identities the scenario needs and the
// folder lacks are made there first by herding_dds' make-security (openssl), under a lock, so
// parallel batch episodes make them once (herding_dds/credentials.hpp, shared with the
// programs started by hand).
#pragma once

#include <string>

#include "herding_scenario/scenario.hpp"

namespace experiment_runner {

// The runner speaks the scenario library's vocabulary: Scenario, EpisodePlan, Placement, ...
using namespace herding_scenario;  // NOLINT(google-build-using-namespace)

struct SecurityChoice {
  bool insecure = false;  // --insecure: an unsecured bus, as before DDS Security
  std::string dir;        // --secure DIR; empty: the environment's or the cache
};

// The credentials folder for `scenario`'s episodes, its identities complete (world, runner,
// sheep, operator, dog_<id> for every dog), or "" when insecure. Throws std::runtime_error
// saying what failed (no openssl, a folder that cannot be written, make-security's message).
std::string prepare_security(const SecurityChoice& choice, const Scenario& scenario);

// The folder prepare_security uses without --secure.
std::string default_security_dir();

}  // namespace experiment_runner
