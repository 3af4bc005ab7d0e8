#include "coordination/route.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace multinav {

namespace {

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

// The window of one search: cells of kRouteCellM from (x0, y0), nx by ny.
struct Window {
  double x0 = 0.0, y0 = 0.0;
  int nx = 1, ny = 1;

  Vec2 centre(int c) const {
    return Vec2(x0 + (c % nx + 0.5) * kRouteCellM, y0 + (c / nx + 0.5) * kRouteCellM);
  }
  int cell_of(const Vec2& p) const {
    const int i = std::clamp(static_cast<int>(std::floor((p.x() - x0) / kRouteCellM)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y() - y0) / kRouteCellM)), 0, ny - 1);
    return j * nx + i;
  }
};

}  // namespace

bool segment_clear(const Vec2& a, const Vec2& b, std::span<const RouteObstacle> obstacles) {
  for (const RouteObstacle& o : obstacles) {
    if (segment_distance(a, b, o.centre) < o.clearance_m) return false;
  }
  return true;
}

std::optional<Route> find_route(const Vec2& from, const Vec2& goal,
                                std::span<const RouteObstacle> obstacles, const RobotModel& model,
                                const Arena& arena, RouteBuffers& buf) {
  const double distance = (goal - from).norm();
  if (distance > kRouteRangeM) return std::nullopt;
  const Vec2 near_end = distance > kRouteBlockedWithinM
                            ? from + (goal - from) * (kRouteBlockedWithinM / distance)
                            : goal;
  if (segment_clear(from, near_end, obstacles)) return std::nullopt;

  double largest = 0.0;
  for (const RouteObstacle& o : obstacles) largest = std::max(largest, o.clearance_m);
  const double pad = 2.0 * largest + kRouteCellM;
  double x0 = std::min(from.x(), goal.x()) - pad, x1 = std::max(from.x(), goal.x()) + pad;
  double y0 = std::min(from.y(), goal.y()) - pad, y1 = std::max(from.y(), goal.y()) + pad;
  if (arena.known()) {
    x0 = std::max(x0, 0.0), y0 = std::max(y0, 0.0);
    x1 = std::min(x1, arena.w_m), y1 = std::min(y1, arena.h_m);
  }
  Window win{x0, y0, std::max(1, static_cast<int>(std::ceil((x1 - x0) / kRouteCellM))),
             std::max(1, static_cast<int>(std::ceil((y1 - y0) / kRouteCellM)))};
  const int cells = win.nx * win.ny;

  buf.blocked.assign(static_cast<std::size_t>(cells), 0);
  if (arena.known()) {
    for (int c = 0; c < cells; ++c) {
      if (arena.past_walls_m(win.centre(c), model.radius_m, Arena::kPlanGapM) > 0.0)
        buf.blocked[c] = 1;
    }
  }
  for (const RouteObstacle& o : obstacles) {
    const double r = o.clearance_m;
    const int i0 = std::max(0, static_cast<int>(std::floor((o.centre.x() - r - x0) / kRouteCellM)));
    const int i1 =
        std::min(win.nx - 1, static_cast<int>(std::floor((o.centre.x() + r - x0) / kRouteCellM)));
    const int j0 = std::max(0, static_cast<int>(std::floor((o.centre.y() - r - y0) / kRouteCellM)));
    const int j1 =
        std::min(win.ny - 1, static_cast<int>(std::floor((o.centre.y() + r - y0) / kRouteCellM)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const int c = j * win.nx + i;
        if ((win.centre(c) - o.centre).squaredNorm() < r * r) buf.blocked[c] = 1;
      }
    }
  }
  const int start = win.cell_of(from), target = win.cell_of(goal);
  buf.blocked[start] = 0;
  buf.blocked[target] = 0;

  // A* with 8 neighbours (no corner cutting); the heap orders by (estimate, cell), so ties break
  // the same way on every machine.
  const double inf = std::numeric_limits<double>::infinity();
  buf.cost.assign(static_cast<std::size_t>(cells), inf);
  buf.parent.assign(static_cast<std::size_t>(cells), -1);
  buf.heap.clear();
  // The octile distance: the exact cost to the target on an empty grid, so the search expands
  // little more than the cells along the route; it never overestimates (admissible).
  const int ti = target % win.nx, tj = target / win.nx;
  auto estimate = [&](int c) {
    const int di = std::abs(c % win.nx - ti), dj = std::abs(c / win.nx - tj);
    return (std::max(di, dj) + (std::sqrt(2.0) - 1.0) * std::min(di, dj)) * kRouteCellM;
  };
  const auto later = std::greater<std::pair<double, int>>();
  buf.cost[start] = 0.0;
  buf.heap.push_back({estimate(start), start});
  static constexpr int kSteps[8][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},
                                       {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  while (!buf.heap.empty()) {
    std::pop_heap(buf.heap.begin(), buf.heap.end(), later);
    const auto [f, c] = buf.heap.back();
    buf.heap.pop_back();
    if (c == target) break;
    if (f > buf.cost[c] + estimate(c) + 1e-9) continue;  // a stale entry
    const int ci = c % win.nx, cj = c / win.nx;
    for (const auto& step : kSteps) {
      const int ni = ci + step[0], nj = cj + step[1];
      if (ni < 0 || nj < 0 || ni >= win.nx || nj >= win.ny) continue;
      const int n = nj * win.nx + ni;
      if (buf.blocked[n]) continue;
      const bool diagonal = step[0] != 0 && step[1] != 0;
      if (diagonal && (buf.blocked[cj * win.nx + ni] || buf.blocked[nj * win.nx + ci])) continue;
      const double g = buf.cost[c] + (diagonal ? std::sqrt(2.0) : 1.0) * kRouteCellM;
      if (g + 1e-12 < buf.cost[n]) {
        buf.cost[n] = g;
        buf.parent[n] = c;
        buf.heap.push_back({g + estimate(n), n});
        std::push_heap(buf.heap.begin(), buf.heap.end(), later);
      }
    }
  }
  if (buf.cost[target] == inf) return std::nullopt;

  // The route through the cell centres, with the exact start and goal at its ends; then from the
  // start, the farthest route point in straight sight, repeatedly (string pulling).
  buf.cells.clear();
  for (int c = target; c != -1; c = buf.parent[c]) buf.cells.push_back(win.centre(c));
  std::reverse(buf.cells.begin(), buf.cells.end());
  buf.cells.front() = from;
  if (buf.cells.size() == 1) buf.cells.push_back(goal);
  buf.cells.back() = goal;
  const int last = static_cast<int>(buf.cells.size()) - 1;
  auto farthest_in_sight = [&](int from_k) {
    for (int k = last; k > from_k + 1; --k) {
      if (segment_clear(buf.cells[from_k], buf.cells[k], obstacles)) return k;
    }
    return from_k + 1;
  };
  int k = farthest_in_sight(0);
  Route route{buf.cells[k], 0.0};
  while (k < last) {
    const int next = farthest_in_sight(k);
    route.rest_m += (buf.cells[next] - buf.cells[k]).norm();
    k = next;
  }
  return route;
}

void RoutePlanner::update(Snapshot& robots, const Params& params, const Arena& arena) {
  for (RobotView& r : robots) {
    r.has_waypoint = false;
    r.route_rest_m = 0.0;
  }
  const ClearanceMargins margins = clearance_margins(params);
  if (!margins.routing) return;
  parked_points_.clear();
  parked_radii_.clear();
  double largest_parked = 0.0;
  for (const RobotView& r : robots) {
    if (r.phase != RobotPhase::parked) continue;
    parked_points_.push_back(r.state.p);
    parked_radii_.push_back(r.model.radius_m);
    largest_parked = std::max(largest_parked, r.model.radius_m);
  }
  if (parked_points_.empty()) return;
  parked_grid_.build(parked_points_, 2.0 * margins.route(largest_parked, largest_parked));
  for (RobotView& robot : robots) {
    if (robot.phase != RobotPhase::moving) continue;
    const Vec2 p = robot.state.p, goal = robot.goal;
    const double distance = (goal - p).norm();
    if (distance > kRouteRangeM) continue;
    // Every parked robot that can reach into the search window (find_route's padding), with the
    // largest clearance this robot keeps from one.
    const double clearance = margins.route(robot.model.radius_m, largest_parked);
    const double reach = 0.5 * distance + 1.5 * (2.0 * clearance + kRouteCellM) + clearance;
    obstacles_.clear();
    parked_grid_.for_each_within(0.5 * (p + goal), reach, [&](int k) {
      const Vec2& c = parked_points_[k];
      const double pair = margins.route(robot.model.radius_m, parked_radii_[k]);
      const double keep = std::min({pair, (c - p).norm() - 1e-6, (c - goal).norm() - 1e-6});
      if (keep > 0.0) obstacles_.push_back({c, keep});
    });
    if (const std::optional<Route> route =
            find_route(p, goal, obstacles_, robot.model, arena, buffers_)) {
      robot.has_waypoint = true;
      robot.waypoint = route->waypoint;
      robot.route_rest_m = route->rest_m;
    }
  }
}

}  // namespace multinav
