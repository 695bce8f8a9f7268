// Real agent processes against the REAL ode_world executable (ODE physics, MiroSot robots on the
// 2.2 m x 1.8 m field) over DDS on loopback, in lockstep: two dog_agent processes and one
// sheep_agent process. The test watches WorldState and EpisodeEvent itself and judges the
// episode: every sheep inside the safety zone for a hold time, within a sim-time limit.
// Scene (found by trying, 2026-12-12): zone of scenarios/paper_*.yaml, (0.5, 0.3) r 0.25 m; dogs
// at (-0.9, -+0.3) facing +x, the sheep at (-0.5, 0.6) near the top wall. Two dogs hold it from
// sim 3.2 s (210 ticks, ~0.2 s of wall time); with dog 2 killed at 1.0 s the survivor alone holds
// it from ~6 s. The 40 s limit leaves a wide margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include "agents_test_util.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_msgs/msgs.hpp"

using namespace agents_test;
using SteadyClock = std::chrono::steady_clock;

namespace {

constexpr double kLease_s = 0.5;
constexpr double kLeaseMargin_s = 0.5;  // scheduling on 2 shared cores, world poll period

// The safety zone of the world YAML written below (and of scenarios/paper_*.yaml).
constexpr double kZoneX_m = 0.5, kZoneY_m = 0.3, kZoneR_m = 0.25;

const char* kWorldModel = R"(
physics: {rate_hz: 1000, control_rate_hz: 50, seed: 1}
arena:
  x_min_m: -1.1
  x_max_m: 1.1
  y_min_m: -0.9
  y_max_m: 0.9
  safety_zone: {x_m: 0.5, y_m: 0.3, radius_m: 0.25}
)";

std::string server_yaml(const std::string& world_path, std::uint64_t max_ticks) {
  std::ostringstream s;
  s << "world: " << world_path << "\n"
    << "clock: {mode: lockstep, command_deadline_s: 1.0, startup_timeout_s: 30.0, "
       "republish_s: 0.05}\n"
    << "max_ticks: " << max_ticks << "\n"
    << "expected_controllers: [1, 2, 11]\n"
    << "robots:\n"
    << "  - {id: 1, role: dog, x_m: -0.9, y_m: -0.3, yaw_rad: 0.0}\n"
    << "  - {id: 2, role: dog, x_m: -0.9, y_m: 0.3, yaw_rad: 0.0}\n"
    << "  - {id: 11, role: sheep, x_m: -0.5, y_m: 0.6, yaw_rad: 0.0}\n";
  return s.str();
}

// Perception and speeds as in scenarios/paper_*.yaml; the dogs share one lease (docs/agents.md).
const char* kDogs = R"(
format_version: 1
seed: 1
strategy: {name: immune}
perception: {detection_range_m: 3.0}
control: {max_linear_mps: 0.5, default_dt_s: 0.02}
comm: {liveliness_lease_s: 0.5, peer_wait_timeout_s: 0.2, start_with_dogs: [1, 2]}
)";
const char* kSheep = R"(
format_version: 1
seed: 1
sheep_model: {name: paper}
perception: {detection_range_m: 0.5}
control: {max_linear_mps: 0.35, default_dt_s: 0.02}
comm: {liveliness_lease_s: 0.5}
)";

double wall_s() {
  return std::chrono::duration<double>(SteadyClock::now().time_since_epoch()).count();
}

struct Outcome {
  bool penned = false;        // every sheep in the zone for the hold time
  double penned_at_s = -1.0;  // sim time the hold began
  double last_time_s = 0.0;   // sim time of the last WorldState seen
  std::uint64_t last_tick = 0;
  double wall_s = 0.0;     // from the first WorldState to the verdict
  std::string trajectory;  // every 0.5 s of sim time: t, then id:x,y per robot
  // Every 25th tick (when this reader saw it): id:x,y per robot to 0.1 mm, for comparing runs.
  std::map<std::uint64_t, std::string> samples;
  std::map<std::uint32_t, herding_msgs::RobotState> last;
  std::uint64_t deadline_misses = 0;
  std::map<std::uint32_t, double> controller_lost_wall_s;  // robot id -> when the test heard it
};

