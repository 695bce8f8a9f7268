// Plain data exchanged between a dog's perception, its strategy and its peers.
//
// Frames: everything is in the world frame of the arena (REP-103: x forward/east, y left/north,
// yaw counter-clockwise from +x), SI units, metres and seconds.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace immune_core {

/// Id used where no sheep is meant (maps to 0xFFFFFFFF in the DDS ImmuneSignal).
constexpr std::uint32_t kNoSheep = std::numeric_limits<std::uint32_t>::max();
/// Id of the standstill antibody among the nine motions (0..7 are directions k * 45 deg).
constexpr std::int32_t kStandstill = 8;
constexpr int kMotionCount = 9;

/// A robot seen by the observer: its id and world position.
struct SeenAgent {
  std::uint32_t id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
};

/// Rectangular arena. Defaults: the MiroSot middle-league field, 2.2 m x 1.8 m, centred at 0.
struct ArenaBounds {
  double x_min_m = -1.1;
  double x_max_m = 1.1;
  double y_min_m = -0.9;
  double y_max_m = 0.9;
  /// Whether p lies at least margin_m inside every wall.
  bool contains(const Eigen::Vector2d& p, double margin_m = 0.0) const {
    return p.x() >= x_min_m + margin_m && p.x() <= x_max_m - margin_m &&
           p.y() >= y_min_m + margin_m && p.y() <= y_max_m - margin_m;
  }
  /// p moved the shortest way to at least margin_m inside every wall.
  Eigen::Vector2d clamped(const Eigen::Vector2d& p, double margin_m) const {
    return {std::clamp(p.x(), x_min_m + margin_m, x_max_m - margin_m),
            std::clamp(p.y(), y_min_m + margin_m, y_max_m - margin_m)};
  }
  /// The sum of the inward unit normals of the walls nearer p than within_m (zero: none).
  Eigen::Vector2d inward_normals(const Eigen::Vector2d& p, double within_m) const {
    Eigen::Vector2d n = Eigen::Vector2d::Zero();
    if (p.x() - x_min_m < within_m) n.x() += 1;
    if (x_max_m - p.x() < within_m) n.x() -= 1;
    if (p.y() - y_min_m < within_m) n.y() += 1;
    if (y_max_m - p.y() < within_m) n.y() -= 1;
    return n;
  }
};

/// Circular safety zone ("the circle area" of the paper's physical experiment).
struct SafetyZone {
  Eigen::Vector2d centre_m = Eigen::Vector2d(0.8, 0.5);
  double radius_m = 0.25;
  /// A sheep counts as in the zone when its centre is inside the circle.
  bool contains(const Eigen::Vector2d& p) const { return (p - centre_m).norm() <= radius_m; }
};

/// Static circular obstacle.
struct CircleObstacle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};

/// What one dog knows at one control tick. The caller has already filtered `dogs` and `sheep`
/// by the dog's perception range; `dogs` excludes the observer itself.
struct Observation {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  std::uint32_t self_id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  std::vector<SeenAgent> dogs;
  std::vector<SeenAgent> sheep;
  ArenaBounds arena;
  SafetyZone zone;
  std::vector<CircleObstacle> obstacles;
};

/// Which antibody set a signal or decision belongs to (Section 4.3's two steps).
enum class SignalLevel : std::uint8_t { kAllocation = 0, kMotion = 1 };

/// The stimulation/suppression message of Fig. 3, one-to-one with the DDS ImmuneSignal:
/// sender uint32, tick uint64, level uint8, target_sheep_id uint32, antibody_ids seq<int32>,
/// affinities seq<double>, concentrations seq<double>, chosen_antibody int32.
/// Allocation level: antibody id = sheep id ("chase sheep s"), target_sheep_id = chosen sheep.
/// Motion level: antibody id 0..7 = direction k * 45 deg in the world frame, 8 = standstill.
struct PeerSignal {
  std::uint32_t sender = 0;
  std::uint64_t tick = 0;
  SignalLevel level = SignalLevel::kAllocation;
  std::uint32_t target_sheep_id = kNoSheep;
  std::vector<std::int32_t> antibody_ids;
  std::vector<double> affinities;      ///< g_j
  std::vector<double> concentrations;  ///< A_j
  std::int32_t chosen_antibody = -1;   ///< -1: none (nothing left to chase)
};

/// One dog's answer for one tick. Drive with `velocity_mps` when `has_velocity`, otherwise to
/// `target_m`; both are world frame. The heading controller lives in herding_agents.
struct Decision {
  Eigen::Vector2d target_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  bool has_target = false;
  bool has_velocity = false;
  SignalLevel level = SignalLevel::kAllocation;
  std::int32_t chosen_antibody = -1;
  std::uint32_t target_sheep_id = kNoSheep;
  bool from_memory = false;
  std::vector<PeerSignal> signals;  ///< to broadcast: allocation first, then motion if any
};

/// What one sheep knows at one tick (same filtering convention as Observation).
struct SheepObservation {
  std::uint32_t self_id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  std::vector<SeenAgent> dogs;
  std::vector<SeenAgent> sheep;  ///< excludes the sheep itself
  ArenaBounds arena;
  SafetyZone zone;
  double time_s = 0.0;
  double dt_s = 0.02;
};

/// Unit vector of motion antibody k (0..7), zero for the standstill antibody.
inline Eigen::Vector2d motion_direction(int k) {
  if (k < 0 || k >= 8) return Eigen::Vector2d::Zero();
  // Exact values for the axis directions keep symmetric scenes symmetric.
  static const double kDiag = 0.70710678118654752440;
  static const double kX[8] = {1, kDiag, 0, -kDiag, -1, -kDiag, 0, kDiag};
  static const double kY[8] = {0, kDiag, 1, kDiag, 0, -kDiag, -1, -kDiag};
  return Eigen::Vector2d(kX[k], kY[k]);
}

}  // namespace immune_core
