// Uniform-grid neighbour search: O(n) to build, O(k) per query for bounded density. Used for the
// critical-robot test, neighbour lists of planners and the clearance probe; never all pairs.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "scenes/foundation/geometry.hpp"

namespace multinav {

class SpatialGrid {
 public:
  /// Rebuilds the grid over `points` with square cells of `cell_size` [m] (> 0). The cell size is
  /// enlarged if the points' extent would need more than 4 n + 64 cells, so memory stays linear.
  void build(std::span<const Vec2> points, double cell_size);

  /// Calls f(index) for every point within `radius` of `q` (distance <= radius), in increasing
  /// index order within each cell; the visiting order is deterministic.
  template <class F>
  void for_each_within(const Vec2& q, double radius, F&& f) const {
    if (points_.empty()) return;
    const double r2 = radius * radius;
    const int cx0 = cell_x(q.x() - radius), cx1 = cell_x(q.x() + radius);
    const int cy0 = cell_y(q.y() - radius), cy1 = cell_y(q.y() + radius);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) {
        const int c = cy * nx_ + cx;
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const int idx = sorted_[k];
          if ((points_[idx] - q).squaredNorm() <= r2) f(idx);
        }
      }
    }
  }

  /// Calls f(i, j, distance) once for every unordered pair (i < j) closer than `cell_size()`.
  template <class F>
  void for_each_close_pair(F&& f) const {
    const double r2 = cell_size_ * cell_size_;
    for (int cy = 0; cy < ny_; ++cy) {
      for (int cx = 0; cx < nx_; ++cx) {
        const int c = cy * nx_ + cx;
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const int i = sorted_[k];
          // Same cell (later entries) and the four "forward" neighbour cells: each pair once.
          for (int m = k + 1; m < cell_start_[c + 1]; ++m) visit(i, sorted_[m], r2, f);
          static constexpr int kForward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
          for (const auto& d : kForward) {
            const int nx = cx + d[0], ny = cy + d[1];
            if (nx < 0 || nx >= nx_ || ny >= ny_) continue;
            const int nc = ny * nx_ + nx;
            for (int m = cell_start_[nc]; m < cell_start_[nc + 1]; ++m) visit(i, sorted_[m], r2, f);
          }
        }
      }
    }
  }

  double cell_size() const { return cell_size_; }

 private:
  template <class F>
  void visit(int a, int b, double r2, F& f) const {
    const double d2 = (points_[a] - points_[b]).squaredNorm();
    if (d2 < r2) {
      if (a < b) {
        f(a, b, std::sqrt(d2));
      } else {
        f(b, a, std::sqrt(d2));
      }
    }
  }
  int cell_x(double x) const { return clamp_cell(std::floor((x - origin_.x()) * inv_cell_), nx_); }
  int cell_y(double y) const { return clamp_cell(std::floor((y - origin_.y()) * inv_cell_), ny_); }
  static int clamp_cell(double c, int n) {
    if (!(c > 0.0)) return 0;  // also maps NaN to a valid cell
    if (c >= n - 1) return n - 1;
    return static_cast<int>(c);
  }

  std::vector<Vec2> points_;
  std::vector<int> cell_start_;
  std::vector<int> sorted_;
  Vec2 origin_ = Vec2::Zero();
  double cell_size_ = 1.0, inv_cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
};

}  // namespace multinav
