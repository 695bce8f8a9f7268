#include "robot_bridge/ros2_fleet.hpp"

#include <array>

#include "herding_dds/error.hpp"
#include "herding_dds/qos.hpp"
#include "herding_dds/topic.hpp"
#include "herding_dds/writer.hpp"
#include "robot_bridge/ros2_types.hpp"

namespace robot_bridge {

namespace {

// A best-effort, keep-last-1 reader (herding_dds' profiles are all reliable).
template <typename T>
class BestEffortReader {
 public:
  BestEffortReader(const herding_dds::Participant& participant, const std::string& topic_name)
      : topic_(participant, topic_name, herding_dds::Qos(herding_dds::QosProfile::kState)) {
    std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> qos(dds_create_qos(), dds_delete_qos);
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
    const dds_entity_t r =
        dds_create_reader(participant.handle(), topic_.handle(), qos.get(), nullptr);
    herding_dds::check(r, ("dds_create_reader(" + topic_name + ")").c_str());
    reader_ = herding_dds::Entity(r);
  }
  template <typename Visitor>
  std::size_t take(Visitor&& visit) {
    constexpr std::size_t kBatch = 8;
    std::size_t total = 0;
    for (;;) {
      std::array<void*, kBatch> samples{};
      std::array<dds_sample_info_t, kBatch> infos;
      const dds_return_t n = herding_dds::check(
          dds_take(reader_.handle(), samples.data(), infos.data(), kBatch, kBatch), "dds_take");
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          visit(*static_cast<const T*>(samples[i]));
          ++total;
        }
      }
      if (n > 0) dds_return_loan(reader_.handle(), samples.data(), n);
      if (static_cast<std::size_t>(n) < kBatch) return total;
    }
  }
  dds_entity_t handle() const { return reader_.handle(); }

 private:
  herding_dds::Topic<T> topic_;
  herding_dds::Entity reader_;
};

}  // namespace

struct Ros2Fleet::Robot {
  std::uint32_t id;
  PoseSource source;
  std::unique_ptr<BestEffortReader<Odometry>> odom;
  std::unique_ptr<BestEffortReader<PoseStamped>> pose;
  std::unique_ptr<herding_dds::Writer<Twist>> cmd_vel;
};

Ros2Fleet::Ros2Fleet(const herding_dds::Participant& participant,
                     const std::vector<RobotConfig>& robots) {
  for (const RobotConfig& rc : robots) {
    if (rc.transport != Transport::kRos2) continue;
    auto r = std::make_unique<Robot>();
    r->id = rc.id;
    r->source = rc.pose_source;
    if (rc.pose_source == PoseSource::kOdometry) {
      r->odom = std::make_unique<BestEffortReader<Odometry>>(participant,
                                                             ros2_topic(rc.ros_namespace, "odom"));
    } else {
      r->pose = std::make_unique<BestEffortReader<PoseStamped>>(
          participant, ros2_topic(rc.ros_namespace, "pose"));
    }
    r->cmd_vel = std::make_unique<herding_dds::Writer<Twist>>(
        participant, ros2_topic(rc.ros_namespace, "cmd_vel"), herding_dds::QosProfile::kCommands);
    robots_.push_back(std::move(r));
  }
}

Ros2Fleet::~Ros2Fleet() = default;

std::size_t Ros2Fleet::size() const { return robots_.size(); }

void Ros2Fleet::attach(herding_dds::WaitSet* waitset, dds_attach_t token) {
  for (const auto& r : robots_) {
    waitset->attach_reader(r->odom ? r->odom->handle() : r->pose->handle(), token);
  }
}

std::size_t Ros2Fleet::take(const std::function<void(const Ros2Measurement&)>& visit) {
  std::size_t n = 0;
  for (const auto& r : robots_) {
    if (r->odom) {
      n += r->odom->take([&](const Odometry& o) {
        Ros2Measurement m;
        m.robot_id = r->id;
        const auto& p = o.pose.pose;
        m.x_m = p.position.x;
        m.y_m = p.position.y;
        m.yaw_rad = yaw_of(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
        m.linear_mps = o.twist.twist.linear.x;
        m.angular_radps = o.twist.twist.angular.z;
        visit(m);
      });
    } else {
      n += r->pose->take([&](const PoseStamped& s) {
        Ros2Measurement m;
        m.robot_id = r->id;
        m.x_m = s.pose.position.x;
        m.y_m = s.pose.position.y;
        m.yaw_rad = yaw_of(s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z,
                           s.pose.orientation.w);
        visit(m);
      });
    }
  }
  return n;
}

bool Ros2Fleet::send(std::uint32_t robot_id, double linear_mps, double angular_radps) {
  for (const auto& r : robots_) {
    if (r->id != robot_id) continue;
    Twist t{};
    t.linear.x = linear_mps;
    t.angular.z = angular_radps;
    r->cmd_vel->write(t);
    return true;
  }
  return false;
}

}  // namespace robot_bridge
