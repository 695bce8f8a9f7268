#include "herding_dds/participant.hpp"

#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "herding_dds/domain_config.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/security.hpp"

namespace herding_dds {
namespace {

// One domain entity per id and process, alive while any participant of ours uses it.
std::shared_ptr<Entity> acquire_domain(dds_domainid_t id) {
  static std::mutex mutex;
  static std::map<dds_domainid_t, std::weak_ptr<Entity>> domains;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto existing = domains[id].lock()) return existing;
  const std::string xml = localhost_config_xml(heartbeat_ms_from_environment());
  const dds_entity_t domain = dds_create_domain(id, xml.c_str());
  if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
    return nullptr;  // created by someone else in this process (e.g. Cyclone's own default)
  }
  check(domain,
        ("dds_create_domain(" + std::to_string(id) + ", built-in localhost config)").c_str());
  auto owned = std::make_shared<Entity>(domain);
  domains[id] = owned;
  return owned;
}

}  // namespace

Participant::Participant(std::optional<dds_domainid_t> domain_id,
                         std::optional<SecurityFiles> explicit_security)
    : domain_id_(domain_id ? *domain_id : domain_id_from_environment()) {
  if (!user_config_present()) domain_ = acquire_domain(domain_id_);
  // Secured when the environment names credentials (security.hpp): then every participant
  // of the process presents that identity, and one that cannot is an error, not a fallback.
  const auto security = explicit_security ? explicit_security : security_from_environment();
  if (explicit_security) check_security_files(*explicit_security);
  std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> qos(dds_create_qos(), dds_delete_qos);
  if (security) apply_security(qos.get(), *security);
  const dds_entity_t p = dds_create_participant(domain_id_, qos.get(), nullptr);
  if (p < 0) {
    std::string what = "dds_create_participant(domain " + std::to_string(domain_id_) + ")";
    if (user_config_present()) {
      what += " with CYCLONEDDS_URI='" + std::string(std::getenv("CYCLONEDDS_URI")) +
              "' (Cyclone rejected that configuration; unset CYCLONEDDS_URI to use the "
              "built-in localhost one)";
    }
    if (security) {
      what += " with DDS Security identity '" + security->identity + "' of " + security->dir +
              " (Cyclone refused the credentials: see its log, or remake them with "
              "tools/make-security)";
    }
    throw DdsError(what, p);
  }
  participant_ = Entity(p);
  security_ = security;
}

}  // namespace herding_dds
