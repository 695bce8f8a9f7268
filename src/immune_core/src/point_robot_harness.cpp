#include "immune_core/point_robot_harness.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace immune_core {

PointRobotHarness::PointRobotHarness(const HarnessConfig& config) : config_(config) {}

void PointRobotHarness::add_dog(std::uint32_t id, const Eigen::Vector2d& position_m,
                                std::unique_ptr<DogStrategy> strategy) {
  if (!strategy)
    throw std::invalid_argument("add_dog: null strategy for dog " + std::to_string(id));
  if (find_dog(id) != nullptr)
    throw std::invalid_argument("add_dog: duplicate dog id " + std::to_string(id));
  Dog d{id, position_m, Eigen::Vector2d::Zero(), std::move(strategy), Decision{}};
  clamp(&d.position_m);
  dogs_.push_back(std::move(d));
}

void PointRobotHarness::add_sheep(std::uint32_t id, const Eigen::Vector2d& position_m,
                                  std::unique_ptr<SheepModel> model) {
  if (!model) throw std::invalid_argument("add_sheep: null model for sheep " + std::to_string(id));
  if (find_sheep(id) != nullptr)
    throw std::invalid_argument("add_sheep: duplicate sheep id " + std::to_string(id));
  Sheep s{id, position_m, Eigen::Vector2d::Zero(), std::move(model), false, -1.0};
  clamp(&s.position_m);
  sheep_.push_back(std::move(s));
}

void PointRobotHarness::remove_dog(std::uint32_t id) {
  dogs_.erase(std::remove_if(dogs_.begin(), dogs_.end(), [id](const Dog& d) { return d.id == id; }),
              dogs_.end());
  signals_.erase(std::remove_if(signals_.begin(), signals_.end(),
                                [id](const PeerSignal& s) { return s.sender == id; }),
                 signals_.end());
}

