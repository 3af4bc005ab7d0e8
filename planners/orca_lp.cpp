#include "planners/orca_lp.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "scenes/foundation/rng.hpp"

namespace multinav {
namespace {

// Below this a denominator counts as zero (parallel boundaries) [m/s].
constexpr double kParallel = 1e-12;

/// Unit direction along a half-plane's boundary.
Vec2 along(const HalfPlane& h) {
  return Vec2(-h.normal.y(), h.normal.x());
}

/// The objective of a 2-D program: the point closest to `target`, or (when `furthest`) the point
/// furthest along the unit direction `target`.
struct Objective {
  Vec2 target;
  bool furthest = false;
};

// One step of the incremental method: the optimum on the boundary of plane order[k], inside the
// disc and the planes order[0..k). False when that boundary piece is empty.
bool solve_on_boundary(const HalfPlane* planes, const int* order, int k, double radius,
                       const Objective& objective, Vec2& result) {
  const HalfPlane& h = planes[order[k]];
  const Vec2 d = along(h);
  // The boundary point h.point + t d lies in the disc for t in [-b - s, -b + s].
  const double b = h.point.dot(d);
  const double disc = b * b + radius * radius - h.point.squaredNorm();
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  double lo = -b - s, hi = -b + s;
  for (int m = 0; m < k; ++m) {
    const HalfPlane& g = planes[order[m]];
    // g holds where (g.normal . d) t >= g.normal . (g.point - h.point).
    const double coefficient = g.normal.dot(d);
    const double bound = g.normal.dot(g.point - h.point);
    if (std::abs(coefficient) <= kParallel) {
      if (bound > 0.0) return false;  // parallel, and h's boundary lies wholly outside g
      continue;
    }
    const double t = bound / coefficient;
    if (coefficient > 0.0) {
      lo = std::max(lo, t);
    } else {
      hi = std::min(hi, t);
    }
    if (lo > hi) return false;
  }
  const double t = objective.furthest ? (objective.target.dot(d) > 0.0 ? hi : lo)
                                      : std::clamp((objective.target - h.point).dot(d), lo, hi);
  result = h.point + t * d;
  return true;
}

// The 2-D program over planes order[0..count): returns count on success, else the position in
// `order` of the plane that left nothing (result then satisfies the planes before it).
int solve_2d(const HalfPlane* planes, const int* order, int count, double radius,
             const Objective& objective, Vec2& result) {
  if (objective.furthest) {
    result = objective.target * radius;
  } else if (objective.target.squaredNorm() > radius * radius) {
    result = objective.target.normalized() * radius;
  } else {
    result = objective.target;
  }
  for (int k = 0; k < count; ++k) {
    if (planes[order[k]].violation(result) > 0.0) {
      const Vec2 kept = result;
      if (!solve_on_boundary(planes, order, k, radius, objective, result)) {
        result = kept;
        return k;
      }
    }
  }
  return count;
}

// The 3-D program: minimise delta over (v, delta) with |v| <= radius, the hard planes
// order[0..hard) holding and every soft plane violated by at most delta. Incremental like the 2-D
// one: `result` satisfies order[0..begin) exactly; when a soft plane is violated by more than the
// current delta, the new optimum makes it the most violated one, which is a 2-D program on the
// set where its violation is at least every earlier soft plane's (their bisectors), moving as far
// into it as possible.
void solve_3d(const HalfPlane* planes, const int* order, int count, int hard, int begin,
              double radius, OrcaLpScratch& scratch, Vec2& result) {
  double delta = 0.0;
  for (int k = std::max(begin, hard); k < count; ++k) {
    const HalfPlane& h = planes[order[k]];
    if (h.violation(result) <= delta) continue;
    scratch.projected.clear();
    for (int m = 0; m < hard; ++m) scratch.projected.push_back(planes[order[m]]);
    for (int m = hard; m < k; ++m) {
      const HalfPlane& g = planes[order[m]];
      // violation_g(v) <= violation_h(v)  <=>  (g.n - h.n) . v >= g.n . g.p - h.n . h.p
      const Vec2 n = g.normal - h.normal;
      const double length = n.norm();
      // Same orientation: the two violations differ by a constant, and g (processed before,
      // within delta) is the less violated one, so g adds nothing.
      if (length <= kParallel) continue;
      const double c = (g.normal.dot(g.point) - h.normal.dot(h.point)) / length;
      scratch.projected.push_back({n / length * c, n / length});
    }
    const int size = static_cast<int>(scratch.projected.size());
    scratch.identity.resize(scratch.projected.size());
    std::iota(scratch.identity.begin(), scratch.identity.end(), 0);
    const Vec2 kept = result;
    // Failure is rounding only (the previous result is a feasible point of this program): keep it.
    if (solve_2d(scratch.projected.data(), scratch.identity.data(), size, radius, {h.normal, true},
                 result) < size) {
      result = kept;
    }
    delta = h.violation(result);
  }
}

// Fisher-Yates over [first, last) with our own mapping of random bits (Rng::below).
void shuffle(std::vector<int>& v, int first, int last, Rng& rng) {
  for (int i = last - 1; i > first; --i) {
    const int j = first + static_cast<int>(rng.below(static_cast<std::uint64_t>(i - first + 1)));
    std::swap(v[i], v[j]);
  }
}

}  // namespace

OrcaLpResult solve_orca_lp(std::span<const HalfPlane> planes, int hard_count, double max_speed,
                           const Vec2& preferred, std::uint64_t seed, OrcaLpScratch& scratch) {
  const int n = static_cast<int>(planes.size());
  int hard = std::clamp(hard_count, 0, n);
  scratch.order.resize(planes.size());
  std::iota(scratch.order.begin(), scratch.order.end(), 0);
  // Hard planes first (the 3-D program needs them satisfied before any soft one), each group in a
  // seeded random order: the incremental method's expected linear time holds for any input.
  Rng rng(seed);
  shuffle(scratch.order, 0, hard, rng);
  shuffle(scratch.order, hard, n, rng);

  OrcaLpResult out;
  const int ok =
      solve_2d(planes.data(), scratch.order.data(), n, max_speed, {preferred, false}, out.velocity);
  if (ok == n) return out;
  out.feasible = false;
  int begin = ok;
  // The hard planes alone leave nothing inside the disc (a robot pressed into a wall faster
  // than it may move): then every plane is soft.
  if (ok < hard) {
    hard = 0;
    begin = 0;
  }
  solve_3d(planes.data(), scratch.order.data(), n, hard, begin, max_speed, scratch, out.velocity);
  for (int k = hard; k < n; ++k) {
    out.max_violation =
        std::max(out.max_violation, planes[scratch.order[k]].violation(out.velocity));
  }
  return out;
}

}  // namespace multinav
