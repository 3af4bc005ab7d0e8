#include "coordination/cost.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>
#include <vector>

#include "engine/critical.hpp"
#include "engine/world.hpp"

namespace multinav {
namespace {

constexpr std::uint64_t kSaturated = std::numeric_limits<std::uint64_t>::max();

/// a * b, saturating (the estimate of a hostile scene must not wrap around to a small number).
std::uint64_t mul(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > kSaturated / a) return kSaturated;
  return a * b;
}
std::uint64_t add(std::uint64_t a, std::uint64_t b) {
  return b > kSaturated - a ? kSaturated : a + b;
}
/// A non-negative double as a count, saturating (NaN counts as saturated).
std::uint64_t count_of(double x) {
  if (!(x < 1.8e19)) return kSaturated;
  return x <= 0.0 ? 0 : static_cast<std::uint64_t>(std::ceil(x));
}

/// Upper bound of the neighbour-list entries for robots at `points`: with cells of the neighbour
/// radius, every neighbour of a robot is in its cell's 3 x 3 block.
std::uint64_t neighbor_bound(const std::vector<Vec2>& points, double radius) {
  std::unordered_map<std::uint64_t, std::uint64_t> cells;
  cells.reserve(points.size());
  auto key = [](std::int64_t cx, std::int64_t cy) {
    return (static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
  };
  // Arena sides are at most 1e6 m and radii positive, so cell indices fit in 32 bits unless the
  // radius is below 1e6 / 2^31 m; clamp the cell size to keep the key exact.
  const double cell = std::max(radius, 1e-3);
  for (const Vec2& p : points) {
    ++cells[key(static_cast<std::int64_t>(std::floor(p.x() / cell)),
                static_cast<std::int64_t>(std::floor(p.y() / cell)))];
  }
  std::uint64_t total = 0;
  for (const Vec2& p : points) {
    const auto cx = static_cast<std::int64_t>(std::floor(p.x() / cell));
    const auto cy = static_cast<std::int64_t>(std::floor(p.y() / cell));
    std::uint64_t around = 0;
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = cells.find(key(cx + dx, cy + dy));
        if (it != cells.end()) around += it->second;
      }
    }
    total = add(total, around - 1);  // not itself
  }
  return total;
}

}  // namespace

