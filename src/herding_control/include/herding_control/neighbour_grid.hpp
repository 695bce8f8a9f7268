// A uniform grid over one WorldSnapshot's robots, for many observers that each look a short
// way (the sheep process's flock): the robots that may lie within reach of a point without
// measuring every robot of the world. Built once per tick.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "herding_control/world_snapshot.hpp"

namespace herding_control {

class NeighbourGrid {
 public:
  // Cells at least reach_m wide (wider when the world is large against the reach, so the grid
  // stays small); `world` must outlive the grid.
  // `dogs_only`: only the dogs are kept (for observers that react to dogs alone, such as the
  // paper's sheep: a dense flock's neighbour search is then skipped).
  NeighbourGrid(const WorldSnapshot& world, double reach_m, bool dogs_only = false);

  // Indices into world.robots, ascending (so in id order), of the robots within reach_m of
  // `p` (|position - p| <= reach_m, as perception computes it). Replaces *out.
  void candidates(const Eigen::Vector2d& p, std::vector<std::size_t>* out) const;

  const WorldSnapshot& world() const { return world_; }
  double reach_m() const { return reach_m_; }

 private:
  long cell_of(double v, double origin) const;

  const WorldSnapshot& world_;
  double reach_m_;
  double cell_m_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;
  long nx_ = 1, ny_ = 1;
  std::vector<std::size_t> cell_start_;  // robots of cell c: order_[cell_start_[c] .. [c + 1])
  std::vector<std::size_t> order_;       // robot indices by cell, ascending within a cell
  std::vector<Eigen::Vector2d> order_position_m_;  // their positions, contiguous for the scan
};

}  // namespace herding_control
