#include "immune_core/strombom_sheep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace immune_core {

StrombomSheepParams StrombomSheepParams::from_parameters(const Parameters& params,
                                                         const std::string& owner) {
  StrombomSheepParams p;
  ParameterBinder(owner)
      .bind("r_s_m", &p.r_s_m, 0.0, 1e6)
      .bind("r_a_m", &p.r_a_m, 0.0, 1e6)
      .bind("h", &p.h)
      .bind("c", &p.c)
      .bind("rho_a", &p.rho_a)
      .bind("rho_s", &p.rho_s)
      .bind("e", &p.e, 0.0, 1e6)
      .bind_int("n_neighbours", &p.n_neighbours, 0, 1000000)
      .bind("max_speed_mps", &p.max_speed_mps, 0.0, 100.0)
      .bind("graze_probability", &p.graze_probability, 0.0, 1.0)
      .bind("graze_speed_mps", &p.graze_speed_mps, 0.0, 100.0)
      .bind_int("seed", &p.seed, 0, 2147483647)
      .apply(params);
  return p;
}

StrombomSheep::StrombomSheep(const StrombomSheepParams& params)
    : params_(params), rng_(static_cast<std::uint32_t>(params.seed)) {}

void StrombomSheep::reset() {
  rng_.seed(static_cast<std::uint32_t>(params_.seed));
  heading_.setZero();
}

namespace {
Eigen::Vector2d unit(const Eigen::Vector2d& v) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector2d(v / n) : Eigen::Vector2d::Zero();
}
}  // namespace

Eigen::Vector2d StrombomSheep::desired_velocity(const SheepObservation& obs) {
  const Eigen::Vector2d& X = obs.position_m;
  // R_a: repulsion from every sheep closer than r_a.
  Eigen::Vector2d R_a = Eigen::Vector2d::Zero();
  for (const auto& s : obs.sheep) {
    const Eigen::Vector2d d = X - s.position_m;
    if (d.norm() < params_.r_a_m) R_a += unit(d);
  }
  R_a = unit(R_a);
  const SeenAgent* dog = nullptr;
  double dog_m = std::numeric_limits<double>::infinity();
  for (const auto& d : obs.dogs) {
    const double r = (d.position_m - X).norm();
    if (r < dog_m) {
      dog_m = r;
      dog = &d;
    }
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  if (dog == nullptr || dog_m >= params_.r_s_m) {
    // No dog near: separate if crowded, otherwise graze now and then.
    if (R_a.squaredNorm() > 0) {
      heading_ = R_a;
      return params_.max_speed_mps * R_a;
    }
    if (params_.graze_probability > 0.0 && u01(rng_) < params_.graze_probability) {
      const double a = 2.0 * M_PI * u01(rng_);
      return params_.graze_speed_mps * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    return Eigen::Vector2d::Zero();
  }
  // C: towards the centre of the n nearest sheep.
  std::vector<std::pair<double, Eigen::Vector2d>> near;
  near.reserve(obs.sheep.size());
  for (const auto& s : obs.sheep) near.emplace_back((s.position_m - X).norm(), s.position_m);
  const std::size_t n = std::min<std::size_t>(near.size(), std::max(0, params_.n_neighbours));
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(n), near.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  Eigen::Vector2d C = Eigen::Vector2d::Zero();
  if (n > 0) {
    Eigen::Vector2d lcm = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < n; ++i) lcm += near[i].second;
    C = unit(lcm / static_cast<double>(n) - X);
  }
  const Eigen::Vector2d R_s = unit(X - dog->position_m);
  const double a = 2.0 * M_PI * u01(rng_);
  const Eigen::Vector2d eps(std::cos(a), std::sin(a));
  const Eigen::Vector2d H = params_.h * heading_ + params_.c * C + params_.rho_a * R_a +
                            params_.rho_s * R_s + params_.e * eps;
  heading_ = unit(H);
  return params_.max_speed_mps * heading_;
}

}  // namespace immune_core