// ode_world + 2 dog_agents + 1 sheep_agent, observed from this process.
class OdeWorldEpisode {
 public:
  explicit OdeWorldEpisode(const std::string& tag, double time_limit_s)
      : tag_(tag), time_limit_s_(time_limit_s) {
    waitset_.attach_reader(states_.handle(), 1);
    waitset_.attach_reader(events_.handle(), 2);
    const std::string world = write_file(tag + "_world_model.yaml", kWorldModel);
    // A few ticks past the limit: the test ends the episode, the world must not stop first.
    const auto max_ticks = static_cast<std::uint64_t>(time_limit_s * 50.0) + 100;
    const std::string server = write_file(tag + "_server.yaml", server_yaml(world, max_ticks));
    const std::string dogs = write_file(tag + "_dogs.yaml", kDogs);
    const std::string sheep = write_file(tag + "_sheep.yaml", kSheep);
    world_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{env("HERDING_ODE_WORLD"), "--config", server});
    for (const char* id : {"1", "2"}) {
      dogs_.push_back(std::make_unique<ChildProcess>(std::vector<std::string>{
          env("HERDING_DOG_AGENT"), "--config", dogs, "--robot-id", id, "--insecure"}));
    }
    sheep_ = std::make_unique<ChildProcess>(std::vector<std::string>{
        env("HERDING_SHEEP_AGENT"), "--config", sheep, "--robot-ids", "11", "--insecure"});
  }
  ~OdeWorldEpisode() { stop_all(); }

  // Runs until every sheep held in the zone for hold_s, the sim-time limit, or a wall limit.
  // on_state(time_s, robots by id) is called for every WorldState seen (e.g. to kill a process).
  template <typename OnState>
  Outcome run(double hold_s, double wall_limit_s, OnState&& on_state) {
    Outcome o;
    const auto give_up = SteadyClock::now() + std::chrono::duration<double>(wall_limit_s);
    double hold_start_s = -1.0, next_trace_s = 0.0;
    bool started = false;
    SteadyClock::time_point first_state;
    while (SteadyClock::now() < give_up) {
      waitset_.wait(0.05);
      events_.take_valid([&](const herding_msgs::EpisodeEvent& e) {
        note_lost_controller(e, &o);
        if (e.kind == herding_msgs::event::kCommandDeadlineMissed) ++o.deadline_misses;
      });
      bool done = false;
      states_.take_valid([&](const herding_msgs::WorldState& ws) {
        if (done) return;
        if (!started) {
          started = true;
          first_state = SteadyClock::now();
        }
        const double t = herding_msgs::to_seconds(ws.stamp);
        const bool all_sheep_in = note_state(ws, t, &next_trace_s, &o);
        on_state(t, o.last);
        if (all_sheep_in) {
          if (hold_start_s < 0) hold_start_s = t;
          if (t - hold_start_s >= hold_s) {
            o.penned = true;
            o.penned_at_s = hold_start_s;
            done = true;
          }
        } else {
          hold_start_s = -1.0;
        }
        if (t >= time_limit_s_) done = true;
      });
      if (done) break;
    }
    if (started) o.wall_s = std::chrono::duration<double>(SteadyClock::now() - first_state).count();
    // Late events (a lost controller noticed just now).
    events_.take_valid([&](const herding_msgs::EpisodeEvent& e) { note_lost_controller(e, &o); });
    return o;
  }

  // The wall time of a controller's first loss.
  void note_lost_controller(const herding_msgs::EpisodeEvent& e, Outcome* o) const {
    if (e.kind == herding_msgs::event::kControllerLost &&
        !o->controller_lost_wall_s.count(e.robot_id)) {
      o->controller_lost_wall_s[e.robot_id] = wall_s();
    }
  }

  // Notes the state `ws` at sim time `t` in `o`: the robots' last states, a sample line every
  // 25 ticks and a trajectory line every 0.5 s. True if it has sheep and all are in the zone.
  static bool note_state(const herding_msgs::WorldState& ws, double t, double* next_trace_s,
                         Outcome* o) {
    o->last_time_s = t;
    o->last_tick = ws.tick;
    bool all_in = true;
    std::size_t sheep = 0;
    for (std::uint32_t i = 0; i < ws.robots._length; ++i) {
      const herding_msgs::RobotState& r = ws.robots._buffer[i];
      o->last[r.robot_id] = r;
      if (r.role != herding_msgs::kRoleSheep) continue;
      ++sheep;
      if (std::hypot(r.x - kZoneX_m, r.y - kZoneY_m) > kZoneR_m) all_in = false;
    }
    if (ws.tick % 25 == 0) {
      std::string line;  // a republished tick overwrites its identical line
      for (const auto& [id, r] : o->last) {
        char item[64];
        std::snprintf(item, sizeof item, " %u:(%.4f,%.4f)", id, r.x, r.y);
        line += item;
      }
      o->samples[ws.tick] = line;
    }
    if (t >= *next_trace_s) {
      char line[64];
      std::snprintf(line, sizeof line, "t=%5.1f", t);
      o->trajectory += line;
      for (const auto& [id, r] : o->last) {
        std::snprintf(line, sizeof line, "  %u:(%+.2f,%+.2f)", id, r.x, r.y);
        o->trajectory += line;
      }
      o->trajectory += "\n";
      *next_trace_s = t + 0.5;
    }
    return sheep > 0 && all_in;
  }

  void kill_dog(std::size_t index) {
    dogs_[index]->signal(SIGKILL);
    dogs_[index]->wait_exit(5.0);
  }
  // Stops every process still running; what they said stays readable.
  void stop_all() {
    for (ChildProcess* p : {dogs_[0].get(), dogs_[1].get(), sheep_.get(), world_.get()}) {
      p->stop(SIGTERM, 5.0);
    }
  }
  std::string dog_log(std::size_t index) const { return dogs_[index]->output(); }
  std::string logs() const {
    std::string s = "--- ode_world:\n" + world_->output();
    for (std::size_t i = 0; i < dogs_.size(); ++i) {
      s += "--- dog " + std::to_string(i + 1) + ":\n" + dogs_[i]->output();
    }
    return s + "--- sheep:\n" + sheep_->output();
  }

 private:
  std::string tag_;
  double time_limit_s_;
  herding_dds::Participant participant_;
  herding_dds::Reader<herding_msgs::WorldState> states_{
      participant_, herding_msgs::topics::kWorldState, herding_dds::QosProfile::kState, [] {
        herding_dds::QosOptions o;
        o.depth = 512;  // the world may run ahead of this reader: keep every tick
        return o;
      }()};
  herding_dds::Reader<herding_msgs::EpisodeEvent> events_{
      participant_, herding_msgs::topics::kEpisodeEvent, herding_dds::QosProfile::kEvents};
  herding_dds::WaitSet waitset_{participant_};
  std::unique_ptr<ChildProcess> world_, sheep_;
  std::vector<std::unique_ptr<ChildProcess>> dogs_;
};

