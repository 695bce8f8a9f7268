// A rogue participant for the attack tests (test_attacks.cpp, docs/reliability.md): joins the
// domain of a running episode with the project's IDL, learns the world's session and tick
// from its WorldStates (what anyone on an unsecured bus can read) and forges one kind of
// sample until SIGTERM:
//   world-state     WorldStates of that session, every sheep drawn at the zone centre
//   nan             WorldStates of that session with NaN poses
//   cmd             VelocityCommands for robot --robot (full speed ahead) for each tick
//   signal          ImmuneSignals as dog --robot (both levels), for each tick
//   unknown-sender  ImmuneSignals from sender 99
//   control         WorldControl: fail robot --robot, despawn every sheep, spawn a robot 77
//                   and 3000 phantom sheep
// It prints "attacking" once its first forgery is out, so a test knows the attack is on.
// It makes only the writer its mode needs (an identity of the secured bus may have no other),
// in the default partition and, with --partition P, in P too: a rogue with a valid key of
// one robot (HERDING_DDS_IDENTITY=dog_2) publishes where that key allows, as dog_2 does.
// --lease-s offers an automatic liveliness lease as the agents' writers do: without one its
// writers do not match the dogs' signal readers (they request a lease), only the recorder's.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/shutdown.hpp"
#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"

namespace hm = herding_msgs;
using herding_dds::QosProfile;

namespace {

struct Seen {
  bool any = false;
  std::uint64_t tick = 0;
  std::uint32_t session = 0;
  std::vector<hm::RobotState> robots;
};

class Rogue {
 public:
  Rogue(const herding_dds::Participant& p, const std::string& mode, std::uint32_t robot,
        double zone_x, double zone_y, const std::string& partition, double lease_s)
      : robot_(robot),
        zone_x_(zone_x),
        zone_y_(zone_y),
        states_in_(p, hm::topics::kWorldState, QosProfile::kState) {
    std::vector<std::string> parts;
    if (!partition.empty()) parts = {"", partition};
    herding_dds::QosOptions o;
    o.liveliness_lease_s = lease_s;
    if (mode == "world-state" || mode == "nan") {
      states_ = std::make_unique<herding_dds::Writer<hm::WorldState>>(
          p, hm::topics::kWorldState, QosProfile::kState, o, herding_dds::WriterCallbacks{},
          herding_dds::Batching::kOff, parts);
    } else if (mode == "cmd") {
      commands_ = std::make_unique<herding_dds::Writer<hm::VelocityCommand>>(
          p, hm::topics::kVelocityCommand, QosProfile::kCommands, o, herding_dds::WriterCallbacks{},
          herding_dds::Batching::kOff, parts);
    } else if (mode == "signal" || mode == "unknown-sender") {
      signals_ = std::make_unique<herding_dds::Writer<hm::ImmuneSignal>>(
          p, hm::topics::kImmuneSignal, QosProfile::kSignals, o, herding_dds::WriterCallbacks{},
          herding_dds::Batching::kOff, parts);
    } else {
      controls_ = std::make_unique<herding_dds::Writer<hm::WorldControl>>(
          p, hm::topics::kWorldControl, QosProfile::kEvents, o, herding_dds::WriterCallbacks{},
          herding_dds::Batching::kOff, parts);
    }
  }

  // Reads what the world published since the last call; true once a state has been seen.
  bool observe() {
    states_in_.take([&](const hm::WorldState& w, const dds_sample_info_t& info) {
      if (!info.valid_data || w.session_id == 0) return;
      if (seen_.any && w.tick <= seen_.tick) return;  // ours come back too
      seen_.any = true;
      seen_.tick = w.tick;
      seen_.session = w.session_id;
      seen_.robots.assign(w.robots._buffer, w.robots._buffer + w.robots._length);
    });
    return seen_.any;
  }
  std::uint64_t tick() const { return seen_.tick; }

  void forge_state(bool nan) {
    std::vector<hm::RobotState> robots = seen_.robots;
    for (auto& r : robots) {
      if (nan) {
        r.x = r.y = r.yaw = std::numeric_limits<double>::quiet_NaN();
      } else if (r.role == hm::kRoleSheep) {
        r.x = zone_x_;
        r.y = zone_y_;
      }
    }
    hm::WorldState w{};
    w.tick = seen_.tick + 1;
    w.stamp = hm::to_time(0.02 * static_cast<double>(w.tick));
    w.session_id = seen_.session;
    w.robots = herding_dds::borrow_sequence<hm::RobotStateSeq>(robots);
    states_->write(w);
  }

  void forge_command() {
    for (std::uint64_t t : {seen_.tick, seen_.tick + 1}) {
      hm::VelocityCommand c{};
      c.robot_id = robot_;
      c.tick = t;
      c.linear = 0.5;
      commands_->write(c);
    }
  }

