// The field the robots live on: bounds, walls (height, thickness), 45 degree corner triangles,
// circular obstacles and the circular safety zone. REP-103 world frame, metres. The simulator
// builds its bodies from it, the bridge reads it from the fleet file, and both publish it as
// ArenaInfo through herding_msgs' ArenaInfoBuilder, so the two cannot describe the field
// differently.
#pragma once

#include <string>
#include <vector>

namespace herding_geometry {

struct Circle {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};

struct Obstacle {
  Circle circle;  // upright cylinder on the floor
  double height_m = 0.05;
};

struct ArenaConfig {
  // MiroSot middle league: 2.2 m x 1.8 m, walls 5 cm high, 2.5 cm thick, 7 cm corner triangles.
  // The bounds are the inner faces of the walls; the walls stand outside them.
  double x_min_m = -1.1;
  double x_max_m = 1.1;
  double y_min_m = -0.9;
  double y_max_m = 0.9;
  double wall_height_m = 0.05;
  double wall_thickness_m = 0.025;
  double corner_triangle_m = 0.07;  // leg length of the 45 degree corner triangles, 0 for none
  Circle safety_zone{0.8, 0.0, 0.25};
  std::vector<Obstacle> obstacles;
};

/// One straight piece of the boundary a robot touches, from (x1, y1) to (x2, y2). The field
/// lies on its left, the wall's solid on its right.
struct WallFace {
  double x1_m = 0.0;
  double y1_m = 0.0;
  double x2_m = 0.0;
  double y2_m = 0.0;
};

class Arena {
 public:
  // Throws std::invalid_argument naming the field when the configuration is inconsistent.
  explicit Arena(ArenaConfig config);

  const ArenaConfig& config() const { return config_; }
  double length_m() const { return config_.x_max_m - config_.x_min_m; }
  double width_m() const { return config_.y_max_m - config_.y_min_m; }
  // True when a disc of radius margin_m at (x, y) lies inside the walls and corner triangles.
  bool inside(double x_m, double y_m, double margin_m = 0.0) const;
  bool in_safety_zone(double x_m, double y_m) const;
  // True when a disc of radius margin_m at (x, y) overlaps an obstacle.
  bool hits_obstacle(double x_m, double y_m, double margin_m = 0.0) const;
  // The inner faces of the walls and corner triangles: a closed polygon, counter-clockwise,
  // starting with the bottom side (y = y_min_m); each face ends where the next begins. Four
  // faces without corner triangles, eight with (side, corner, side, ...).
  std::vector<WallFace> walls() const;

 private:
  ArenaConfig config_;
};

}  // namespace herding_geometry
