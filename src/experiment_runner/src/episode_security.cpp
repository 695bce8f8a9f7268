#include "episode_security.hpp"

#include <vector>

#include "herding_dds/credentials.hpp"

namespace experiment_runner {

std::string default_security_dir() { return herding_dds::default_security_dir(); }

std::string prepare_security(const SecurityChoice& choice, const Scenario& s) {
  if (choice.insecure) return {};
  const std::string dir = herding_dds::security_dir_or_default(choice.dir);
  std::vector<std::string> identities = {"world", "runner", "sheep", "operator"};
  std::vector<std::uint32_t> dogs;
  for (const auto* d : s.dogs_list()) {
    identities.push_back("dog_" + std::to_string(d->id));
    dogs.push_back(d->id);
  }
  herding_dds::ensure_identities(dir, identities, dogs);
  return dir;
}

}  // namespace experiment_runner
