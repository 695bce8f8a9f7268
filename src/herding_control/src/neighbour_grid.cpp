#include "herding_control/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

namespace herding_control {

namespace {
// At most this many cells across: a reach tiny against the world gives bigger cells, which
// still hold every robot in reach.
constexpr long kMaxCellsAcross = 256;
}  // namespace

NeighbourGrid::NeighbourGrid(const WorldSnapshot& world, double reach_m, bool dogs_only)
    : world_(world), reach_m_(reach_m) {
  std::vector<std::size_t> kept;
  kept.reserve(world.robots.size());
  for (std::size_t i = 0; i < world.robots.size(); ++i) {
    if (!dogs_only || world.robots[i].role == Role::kDog) kept.push_back(i);
  }
  if (kept.empty()) {
    cell_start_.assign(2, 0);
    return;
  }
  double x1 = world.robots[kept.front()].position_m.x();
  double y1 = world.robots[kept.front()].position_m.y();
  x0_ = x1;
  y0_ = y1;
  for (std::size_t i : kept) {
    const Eigen::Vector2d& p = world.robots[i].position_m;
    x0_ = std::min(x0_, p.x());
    y0_ = std::min(y0_, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  const double extent_m = std::max(x1 - x0_, y1 - y0_);
  // A margin far above rounding: two points within reach are never two cells apart.
  cell_m_ = std::max({reach_m * (1.0 + 1e-9) + 1e-9, extent_m / kMaxCellsAcross, 1e-9});
  if (!std::isfinite(cell_m_)) cell_m_ = std::max(extent_m, 1.0) * 2.0;
  nx_ = cell_of(x1, x0_) + 1;
  ny_ = cell_of(y1, y0_) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_ * ny_);
  std::vector<std::size_t> cell_of_robot(kept.size());
  cell_start_.assign(cells + 1, 0);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Eigen::Vector2d& p = world.robots[kept[k]].position_m;
    cell_of_robot[k] = static_cast<std::size_t>(cell_of(p.y(), y0_) * nx_ + cell_of(p.x(), x0_));
    ++cell_start_[cell_of_robot[k] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(kept.size());
  std::vector<std::size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < kept.size(); ++k) order_[fill[cell_of_robot[k]]++] = kept[k];
  order_position_m_.resize(order_.size());
  for (std::size_t k = 0; k < order_.size(); ++k)
    order_position_m_[k] = world.robots[order_[k]].position_m;
}

long NeighbourGrid::cell_of(double v, double origin) const {
  const double c = std::floor((v - origin) / cell_m_);
  return c < 0 ? 0 : static_cast<long>(std::min(c, static_cast<double>(kMaxCellsAcross + 1)));
}

void NeighbourGrid::candidates(const Eigen::Vector2d& p, std::vector<std::size_t>* out) const {
  out->clear();
  // Cells of points up to one cell outside the robots' box are clamped to its border cells,
  // which are then the nearest ones: the 3 x 3 block round p's cell holds every robot in reach.
  const double cx = std::floor((p.x() - x0_) / cell_m_), cy = std::floor((p.y() - y0_) / cell_m_);
  if (!std::isfinite(cx) || !std::isfinite(cy)) return;
  const long ix = static_cast<long>(std::clamp(cx, -2.0, static_cast<double>(nx_ + 1)));
  const long iy = static_cast<long>(std::clamp(cy, -2.0, static_cast<double>(ny_ + 1)));
  for (long y = std::max(0L, iy - 1); y <= std::min(ny_ - 1, iy + 1); ++y) {
    for (long x = std::max(0L, ix - 1); x <= std::min(nx_ - 1, ix + 1); ++x) {
      const std::size_t c = static_cast<std::size_t>(y * nx_ + x);
      for (std::size_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        // The test perception makes, on the same difference: only those it could accept.
        if ((order_position_m_[k] - p).norm() <= reach_m_) out->push_back(order_[k]);
      }
    }
  }
  std::sort(out->begin(), out->end());
}

}  // namespace herding_control
