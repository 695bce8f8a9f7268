#include "robot_bridge/ros2_types.hpp"

#include <cmath>

namespace robot_bridge {

std::string ros2_topic(const std::string& ros_namespace, const std::string& name) {
  std::string ns = ros_namespace;
  while (!ns.empty() && ns.front() == '/') ns.erase(0, 1);
  while (!ns.empty() && ns.back() == '/') ns.pop_back();
  return ns.empty() ? "rt/" + name : "rt/" + ns + "/" + name;
}

double yaw_of(double qx, double qy, double qz, double qw) {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

void quaternion_of_yaw(double yaw_rad, double* qx, double* qy, double* qz, double* qw) {
  *qx = 0.0;
  *qy = 0.0;
  *qz = std::sin(0.5 * yaw_rad);
  *qw = std::cos(0.5 * yaw_rad);
}

}  // namespace robot_bridge