  void forge_signal(std::uint32_t sender) {
    std::vector<std::int32_t> ids;
    std::vector<double> ones;
    for (const auto& r : seen_.robots) {
      if (r.role == hm::kRoleSheep) ids.push_back(static_cast<std::int32_t>(r.robot_id));
    }
    ones.assign(ids.size(), 1.0);
    std::vector<std::int32_t> motions = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    std::vector<double> motion_ones(motions.size(), 1.0);
    for (std::uint8_t level : {hm::kLevelAllocation, hm::kLevelMotion}) {
      const bool motion = level == hm::kLevelMotion;
      hm::ImmuneSignal s{};
      s.sender = sender;
      s.level = level;
      s.tick = seen_.tick;
      s.target_sheep_id = ids.empty() ? 0 : static_cast<std::uint32_t>(ids.back());
      auto& a = motion ? motions : ids;
      auto& v = motion ? motion_ones : ones;
      s.antibody_ids = herding_dds::borrow_sequence<hm::Int32Seq>(a);
      s.affinities = herding_dds::borrow_sequence<hm::DoubleSeq>(v);
      s.concentrations = herding_dds::borrow_sequence<hm::DoubleSeq>(v);
      s.chosen_antibody = a.empty() ? -1 : a.back();
      signals_->write(s);
    }
  }

  void forge_controls() {
    auto send = [&](std::uint8_t action, std::uint32_t id, std::uint8_t role) {
      hm::WorldControl c{};
      c.tick = 0;  // applied at once
      c.action = action;
      c.robot_id = id;
      c.role = role;
      c.x = zone_x_;
      c.y = zone_y_;
      controls_->write(c);
    };
    send(hm::control::kFail, robot_, hm::kRoleDog);
    for (const auto& r : seen_.robots) {
      if (r.role == hm::kRoleSheep) send(hm::control::kDespawn, r.robot_id, hm::kRoleSheep);
    }
    send(hm::control::kSpawn, 77, hm::kRoleDog);
    for (std::uint32_t i = 0; i < 3000; ++i) send(hm::control::kSpawn, 1000 + i, hm::kRoleSheep);
  }

 private:
  std::uint32_t robot_;
  double zone_x_, zone_y_;
  Seen seen_;
  herding_dds::Reader<hm::WorldState> states_in_;
  std::unique_ptr<herding_dds::Writer<hm::WorldState>> states_;
  std::unique_ptr<herding_dds::Writer<hm::VelocityCommand>> commands_;
  std::unique_ptr<herding_dds::Writer<hm::ImmuneSignal>> signals_;
  std::unique_ptr<herding_dds::Writer<hm::WorldControl>> controls_;
};

}  // namespace

static int run_main(int argc, char** argv) {
  herding_dds::ShutdownSignal shutdown;
  CLI::App app{"rogue_peer: forges herding samples on the domain (attack tests only)"};
  std::string mode;
  std::uint32_t robot = 1;
  double zone_x = 0.5, zone_y = 0.3;
  app.add_option("mode", mode, "what to forge")
      ->required()
      ->check(CLI::IsMember({"world-state", "nan", "cmd", "signal", "unknown-sender", "control"}));
  app.add_option("--robot", robot, "robot to command, dog to impersonate, or robot to fail");
  app.add_option("--zone-x", zone_x, "safety zone centre x (m)");
  app.add_option("--zone-y", zone_y, "safety zone centre y (m)");
  std::string partition;
  double lease_s = -1.0;
  app.add_option("--lease-s", lease_s, "offer this liveliness lease (s), as an agent does");
  app.add_option("--partition", partition,
                 "publish in this partition too (the identity's, e.g. dog_2)");
  std::uint64_t from_tick = 0;
  app.add_option("--from-tick", from_tick,
                 "join the episode under way: forge from this world tick on (0: at once)");
  CLI11_PARSE(app, argc, argv);
  try {
    herding_dds::Participant participant;
    Rogue rogue(participant, mode, robot, zone_x, zone_y, partition, lease_s);
    bool announced = false;
    auto last_controls = std::chrono::steady_clock::now() - std::chrono::seconds(10);
    while (!shutdown.requested()) {
      if (rogue.observe() && rogue.tick() >= from_tick) {
        if (mode == "world-state" || mode == "nan") {
          rogue.forge_state(mode == "nan");
        } else if (mode == "cmd") {
          rogue.forge_command();
        } else if (mode == "signal") {
          rogue.forge_signal(robot);
        } else if (mode == "unknown-sender") {
          rogue.forge_signal(99);
        } else if (std::chrono::steady_clock::now() - last_controls > std::chrono::seconds(1)) {
          rogue.forge_controls();
          last_controls = std::chrono::steady_clock::now();
        }
        if (!announced) {
          std::printf("attacking\n");
          std::fflush(stdout);
          announced = true;
        }
      }
      // A rogue, not a test: it polls at about a lockstep round's pace.
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rogue_peer: %s\n", e.what());
    return 1;
  }
  return 0;
}

// main() reports what escapes the command-line set-up instead of std::terminate.
int main(int argc, char** argv) {
  try {
    return run_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rogue_peer: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "rogue_peer: unknown error\n");
  }
  return 4;
}