constexpr double kTimeLimit_s = 40.0;  // sim time
constexpr double kHold_s = 1.0;        // sim time every sheep must stay inside
constexpr double kWallLimit_s = 50.0;

}  // namespace

// Tests that two dog processes and one sheep process, against the real ode_world executable
// in lockstep, hold the sheep inside the safety zone for 1 s of sim time within the time limit,
// with no command deadline missed and no peer-wait timeout, and that a second run with fresh
// processes follows the same trajectory (lockstep with physics is deterministic: no decision
// depends on when a sample happened to arrive).
TEST(AgentsOdeWorld, TwoDogsOneSheepPenInZoneDeterministically) {
  ASSERT_FALSE(env("HERDING_ODE_WORLD").empty()) << "HERDING_ODE_WORLD unset: run through ctest";
  Outcome runs[2];
  for (int run = 0; run < 2; ++run) {
    OdeWorldEpisode episode("pen" + std::to_string(run), kTimeLimit_s);
    const Outcome o = episode.run(kHold_s, kWallLimit_s, [](double, const auto&) {});
    episode.stop_all();
    std::printf("[ode_world episode %d] penned=%d at sim %.2f s, last tick %llu, wall %.2f s\n",
                run, o.penned ? 1 : 0, o.penned_at_s, static_cast<unsigned long long>(o.last_tick),
                o.wall_s);
    EXPECT_TRUE(o.penned) << "sheep not held in the zone by sim t=" << o.last_time_s
                          << " s; trajectory:\n"
                          << o.trajectory << episode.logs();
    EXPECT_EQ(o.deadline_misses, 0u) << episode.logs();
    EXPECT_TRUE(o.controller_lost_wall_s.empty()) << episode.logs();
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string log = episode.dog_log(i);
      EXPECT_NE(log.find(i == 0 ? "peer dog 2 joined" : "peer dog 1 joined"), std::string::npos)
          << log;
      EXPECT_NE(log.find("peer_wait_timeouts=0"), std::string::npos) << log;
    }
    runs[run] = o;
  }
  EXPECT_EQ(runs[0].penned_at_s, runs[1].penned_at_s);
  // Compared where both readers saw the tick: the world's WorldState writer keeps only its
  // last 4 samples, so a reader that falls behind may miss one (that is not the world's state
  // being different).
  std::size_t compared = 0;
  for (const auto& [tick, line] : runs[0].samples) {
    auto other = runs[1].samples.find(tick);
    if (other == runs[1].samples.end()) continue;
    ++compared;
    EXPECT_EQ(line, other->second)
        << "two lockstep runs of the same episode differ at tick " << tick;
  }
  EXPECT_GE(compared, 5u) << "too few common samples";
}

