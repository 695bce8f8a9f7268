// The in-process engine (built when immune_core and ode_world are available).
#include "experiment_runner/inproc_episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <thread>

#include "experiment_runner/result_writer.hpp"
#include "immune_core/registry.hpp"
#include "ode_world/world.hpp"
#include "ode_world/world_config.hpp"

namespace experiment_runner {

namespace ic = immune_core;
using Clock = std::chrono::steady_clock;

bool inproc_available() { return true; }

namespace {

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

struct Body {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  double x = 0, y = 0, yaw = 0, vx = 0, vy = 0;
  bool alive = true;
};

// What the robots live in: ODE physics (diff-drive, (linear, angular) commands) or kinematic
// points (holonomic, world-frame velocity commands).
class Backend {
 public:
  virtual ~Backend() = default;
  virtual void spawn(const Placement& p) = 0;
  virtual void despawn(std::uint32_t id) = 0;
  virtual void fail(std::uint32_t id) = 0;
  virtual void revive(std::uint32_t id) = 0;
  // Drive towards world-frame velocity v (m/s) within the robot's limits.
  virtual void command(std::uint32_t id, const Eigen::Vector2d& v, const ControlSpec& c) = 0;
  virtual void step() = 0;
  virtual std::vector<Body> bodies() const = 0;
  virtual double time_s() const = 0;
  virtual std::uint64_t tick() const = 0;
};

class OdeBackend : public Backend {
 public:
  OdeBackend(const Scenario& s, std::uint64_t seed) {
    auto configs = ProcessConfigs::make(s, {seed, "", false}, {});
    const std::string base = s.base_dir();
    auto cfg = ode_world::parse_world_config(configs.world_model_yaml, s.source + " (world)", base);
    world_ = std::make_unique<ode_world::World>(cfg);
    world_->set_log_sink([](ode_world::LogLevel, const std::string&) {});
  }
  void spawn(const Placement& p) override {
    world_->spawn(p.id, p.role == Role::kDog ? ode_world::Role::kDog : ode_world::Role::kSheep,
                  p.pose.x_m, p.pose.y_m, p.pose.yaw_rad);
  }
  void despawn(std::uint32_t id) override {
    if (world_->has_robot(id)) world_->despawn(id);
  }
  void fail(std::uint32_t id) override {
    if (world_->has_robot(id)) world_->set_failed(id);
  }
  void revive(std::uint32_t id) override {
    // The library has no "unfail": put a fresh robot where the failed one stands.
    const auto st = world_->robot_state(id);
    if (!st || !st->failed()) return;
    world_->despawn(id);
    world_->spawn(id, st->role, st->x_m, st->y_m, st->yaw_rad);
  }
  void command(std::uint32_t id, const Eigen::Vector2d& v, const ControlSpec& c) override {
    const auto st = world_->robot_state(id);
    if (!st || st->failed()) return;
    // Heading controller (same law as herding_agents' defaults): turn towards v, drive at
    // |v| cos(error), reverse when the goal is behind.
    const double speed = v.norm();
    double linear = 0, angular = 0;
    if (speed > 1e-6) {
      double err = wrap(std::atan2(v.y(), v.x()) - st->yaw_rad);
      double dir = 1.0;
      if (std::fabs(err) > M_PI / 2) {
        err = wrap(err + M_PI);
        dir = -1.0;
      }
      angular = std::clamp(5.0 * err, -c.max_angular_radps, c.max_angular_radps);
      linear = dir * std::min(speed, c.max_linear_mps) * std::max(0.0, std::cos(err));
    }
    world_->set_command(id, linear, angular);
  }
  void step() override { world_->step_control_period(); }
  std::vector<Body> bodies() const override {
    std::vector<Body> out;
    for (const auto& r : world_->robot_states()) {
      out.push_back({r.id, r.role == ode_world::Role::kDog ? Role::kDog : Role::kSheep, r.x_m,
                     r.y_m, r.yaw_rad, r.linear_mps * std::cos(r.yaw_rad),
                     r.linear_mps * std::sin(r.yaw_rad), !r.failed()});
    }
    return out;
  }
  double time_s() const override { return world_->time_s(); }
  std::uint64_t tick() const override { return world_->tick(); }

