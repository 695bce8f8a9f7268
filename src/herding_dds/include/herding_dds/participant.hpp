#pragma once
#include <dds/dds.h>

#include <memory>
#include <optional>

#include "herding_dds/entity.hpp"
#include "herding_dds/security.hpp"

namespace herding_dds {

// A domain participant. Unless CYCLONEDDS_URI is set, the domain is first created with the
// built-in localhost configuration (dds_create_domain), so no default multicast ever happens.
class Participant {
 public:
  // `domain_id` defaults to ROS_DOMAIN_ID (see domain_config.hpp). `security`: the DDS
  // Security identity to present; default: the environment's (security.hpp), if any.
  explicit Participant(std::optional<dds_domainid_t> domain_id = std::nullopt,
                       std::optional<SecurityFiles> security = std::nullopt);

  dds_entity_t handle() const { return participant_.handle(); }
  dds_domainid_t domain_id() const { return domain_id_; }
  // The identity it presents; nullopt on an unsecured bus.
  const std::optional<SecurityFiles>& security() const { return security_; }

 private:
  std::shared_ptr<Entity> domain_;  // shared by every participant of this process and domain
  Entity participant_;
  dds_domainid_t domain_id_;
  std::optional<SecurityFiles> security_;
};

}  // namespace herding_dds
