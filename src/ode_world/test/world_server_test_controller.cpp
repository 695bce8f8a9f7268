// Test controller process: answers every WorldState tick for one robot with a fixed command,
// with a 0.5 s liveliness lease, until killed. Usage: world_server_test_controller ROBOT_ID
#include <cstdio>
#include <cstdlib>

#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: world_server_test_controller ROBOT_ID\n");
    return 2;
  }
  const auto id = static_cast<std::uint32_t>(std::atoi(argv[1]));
  try {
    herding_dds::Participant p;
    herding_dds::QosOptions lease;
    lease.liveliness_lease_s = 0.5;
    herding_dds::Reader<herding_msgs::WorldState> states(p, herding_msgs::topics::kWorldState,
                                                         herding_dds::QosProfile::kState);
    herding_dds::Writer<herding_msgs::VelocityCommand> commands(
        p, herding_msgs::topics::kVelocityCommand, herding_dds::QosProfile::kCommands, lease);
    herding_dds::WaitSet ws(p);
    ws.attach_reader(states.handle(), 1);
    for (;;) {
      ws.wait(1.0);
      states.take_valid([&](const herding_msgs::WorldState& s) {
        commands.write(herding_msgs::VelocityCommand{id, s.tick, 0.1, 0.0});
      });
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "world_server_test_controller: %s\n", e.what());
    return 1;
  }
}