PointRobotHarness::Dog* PointRobotHarness::find_dog(std::uint32_t id) {
  for (auto& d : dogs_) {
    if (d.id == id) return &d;
  }
  return nullptr;
}
const PointRobotHarness::Dog* PointRobotHarness::find_dog(std::uint32_t id) const {
  for (const auto& d : dogs_) {
    if (d.id == id) return &d;
  }
  return nullptr;
}
const PointRobotHarness::Sheep* PointRobotHarness::find_sheep(std::uint32_t id) const {
  for (const auto& s : sheep_) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

void PointRobotHarness::clamp(Eigen::Vector2d* p) const {
  const double r = config_.robot_radius_m;
  p->x() = std::clamp(p->x(), config_.arena.x_min_m + r, config_.arena.x_max_m - r);
  p->y() = std::clamp(p->y(), config_.arena.y_min_m + r, config_.arena.y_max_m - r);
}

Observation PointRobotHarness::observe_dog(std::uint32_t id) const {
  const Dog* me = find_dog(id);
  if (me == nullptr) throw std::invalid_argument("observe_dog: no dog " + std::to_string(id));
  Observation o;
  o.tick = tick_;
  o.time_s = time_s_;
  o.self_id = id;
  o.position_m = me->position_m;
  o.velocity_mps = me->velocity_mps;
  o.yaw_rad = std::atan2(me->velocity_mps.y(), me->velocity_mps.x());
  o.arena = config_.arena;
  o.zone = config_.zone;
  o.obstacles = config_.obstacles;
  const double range = config_.dog_perception_range_m;
  for (const auto& d : dogs_) {
    if (d.id != id && (d.position_m - me->position_m).norm() <= range) {
      o.dogs.push_back({d.id, d.position_m});
    }
  }
  for (const auto& s : sheep_) {
    if ((s.position_m - me->position_m).norm() <= range) o.sheep.push_back({s.id, s.position_m});
  }
  return o;
}

void PointRobotHarness::step() {
  const double dt = config_.dt_s;
  // Decide on the state of the previous step; signals of the previous step reach the peers.
  std::vector<PeerSignal> next_signals;
  std::vector<Eigen::Vector2d> dog_velocity(dogs_.size());
  for (std::size_t i = 0; i < dogs_.size(); ++i) {
    Dog& d = dogs_[i];
    const Observation obs = observe_dog(d.id);
    d.last = d.strategy->decide(obs, signals_);
    if (hook_) hook_(d.id, obs, d.last);
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    if (d.last.has_velocity) {
      v = d.last.velocity_mps;
    } else if (d.last.has_target) {
      v = (d.last.target_m - d.position_m) / dt;
    }
    const double n = v.norm();
    if (n > config_.dog_max_speed_mps) v *= config_.dog_max_speed_mps / n;
    dog_velocity[i] = v;
    for (auto& s : d.last.signals) next_signals.push_back(s);
  }
  std::vector<Eigen::Vector2d> sheep_velocity(sheep_.size(), Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < sheep_.size(); ++i) {
    Sheep& s = sheep_[i];
    if (s.penned) continue;
    SheepObservation o;
    o.self_id = s.id;
    o.position_m = s.position_m;
    o.velocity_mps = s.velocity_mps;
    o.arena = config_.arena;
    o.zone = config_.zone;
    o.time_s = time_s_;
    o.dt_s = dt;
    const double range = config_.sheep_perception_range_m;
    for (const auto& d : dogs_) {
      if ((d.position_m - s.position_m).norm() <= range) o.dogs.push_back({d.id, d.position_m});
    }
    for (const auto& t : sheep_) {
      if (t.id != s.id && (t.position_m - s.position_m).norm() <= range) {
        o.sheep.push_back({t.id, t.position_m});
      }
    }
    Eigen::Vector2d v = s.model->desired_velocity(o);
    const double n = v.norm();
    if (n > config_.sheep_max_speed_mps) v *= config_.sheep_max_speed_mps / n;
    sheep_velocity[i] = v;
  }
  for (std::size_t i = 0; i < dogs_.size(); ++i) {
    dogs_[i].velocity_mps = dog_velocity[i];
    dogs_[i].position_m += dt * dog_velocity[i];
  }
  for (std::size_t i = 0; i < sheep_.size(); ++i) {
    sheep_[i].velocity_mps = sheep_velocity[i];
    sheep_[i].position_m += dt * sheep_velocity[i];
  }
  if (config_.resolve_overlaps) {
    // Push overlapping robots apart; a penned sheep does not move (it is in the pen).
    std::vector<Eigen::Vector2d*> pos;
    std::vector<bool> fixed;
    for (auto& d : dogs_) {
      pos.push_back(&d.position_m);
      fixed.push_back(false);
    }
    for (auto& s : sheep_) {
      pos.push_back(&s.position_m);
      fixed.push_back(s.penned);
    }
    const double min_m = 2.0 * config_.robot_radius_m;
    for (std::size_t a = 0; a < pos.size(); ++a) {
      for (std::size_t b = a + 1; b < pos.size(); ++b) {
        Eigen::Vector2d d = *pos[b] - *pos[a];
        const double r = d.norm();
        if (r >= min_m || (fixed[a] && fixed[b])) continue;
        const Eigen::Vector2d n = r > 1e-9 ? Eigen::Vector2d(d / r) : Eigen::Vector2d(1, 0);
        const double overlap = min_m - r;
        if (fixed[a]) {
          *pos[b] += overlap * n;
        } else if (fixed[b]) {
          *pos[a] -= overlap * n;
        } else {
          *pos[a] -= 0.5 * overlap * n;
          *pos[b] += 0.5 * overlap * n;
        }
      }
    }
  }
  for (auto& d : dogs_) clamp(&d.position_m);
  for (auto& s : sheep_) {
    clamp(&s.position_m);
  }
  signals_ = std::move(next_signals);
  ++tick_;
  time_s_ += dt;
  for (auto& s : sheep_) {
    if (!s.penned && config_.zone.contains(s.position_m)) {
      if (s.penned_time_s < 0.0) s.penned_time_s = time_s_;
      s.penned = config_.pen_sheep_in_zone;
    }
  }
}

bool PointRobotHarness::all_sheep_in_zone() const {
  for (const auto& s : sheep_) {
    if (!(s.penned || config_.zone.contains(s.position_m))) return false;
  }
  return true;
}

bool PointRobotHarness::sheep_in_zone(std::uint32_t id) const {
  const Sheep* s = find_sheep(id);
  if (s == nullptr) throw std::invalid_argument("sheep_in_zone: no sheep " + std::to_string(id));
  return s->penned || config_.zone.contains(s->position_m);
}

double PointRobotHarness::sheep_in_zone_time_s(std::uint32_t id) const {
  const Sheep* s = find_sheep(id);
  if (s == nullptr)
    throw std::invalid_argument("sheep_in_zone_time_s: no sheep " + std::to_string(id));
  return s->penned_time_s;
}

bool PointRobotHarness::run_until_all_in_zone(double max_time_s) {
  while (time_s_ < max_time_s) {
    if (all_sheep_in_zone()) return true;
    step();
  }
  return all_sheep_in_zone();
}

Eigen::Vector2d PointRobotHarness::dog_position(std::uint32_t id) const {
  const Dog* d = find_dog(id);
  if (d == nullptr) throw std::invalid_argument("dog_position: no dog " + std::to_string(id));
  return d->position_m;
}

Eigen::Vector2d PointRobotHarness::sheep_position(std::uint32_t id) const {
  const Sheep* s = find_sheep(id);
  if (s == nullptr) throw std::invalid_argument("sheep_position: no sheep " + std::to_string(id));
  return s->position_m;
}

const Decision& PointRobotHarness::last_decision(std::uint32_t dog_id) const {
  const Dog* d = find_dog(dog_id);
  if (d == nullptr) throw std::invalid_argument("last_decision: no dog " + std::to_string(dog_id));
  return d->last;
}

DogStrategy& PointRobotHarness::dog_strategy(std::uint32_t id) {
  Dog* d = find_dog(id);
  if (d == nullptr) throw std::invalid_argument("dog_strategy: no dog " + std::to_string(id));
  return *d->strategy;
}

}  // namespace immune_core
