#include "coordination/progress.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/robot_model.hpp"

namespace multinav {
namespace {

// Times come from sums of interval lengths: equal times may differ in the last bits.
constexpr double kTimeEpsS = 1e-9;

void check_in(double value, double hi, const char* name) {
  if (!(value > 0.0 && value <= hi)) {
    throw std::invalid_argument("progress rule: " + std::string(name) + " = " +
                                std::to_string(value) + " is outside (0, " + std::to_string(hi) +
                                "]");
  }
}

}  // namespace

ProgressRule ProgressRule::of(const Params& params) {
  return {default_robot_model(params).radius_m, std::max(30.0, 4.0 * params.dt_s)};
}

void ProgressRule::check() const {
  check_in(progress_m, 1e3, "progress_m");
  check_in(window_s, 1e6, "window_s");
}

ProgressMonitor::ProgressMonitor(const Snapshot& start, double start_s, const ProgressRule& rule)
    : rule_(rule), t_s_(start_s), robots_(start.size()) {
  rule_.check();
  for (std::size_t i = 0; i < start.size(); ++i) {
    Track& r = robots_[i];
    r.home = start[i].goal;
    r.arrived = start[i].phase == RobotPhase::parked;
    r.position = start[i].state.p;
    r.reference_m = (r.home - r.position).norm();
    r.progress_s = start_s;
  }
}

void ProgressMonitor::observe(double t_s, const Snapshot& robots, std::span<const int> blockers) {
  if (robots.size() != robots_.size() || (!blockers.empty() && blockers.size() != robots.size())) {
    throw std::invalid_argument("ProgressMonitor::observe: " + std::to_string(robots.size()) +
                                " robots and " + std::to_string(blockers.size()) +
                                " blockers for a monitor of " + std::to_string(robots_.size()));
  }
  t_s_ = t_s;
  const double window_start = t_s - rule_.window_s - kTimeEpsS;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    Track& r = robots_[i];
    const RobotView& robot = robots[i];
    r.position = robot.state.p;
    const double distance = (r.home - robot.state.p).norm();
    if (robot.phase == RobotPhase::parked && robot.goal == r.home) {
      r.arrived = true;
      r.blockers.clear();
      continue;
    }
    if (r.arrived) {
      // It left its home to make way: its progress counts afresh from here.
      r.arrived = false;
      r.reference_m = distance;
      r.progress_s = t_s;
    }
    if (distance <= r.reference_m - rule_.progress_m) {
      r.reference_m = distance;
      r.progress_s = t_s;
      r.blockers.clear();
    }
    const int b = blockers.empty() ? -1 : blockers[i];
    if (b >= 0 && b != static_cast<int>(i)) {
      const auto it = std::find_if(r.blockers.begin(), r.blockers.end(),
                                   [&](const Seen& s) { return s.robot == b; });
      if (it == r.blockers.end()) {
        r.blockers.push_back({b, t_s});
      } else {
        it->t_s = t_s;
      }
    }
    std::erase_if(r.blockers, [&](const Seen& s) { return s.t_s < window_start; });
  }
}

bool ProgressMonitor::stuck(int i) const {
  const Track& r = robots_[i];
  return !r.arrived && t_s_ - r.progress_s >= rule_.window_s - kTimeEpsS;
}

std::vector<int> ProgressMonitor::behind(int i) const {
  std::vector<int> out;
  out.reserve(robots_[i].blockers.size());
  for (const Seen& s : robots_[i].blockers) out.push_back(s.robot);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<StuckRobot> ProgressMonitor::stuck_robots() const {
  std::vector<StuckRobot> out;
  for (int i = 0; i < size(); ++i) {
    if (!stuck(i)) continue;
    out.push_back({i, robots_[i].position, robots_[i].progress_s, behind(i)});
  }
  return out;
}

std::vector<std::vector<int>> ProgressMonitor::stuck_groups() const {
  // Tarjan's strongly connected components, iterative, over the stuck robots and their edges to
  // the stuck robots they are behind, visited in index order (so the result is the same every
  // time).
  const int n = size();
  std::vector<std::vector<int>> edges(n);
  for (int i = 0; i < n; ++i) {
    if (!stuck(i)) continue;
    for (int j : behind(i)) {
      if (stuck(j)) edges[i].push_back(j);
    }
  }
  std::vector<int> index(n, -1), low(n, 0);
  std::vector<char> on_stack(n, 0);
  std::vector<int> stack;
  std::vector<std::pair<int, std::size_t>> calls;  // (robot, next edge)
  std::vector<std::vector<int>> groups;
  int counter = 0;
  for (int root = 0; root < n; ++root) {
    if (!stuck(root) || index[root] >= 0) continue;
    calls.push_back({root, 0});
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!calls.empty()) {
      auto& [v, next] = calls.back();
      if (next < edges[v].size()) {
        const int w = edges[v][next++];
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          calls.push_back({w, 0});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const int done = v;
      calls.pop_back();
      if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[done]);
      if (low[done] != index[done]) continue;
      std::vector<int> group;
      int w = -1;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = 0;
        group.push_back(w);
      } while (w != done);
      if (group.size() < 2) continue;
      std::sort(group.begin(), group.end());
      groups.push_back(std::move(group));
    }
  }
  std::sort(groups.begin(), groups.end());
  return groups;
}

}  // namespace multinav