 private:
  std::unique_ptr<ode_world::World> world_;
};

class PointBackend : public Backend {
 public:
  explicit PointBackend(const Scenario& s) : s_(s), dt_(1.0 / s.control_rate_hz) {}
  void spawn(const Placement& p) override {
    Body b;
    b.id = p.id;
    b.role = p.role;
    b.x = p.pose.x_m;
    b.y = p.pose.y_m;
    b.yaw = p.pose.yaw_rad;
    bodies_[p.id] = b;
  }
  void despawn(std::uint32_t id) override { bodies_.erase(id); }
  void fail(std::uint32_t id) override {
    auto it = bodies_.find(id);
    if (it != bodies_.end()) {
      it->second.alive = false;
      it->second.vx = it->second.vy = 0;
    }
  }
  void revive(std::uint32_t id) override {
    auto it = bodies_.find(id);
    if (it != bodies_.end()) it->second.alive = true;
  }
  void command(std::uint32_t id, const Eigen::Vector2d& v, const ControlSpec& c) override {
    auto it = bodies_.find(id);
    if (it == bodies_.end() || !it->second.alive) return;
    Eigen::Vector2d u = v;
    if (u.norm() > c.max_linear_mps) u *= c.max_linear_mps / u.norm();
    it->second.vx = u.x();
    it->second.vy = u.y();
  }
  void step() override {
    const double r = s_.robot_radius_m;
    for (auto& [id, b] : bodies_) {
      if (!b.alive) continue;
      if (s_.pen_sheep && b.role == Role::kSheep &&
          std::hypot(b.x - s_.zone.x_m, b.y - s_.zone.y_m) <= s_.zone.radius_m) {
        b.vx = b.vy = 0;
        continue;
      }
      b.x += b.vx * dt_;
      b.y += b.vy * dt_;
      if (b.vx * b.vx + b.vy * b.vy > 1e-12) b.yaw = std::atan2(b.vy, b.vx);
    }
    // Overlaps pushed apart (half each), then everything kept inside the walls.
    std::vector<Body*> v;
    for (auto& [id, b] : bodies_) v.push_back(&b);
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::size_t j = i + 1; j < v.size(); ++j) {
        const double dx = v[j]->x - v[i]->x, dy = v[j]->y - v[i]->y;
        const double d = std::hypot(dx, dy);
        if (d >= 2 * r || d < 1e-9) continue;
        const double push = (2 * r - d) / 2;
        const double wi = v[i]->alive ? 1.0 : 0.0, wj = v[j]->alive ? 1.0 : 0.0;
        if (wi + wj == 0) continue;
        const double si = push * 2 * wi / (wi + wj), sj = push * 2 * wj / (wi + wj);
        v[i]->x -= dx / d * si;
        v[i]->y -= dy / d * si;
        v[j]->x += dx / d * sj;
        v[j]->y += dy / d * sj;
      }
    }
    for (auto* b : v) {
      b->x = std::clamp(b->x, s_.x_min_m + r, s_.x_max_m - r);
      b->y = std::clamp(b->y, s_.y_min_m + r, s_.y_max_m - r);
    }
    ++tick_;
  }
  std::vector<Body> bodies() const override {
    std::vector<Body> out;
    for (const auto& [id, b] : bodies_) out.push_back(b);
    return out;
  }
  double time_s() const override { return static_cast<double>(tick_) * dt_; }
  std::uint64_t tick() const override { return tick_; }

 private:
  const Scenario& s_;
  double dt_;
  std::map<std::uint32_t, Body> bodies_;
  std::uint64_t tick_ = 0;
};

