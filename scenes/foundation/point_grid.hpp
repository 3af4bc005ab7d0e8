// Internal to the scenes library: a hash grid of points for "is any point closer than d?" queries,
// so that overlap checks and random placement cost O(n) for bounded density instead of all pairs.
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scenes/foundation/geometry.hpp"

namespace multinav::detail {

class PointGrid {
 public:
  /// `cell_m` must be positive and at least the largest distance later passed to find_closer_than.
  explicit PointGrid(double cell_m, std::size_t expected_points = 0) : cell_m_(cell_m) {
    cells_.reserve(expected_points);
  }

  void insert(int index, const Vec2& p) {
    cells_[key(cell_of(p.x()), cell_of(p.y()))].push_back({index, p});
  }

  /// The index of an inserted point strictly closer than `distance` to `p` (the first found, in a
  /// fixed order), or -1.
  int find_closer_than(const Vec2& p, double distance) const {
    const double limit2 = distance * distance;
    return find_first(p, [&](int, const Vec2& q) { return (q - p).squaredNorm() < limit2; });
  }
  /// The index of the first inserted point near `p` (in the 3 x 3 cells around it, in the same
  /// fixed order) for which `match(index, point)` holds, or -1: a per-pair distance (r_i + r_j)
  /// must not exceed the cell size.
  template <class Match>
  int find_first(const Vec2& p, Match match) const {
    const std::int64_t cx = cell_of(p.x());
    const std::int64_t cy = cell_of(p.y());
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(key(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const auto& [index, q] : it->second) {
          if (match(index, q)) return index;
        }
      }
    }
    return -1;
  }

 private:
  std::int64_t cell_of(double coordinate) const {
    return static_cast<std::int64_t>(std::floor(coordinate / cell_m_));
  }
  // Callers keep coordinates within the arena (<= 1e6 m), so cell numbers fit in 32 bits.
  static std::uint64_t key(std::int64_t cx, std::int64_t cy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
           static_cast<std::uint32_t>(cy);
  }

  double cell_m_;
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, Vec2>>> cells_;
};

}  // namespace multinav::detail