RunCost estimate_run_cost(const Scene& scene, const Params& params, const RunCostOptions& options) {
  RunCost cost;
  const auto robots = static_cast<std::uint64_t>(scene.robots.size());
  const std::uint64_t intervals = count_of(params.time_limit_s / params.dt_s);
  cost.physics_steps = add(count_of(params.time_limit_s * params.physics_hz), intervals);
  if (options.path_every_s > 0.0) {
    // One sample per spacing and interval boundary, and the start, while a robot is recorded: at
    // most until the time limit, and only the first interval for a robot that starts at its goal
    // (it parks there).
    const std::uint64_t moving =
        add(add(count_of(params.time_limit_s / options.path_every_s), intervals), 1);
    const std::uint64_t parked =
        add(count_of(std::min(params.dt_s, params.time_limit_s) / options.path_every_s), 2);
    for (const RobotSpec& r : scene.robots) {
      cost.path_samples = add(cost.path_samples, r.start == r.goal ? parked : moving);
    }
  }
  if (options.decisions) {
    // Re-picks and brakes answer another robot: a robot alone records its Strategy decision only.
    // A robot that starts on its goal is in its final approach (no Strategy decision, no re-pick
    // in the rounds) for its one interval before it parks: at most its Strategy decision and the
    // last line of defence's two.
    const std::uint64_t per_interval =
        robots > 1 ? add(static_cast<std::uint64_t>(std::max(params.rounds, 1)),
                         kExtraDecisionsPerInterval)
                   : 1;
    const std::uint64_t parked_once = robots > 1 ? 1 + kExtraDecisionsPerInterval : 1;
    for (const RobotSpec& r : scene.robots) {
      cost.decisions =
          add(cost.decisions, r.start == r.goal ? parked_once : mul(intervals, per_interval));
    }
  }
  cost.contacts = kMaxRecordedContacts;
  std::vector<Vec2> starts, goals;
  starts.reserve(scene.robots.size());
  goals.reserve(scene.robots.size());
  for (const RobotSpec& r : scene.robots) {
    starts.push_back(r.start);
    goals.push_back(r.goal);
  }
  const double radius =
      neighbor_radius(params, fleet_bounds(robot_models(scene, params, scene.name)));
  cost.neighbor_entries = std::max(neighbor_bound(starts, radius), neighbor_bound(goals, radius));

  cost.memory_bytes = add(kBaseBytes, mul(robots, kBytesPerRobot));
  cost.memory_bytes = add(cost.memory_bytes, mul(cost.neighbor_entries, kBytesPerNeighborEntry));
  if (options.report) {
    cost.memory_bytes = add(cost.memory_bytes, mul(cost.path_samples, kBytesPerPathSample));
    cost.memory_bytes = add(cost.memory_bytes, mul(cost.decisions, kBytesPerDecision));
    cost.memory_bytes = add(cost.memory_bytes, mul(cost.contacts, kBytesPerContact));
    cost.report_bytes =
        add(add(mul(cost.path_samples, kReportBytesPerSample), mul(robots, kReportBytesPerRobot)),
            add(mul(cost.decisions, kReportBytesPerDecision),
                mul(cost.contacts, kReportBytesPerContact)));
  } else {
    cost.memory_bytes = add(cost.memory_bytes, mul(cost.path_samples, kBytesPerPathSampleNoReport));
    cost.memory_bytes = add(cost.memory_bytes, mul(cost.decisions, kBytesPerDecisionNoReport));
    cost.memory_bytes = add(cost.memory_bytes, mul(cost.contacts, kBytesPerContactNoReport));
  }
  return cost;
}

std::string format_bytes(std::uint64_t bytes) {
  if (bytes == kSaturated) return "more than 16 EiB";
  static constexpr const char* kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 6) {
    value /= 1024.0;
    ++unit;
  }
  char buf[64];
  if (unit == 0) {
    std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
  } else {
    std::snprintf(buf, sizeof buf, "%.1f %s", value, kUnits[unit]);
  }
  return buf;
}

std::string check_run_cost(const RunCost& cost, const RunBudget& budget) {
  if (cost.physics_steps > budget.max_physics_steps) {
    return "the run needs up to " + std::to_string(cost.physics_steps) +
           " physics steps (time_limit_s * physics_hz), more than the budget of " +
           std::to_string(budget.max_physics_steps) +
           "; lower time_limit_s or physics_hz, or raise --max-steps";
  }
  if (budget.max_report_bytes != 0 && cost.report_bytes > budget.max_report_bytes) {
    return "the report could reach " + format_bytes(cost.report_bytes) + " (" +
           std::to_string(cost.path_samples) + " path samples, " + std::to_string(cost.decisions) +
           " decisions), more than the " + format_bytes(budget.max_report_bytes) +
           " that render reads; raise --path-every (0: no paths) or dt_s, or lower time_limit_s "
           "or rounds";
  }
  if (cost.memory_bytes > budget.max_memory_bytes) {
    return "the run needs up to " + format_bytes(cost.memory_bytes) + " of memory (" +
           std::to_string(cost.path_samples) + " path samples, " + std::to_string(cost.decisions) +
           " decisions, " + std::to_string(cost.neighbor_entries) +
           " neighbour-list entries: robots closer than the neighbour radius), more than the "
           "budget of " +
           format_bytes(budget.max_memory_bytes) +
           "; raise --path-every (0: no paths), lower time_limit_s, spread the robots out, or "
           "raise --max-memory";
  }
  return {};
}

}  // namespace multinav
