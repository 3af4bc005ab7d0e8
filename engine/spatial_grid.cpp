#include "engine/spatial_grid.hpp"

#include <algorithm>

namespace multinav {

void SpatialGrid::build(std::span<const Vec2> points, double cell_size) {
  points_.assign(points.begin(), points.end());
  const int n = static_cast<int>(points_.size());
  Vec2 lo(0.0, 0.0), hi(0.0, 0.0);
  if (n > 0) {
    lo = hi = points_[0];
    for (const Vec2& p : points_) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  origin_ = lo;
  cell_size_ = cell_size > 0.0 ? cell_size : 1.0;
  const double max_cells = 4.0 * n + 64.0;
  auto cells_for = [&](double cs) {
    return (std::floor((hi.x() - lo.x()) / cs) + 1.0) * (std::floor((hi.y() - lo.y()) / cs) + 1.0);
  };
  while (cells_for(cell_size_) > max_cells) cell_size_ *= 2.0;
  inv_cell_ = 1.0 / cell_size_;
  nx_ = static_cast<int>(std::floor((hi.x() - lo.x()) * inv_cell_)) + 1;
  ny_ = static_cast<int>(std::floor((hi.y() - lo.y()) * inv_cell_)) + 1;

  // Counting sort of point indices by cell: stable, so indices stay increasing within a cell.
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  std::vector<int> cell_of(n);
  for (int i = 0; i < n; ++i) {
    cell_of[i] = cell_y(points_[i].y()) * nx_ + cell_x(points_[i].x());
    ++cell_start_[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  sorted_.assign(n, 0);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) sorted_[fill[cell_of[i]]++] = i;
}

}  // namespace multinav
