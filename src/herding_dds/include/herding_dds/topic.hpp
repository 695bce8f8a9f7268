#pragma once
#include <dds/dds.h>

#include <string>

#include "herding_dds/entity.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/qos.hpp"
#include "herding_dds/type_support.hpp"

namespace herding_dds {

// A typed topic. Names follow ROS 2's rmw_cyclonedds convention ("rt/" + ROS topic name).
template <typename T>
class Topic {
 public:
  Topic(const Participant& participant, const std::string& name, const Qos& qos) : name_(name) {
    const dds_entity_t t = dds_create_topic(participant.handle(), TypeSupport<T>::descriptor(),
                                            name.c_str(), qos.get(), nullptr);
    check(t, ("dds_create_topic(" + name + ")").c_str());
    topic_ = Entity(t);
  }
  dds_entity_t handle() const { return topic_.handle(); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Entity topic_;
};

}  // namespace herding_dds