// Tests that SIGKILLing one dog process mid-run is noticed within the liveliness lease (plus a
// margin) by ode_world (EpisodeEvent CONTROLLER_LOST for that robot) and by the other dog (peer
// left), that the world then steps on without waiting for the dead controller and brakes its
// robot, and that the surviving dog alone brings the sheep into the zone.
TEST(AgentsOdeWorld, KilledDogDetectedWithinLeaseSurvivorPens) {
  ASSERT_FALSE(env("HERDING_ODE_WORLD").empty()) << "HERDING_ODE_WORLD unset: run through ctest";
  // Sim time: both dogs are at work, the sheep is still ~0.7 m from the zone's edge (two dogs
  // hold it from 3.2 s; the survivor alone from ~6 s).
  constexpr double kKillAt_s = 1.0;
  OdeWorldEpisode episode("kill", kTimeLimit_s);
  double killed_wall_s = -1.0, killed_sim_s = -1.0, sheep_to_zone_at_kill_m = -1.0;
  const Outcome o = episode.run(kHold_s, kWallLimit_s, [&](double t, const auto& robots) {
    if (killed_wall_s < 0 && t >= kKillAt_s) {
      killed_wall_s = wall_s();
      killed_sim_s = t;
      const herding_msgs::RobotState& sheep = robots.at(11);
      sheep_to_zone_at_kill_m = std::hypot(sheep.x - kZoneX_m, sheep.y - kZoneY_m) - kZoneR_m;
      episode.kill_dog(1);  // dog 2
    }
  });
  const std::string log1 = episode.dog_log(0);
  episode.stop_all();
  std::printf(
      "[ode_world episode, dog 2 killed at sim %.2f s, sheep %.2f m from the zone] "
      "penned=%d at sim %.2f s, last tick %llu, wall %.2f s\n",
      killed_sim_s, sheep_to_zone_at_kill_m, o.penned ? 1 : 0, o.penned_at_s,
      static_cast<unsigned long long>(o.last_tick), o.wall_s);
  ASSERT_GT(killed_wall_s, 0.0) << "the episode ended before the kill at sim " << kKillAt_s
                                << " s; trajectory:\n"
                                << o.trajectory << episode.logs();
  // The survivor did the job: the sheep was still far from the zone when its peer died.
  EXPECT_GT(sheep_to_zone_at_kill_m, 0.4) << o.trajectory;
  EXPECT_GT(o.penned_at_s, killed_sim_s) << "the sheep was penned before the kill";
  EXPECT_TRUE(o.penned) << "the surviving dog did not pen the sheep by sim t=" << o.last_time_s
                        << " s; trajectory:\n"
                        << o.trajectory << episode.logs();
  // The world noticed.
  ASSERT_EQ(o.controller_lost_wall_s.count(2), 1u) << "no CONTROLLER_LOST for robot 2\n"
                                                   << episode.logs();
  EXPECT_EQ(o.controller_lost_wall_s.count(1), 0u) << episode.logs();
  const double world_after_s = o.controller_lost_wall_s.at(2) - killed_wall_s;
  EXPECT_GT(world_after_s, 0.0);
  EXPECT_LE(world_after_s, kLease_s + kLeaseMargin_s) << episode.logs();
  // The dead dog's robot braked after the world's command timeout (0.5 s of sim time).
  ASSERT_EQ(o.last.count(2), 1u);
  EXPECT_LT(std::fabs(o.last.at(2).linear_velocity), 0.05) << o.trajectory;
  // While the lease runs the world waits for the dead dog (deadline 1 s > lease): at most the
  // one tick in flight may miss its deadline, never a tick after the loss.
  EXPECT_LE(o.deadline_misses, 1u) << episode.logs();
  // The other dog noticed.
  const auto left_at_s = peer_left_at_s(log1, 2);
  ASSERT_TRUE(left_at_s) << log1;
  const double dog_after_s = *left_at_s - killed_wall_s;
  EXPECT_GT(dog_after_s, 0.0) << "peer dropped before it was killed:\n" << log1;
  EXPECT_LE(dog_after_s, kLease_s + kLeaseMargin_s) << log1;
  std::printf(
      "[ode_world episode] CONTROLLER_LOST heard %.3f s after the kill, dog 1 dropped "
      "its peer %.3f s after\n",
      world_after_s, dog_after_s);
}