// Range, bearing/distance noise and dropout as herding_agents' perception model applies them.
class Perception {
 public:
  explicit Perception(std::uint64_t seed) : rng_(seed) {}
  bool see(const PerceptionSpec& p, const Eigen::Vector2d& self, Eigen::Vector2d* other) {
    const Eigen::Vector2d rel = *other - self;
    double d = rel.norm();
    if (d > p.detection_range_m) return false;
    if (p.dropout_probability > 0 && uni_(rng_) < p.dropout_probability) return false;
    if (p.bearing_noise_std_rad > 0 || p.distance_noise_std_m > 0) {
      double a = std::atan2(rel.y(), rel.x());
      if (p.bearing_noise_std_rad > 0) a += p.bearing_noise_std_rad * gauss_(rng_);
      if (p.distance_noise_std_m > 0) d = std::max(0.0, d + p.distance_noise_std_m * gauss_(rng_));
      *other = self + d * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    return true;
  }
  bool drop(double rate) { return rate > 0 && uni_(rng_) < rate; }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

PerceptionSpec perception_at(const Scenario& s, const PerceptionSpec& base, double t) {
  PerceptionSpec p = base;
  for (const auto& e : s.events) {
    if (e.kind != EventKind::kSensorNoise || t < e.at_s || t >= e.at_s + e.duration_s) continue;
    if (e.detection_range_m) p.detection_range_m = *e.detection_range_m;
    if (e.bearing_noise_std_rad) p.bearing_noise_std_rad = *e.bearing_noise_std_rad;
    if (e.distance_noise_std_m) p.distance_noise_std_m = *e.distance_noise_std_m;
    if (e.dropout_probability) p.dropout_probability = *e.dropout_probability;
  }
  return p;
}

double drop_rate_at(const Scenario& s, double t) {
  double rate = 0.0;
  for (const auto& e : s.events) {
    if (e.kind == EventKind::kCommLoss && t >= e.at_s && t < e.at_s + e.duration_s) {
      rate = std::max(rate, e.drop_rate);
    }
  }
  return rate;
}

std::unique_ptr<ic::SheepModel> make_sheep(const BehaviourSpec& b, std::uint64_t seed,
                                           std::uint32_t id) {
  ic::Parameters p(b.params.begin(), b.params.end());
  if (!p.count("seed")) {
    p["seed"] = static_cast<double>((seed * 1000003u + id * 7919u) % 2147483647u);
    try {
      return ic::make_sheep_model(b.name, p);
    } catch (const ic::ParameterError& e) {
      if (e.key() != "seed") throw;
      p.erase("seed");
    }
  }
  return ic::make_sheep_model(b.name, p);
}

}  // namespace

EpisodeResult run_inproc_episode(const Scenario& s, const InprocEpisodeOptions& o) {
  const auto wall_start = Clock::now();
  const std::string engine = o.engine.empty() ? s.engine : o.engine;
  const BehaviourSpec dog_b = s.dogs.behaviour(o.episode.strategy);
  const BehaviourSpec sheep_b = s.sheep.behaviour();
  EpisodeMonitor monitor(s, o.episode.seed, dog_b.name, "inproc-" + engine);
  ResultWriter results(o.out_dir);
  EpisodeResult result;
  auto finish = [&](Outcome forced, const std::string& reason) {
    if (forced != Outcome::kRunning) monitor.abort(forced, reason);
    result.outcome = monitor.outcome();
    result.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    result.sim_time_s = monitor.time_s();
    result.realtime_factor = result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0;
    nlohmann::json extra = {{"wall_time_s", result.wall_time_s},
                            {"realtime_factor", result.realtime_factor},
                            {"engine", engine}};
    if (o.write_trajectories) {
      results.write_episode(monitor, extra);
    } else {
      auto sum = monitor.summary();
      sum.update(extra);
      results.write_atomic("summary.json", sum.dump(2) + "\n");
    }
    result.report = monitor.text_summary();
    return result;
  };

  const auto placements = place_robots(s, o.episode.seed);
  std::unique_ptr<Backend> world;
  std::map<std::uint32_t, std::unique_ptr<ic::DogStrategy>> dogs;
  std::map<std::uint32_t, std::unique_ptr<ic::SheepModel>> sheep;
  try {
    if (engine == "ode") {
      world = std::make_unique<OdeBackend>(s, o.episode.seed);
    } else {
      world = std::make_unique<PointBackend>(s);
    }
    for (const auto& p : placements) {
      const RobotSpec* r = s.find(p.id);
      if (r->present_at_start) world->spawn(p);
      if (p.role == Role::kDog) {
        dogs[p.id] = ic::make_dog_strategy(
            dog_b.name, ic::Parameters(dog_b.params.begin(), dog_b.params.end()));
      } else {
        sheep[p.id] = make_sheep(sheep_b, o.episode.seed, p.id);
      }
    }
  } catch (const std::exception& e) {
    return finish(Outcome::kError, e.what());
  }

  Perception perception(o.episode.seed * 2654435761u + 17);
  const double dt = 1.0 / s.control_rate_hz;
  std::vector<ic::PeerSignal> last_signals;
  std::size_t next_event = 0;
  ic::ArenaBounds bounds{s.x_min_m, s.x_max_m, s.y_min_m, s.y_max_m};
  ic::SafetyZone zone;
  zone.centre_m = {s.zone.x_m, s.zone.y_m};
  zone.radius_m = s.zone.radius_m;
  std::vector<ic::CircleObstacle> static_obstacles;
  for (const auto& ob : s.obstacles) static_obstacles.push_back({{ob.x_m, ob.y_m}, ob.radius_m});

  try {
    while (!monitor.finished()) {
      if (o.interrupted())
        return finish(Outcome::kInterrupted, "interrupted (Ctrl-C): partial results kept");
      const std::uint64_t tick = world->tick();
      const double t = world->time_s();
      // Population events apply before the tick is stepped, as the DDS world does.
      while (next_event < s.events.size() && tick >= tick_at(s, s.events[next_event].at_s)) {
        const EventSpec& e = s.events[next_event++];
        const RobotSpec* r = s.find(e.robot_id);
        switch (e.kind) {
          case EventKind::kFail:
            world->fail(e.robot_id);
            break;
          case EventKind::kRevive:
            world->revive(e.robot_id);
            break;
          case EventKind::kDespawn:
            world->despawn(e.robot_id);
            break;
          case EventKind::kSpawn:
            for (const auto& p : placements)
              if (p.id == e.robot_id) world->spawn(p);
            break;
          default:
            break;
        }
        monitor.note_event(t, to_string(e.kind),
                           {{"robot", r ? r->name : ""}, {"duration_s", e.duration_s}});
      }
      const auto bodies = world->bodies();
      WorldObs obs{tick, t, {}};
      for (const auto& b : bodies) obs.robots.push_back({b.id, b.role, b.x, b.y, b.yaw, b.alive});
      if (monitor.observe(obs) != Outcome::kRunning) break;

      // Failed robots are obstacles for everyone (they stay on the field).
      std::vector<ic::CircleObstacle> obstacles = static_obstacles;
      for (const auto& b : bodies)
        if (!b.alive) obstacles.push_back({{b.x, b.y}, s.robot_radius_m});

      const PerceptionSpec dog_p = perception_at(s, s.dogs.perception, t);
      const PerceptionSpec sheep_p = perception_at(s, s.sheep.perception, t);
      const double drop = drop_rate_at(s, t);
      std::vector<ic::PeerSignal> signals;
      std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> commands;
      for (const auto& b : bodies) {
        if (!b.alive) continue;
        const Eigen::Vector2d self(b.x, b.y);
        if (b.role == Role::kDog) {
          ic::Observation ob;
          ob.tick = tick;
          ob.time_s = t;
          ob.self_id = b.id;
          ob.position_m = self;
          ob.yaw_rad = b.yaw;
          ob.velocity_mps = {b.vx, b.vy};
          ob.arena = bounds;
          ob.zone = zone;
          ob.obstacles = obstacles;
          for (const auto& other : bodies) {
            if (other.id == b.id || !other.alive) continue;
            Eigen::Vector2d pos(other.x, other.y);
            if (!perception.see(dog_p, self, &pos)) continue;
            (other.role == Role::kDog ? ob.dogs : ob.sheep).push_back({other.id, pos});
          }
          std::vector<ic::PeerSignal> peers;
          for (const auto& sig : last_signals) {
            if (sig.sender != b.id && !perception.drop(drop)) peers.push_back(sig);
          }
          const ic::Decision d = dogs.at(b.id)->decide(ob, peers);
          monitor.note_decision(b.id, t, d.target_sheep_id, d.level == ic::SignalLevel::kMotion);
          for (const auto& sig : d.signals) signals.push_back(sig);
          Eigen::Vector2d v = Eigen::Vector2d::Zero();
          if (d.has_velocity) {
            v = d.velocity_mps;
          } else if (d.has_target) {
            const Eigen::Vector2d to = d.target_m - self;
            // Point tracking: speed proportional to distance (gain 2/s), stop within 5 mm.
            v = to.norm() < 0.005 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(2.0 * to);
          }
          commands.emplace_back(b.id, v);
        } else {
          ic::SheepObservation so;
          so.self_id = b.id;
          so.position_m = self;
          so.velocity_mps = {b.vx, b.vy};
          so.arena = bounds;
          so.zone = zone;
          so.time_s = t;
          so.dt_s = dt;
          for (const auto& other : bodies) {
            if (other.id == b.id || !other.alive) continue;
            Eigen::Vector2d pos(other.x, other.y);
            if (!perception.see(sheep_p, self, &pos)) continue;
            (other.role == Role::kDog ? so.dogs : so.sheep).push_back({other.id, pos});
          }
          commands.emplace_back(b.id, sheep.at(b.id)->desired_velocity(so));
        }
      }
      for (const auto& [id, v] : commands) {
        const RobotSpec* r = s.find(id);
        world->command(id, v, r && r->role == Role::kDog ? s.dogs.control : s.sheep.control);
      }
      last_signals = std::move(signals);
      world->step();
      if (o.episode.realtime) {
        const auto due = wall_start + std::chrono::duration<double>(world->time_s());
        std::this_thread::sleep_until(std::chrono::time_point_cast<Clock::duration>(due));
      }
    }
  } catch (const std::exception& e) {
    return finish(Outcome::kError, std::string("in-process engine: ") + e.what());
  }
  return finish(Outcome::kRunning, "");
}

}  // namespace experiment_runner
