#include "coordination/interval_planner.hpp"

#include <algorithm>
#include <cmath>

#include "coordination/partial_coordination.hpp"
#include "scenes/foundation/parallel.hpp"

namespace multinav {

std::string_view role_name(Role role) {
  switch (role) {
    case Role::free:
      return "free";
    case Role::zero:
      return "zero";
    case Role::partial:
      return "partial";
  }
  return "free";
}

namespace {

enum class Kind { parked, approach, free, planned };

// fn(i) for every robot i, on the run's pool when it has one. fn(i) writes only robot i's
// results and reads only what the phase froze before, so the thread count never shows.
void for_each_robot(ThreadPool* pool, int n, const std::function<void(int)>& fn) {
  if (pool) {
    pool->parallel_for(n, fn);
  } else {
    for (int i = 0; i < n; ++i) fn(i);
  }
}

// A free robot heads for its goal at a_max; when the goal distance falls to the final-approach
// range inside the interval, the approach begins right there instead of at the next decision, so
// a long interval (paper: 16 s covers up to 4.8 m) never overshoots the goal [ours].
// The approach point is looked for on the unchecked segment first: a long interval's segment
// runs on past the goal, out of the arena beyond the point where the approach takes over, and
// that must not turn it into a violation (seen: dt 120 s, and goals near a wall at dt 16 s).
RobotPlan free_plan(const RobotView& robot, const Params& params, const Arena& arena) {
  RobotPlan plan;
  const int steps = params.check_steps(params.dt_s);
  const double turn = std::abs(wrap_angle(robot.goal_heading() - robot.state.heading));
  if (turn <= params.omega_max_rad_s() * params.dt_s + 1e-9) {
    const Trajectory raw = make_segment(robot.state, robot.goal_heading(), params.a_max,
                                        plan_length_s(params), params);
    for (int k = 1; k <= steps; ++k) {
      const double t = params.dt_s * k / steps;
      const RobotState s = raw.state_at(t);
      if (!in_approach_range((robot.goal - s.p).norm(), s.v, params)) continue;
      Trajectory path = raw.truncated(t);
      path.append_all(make_approach(s, robot.goal, params));
      if (leaves_arena(path, params, arena, Arena::kPlanGapM)) break;
      plan.path = path;
      plan.approach = true;
      return plan;
    }
  }
  const CheckedPath seg = checked_segment(robot, robot.goal_heading(), params.a_max, params, arena);
  plan.path = seg.path;
  plan.violations = seg.violations;
  for (int k = 1; k <= steps; ++k) {
    const double t = params.dt_s * k / steps;
    const RobotState s = seg.path.state_at(t);
    if (in_approach_range((robot.goal - s.p).norm(), s.v, params)) {
      plan.path = seg.path.truncated(t);
      plan.path.append_all(make_approach(s, robot.goal, params));
      plan.approach = true;
      break;
    }
  }
  return plan;
}

// Right of way in decision rounds: robots in their end game first (they are about to park), then
// the lower id (the SPEC's tie rule: the higher id yields).
bool gives_way(const RobotView& self, const RobotView& other, const Params& params) {
  const bool mine = in_end_game(self, params), theirs = in_end_game(other, params);
  if (mine != theirs) return theirs;
  return other.id < self.id;
}

// The last line of defence (scored coordination) [ours]: a plan whose part inside this interval
// still breaks the separation from the plan of a robot it gives way to (or of one that already
// braked) is not executed; its robot brakes at b_max instead (a braking robot stays on its old
// line, behind where it planned to be). Robots are stopped in synchronous passes until no such
// conflict is left, each at most once, so the result does not depend on the order of robots.
// Recorded as a decision of the round after the last, with the most threatening robot as the
// critical one.
// `stale[i]`: robot i's plan changed since the book last sampled it.
void brake_where_unsafe(ThreadPool* pool, const Snapshot& robots, const NeighborLists& neighbors,
                        const Params& params, int interval, PathBook& book,
                        std::vector<RobotPlan>& plans, const std::vector<char>& stale,
                        std::vector<Decision>* decisions) {
  const int n = static_cast<int>(robots.size());
  const int committed = std::min(book.count(), params.check_steps(params.dt_s, 1e-9) + 1);
  std::vector<char> braked(n, 0);
  for_each_robot(pool, n, [&](int i) {
    if (stale[i]) book.set(i, plans[i].path);
  });
  std::vector<int> threat(n, -1);
  // Braked in the previous pass. After the first pass a robot's threat can only have changed if
  // a neighbour has just braked: its own path and every other input are as in that pass.
  std::vector<char> just_braked(n, 0);
  for (int pass = 0; pass < n; ++pass) {
    for_each_robot(pool, n, [&](int i) {
      threat[i] = -1;
      if (braked[i] || robots[i].phase == RobotPhase::parked) return;
      const std::span<const int> near = neighbors.of(i);
      if (pass > 0 && std::none_of(near.begin(), near.end(), [&](int j) { return just_braked[j]; }))
        return;
      double worst_ratio = 1.0;
      for (int j : neighbors.of(i)) {
        if (!braked[j] && !gives_way(robots[i], robots[j], params)) continue;
        const double ratio =
            clearance_ratio(book.samples(i).first(committed), book.samples(j).first(committed),
                            required_clearance(robots[i], robots[j], params));
        if (ratio < worst_ratio) {
          worst_ratio = ratio;
          threat[i] = j;
        }
      }
    });
    if (std::all_of(threat.begin(), threat.end(), [](int j) { return j < 0; })) return;
    for (int i = 0; i < n; ++i) {
      just_braked[i] = threat[i] >= 0;
      if (threat[i] < 0) continue;
      const RobotView& robot = robots[i];
      braked[i] = 1;
      plans[i].path = make_stop(robot.state, robot.goal_heading(), plan_length_s(params), params);
      plans[i].approach = false;
      plans[i].choice = {};
      book.set(i, plans[i].path);
      if (decisions) {
        const Vec2 r = robots[threat[i]].state.p - robot.state.p;
        decisions->push_back({interval, params.rounds, i, threat[i], r.norm(),
                              wrap_angle(heading_of(r) - robot.goal_heading()),
                              wrap_angle(robot.state.heading - robot.goal_heading()), -params.b_max,
                              Role::partial});
      }
    }
  }
}

}  // namespace

std::vector<RobotPlan> plan_interval(const IntervalContext& context, const Snapshot& robots,
                                     std::span<const RobotMemory> memory,
                                     std::vector<Decision>* decisions) {
  const Params& params = context.params;
  const Arena& arena = context.arena;
  const int n = static_cast<int>(robots.size());
  const bool scored = params.partial_coordination == PartialCoordination::scored;
  const PlannerTraits traits = context.planner.traits();

  SpatialGrid grid;
  NeighborLists neighbors;
  find_neighbors(robots, params, grid, neighbors);

  // Phase 1: every robot's most critical robot, from the frozen snapshot.
  std::vector<CriticalInfo> critical(n);
  std::vector<Kind> kind(n, Kind::free);
  ThreadPool* const pool = context.pool;
  for_each_robot(pool, n, [&](int i) {
    const RobotView& robot = robots[i];
    if (robot.phase == RobotPhase::parked) {
      kind[i] = Kind::parked;
      return;
    }
    // Scored coordination keeps the end game committed: a robot braking onto its goal has right
    // of way (others give way to it in the rounds), so it is never pushed off its goal [ours].
    if (robot.phase == RobotPhase::approach && (!params.approach_sees_others || scored)) {
      kind[i] = Kind::approach;
      return;
    }
    if (scored && in_approach_range(robot.goal_distance(), robot.state.v, params)) return;
    critical[i] = most_critical(robots, i, neighbors.of(i), params);
    if (critical[i].critical >= 0) {
      kind[i] = Kind::planned;
    } else if (robot.phase == RobotPhase::approach) {
      kind[i] = Kind::approach;
    } else if (traits.plans_every_interval &&
               !in_approach_range(robot.goal_distance(), robot.state.v, params)) {
      kind[i] = Kind::planned;  // e.g. ORCA: its constraints hold only if applied every decision
    }
  });

  // Phase 2: plans without coordination.
  std::vector<RobotPlan> plans(n);
  std::vector<PlanCommand> command(n);
  std::vector<Role> role(n, Role::free);
  const double theta_max = params.theta_max_rad();
  auto request_of = [&](int i) {
    const CriticalInfo& c = critical[i];
    return PlanRequest{params,          robots,           i,
                       c.critical,      c.distance_m,     c.angle_rad,
                       neighbors.of(i), context.interval, arena};
  };
  for_each_robot(pool, n, [&](int i) {
    const RobotView& robot = robots[i];
    switch (kind[i]) {
      case Kind::parked:
        plans[i].path = Trajectory(robot.state);
        break;
      case Kind::approach:
        plans[i].path = memory[i].approach;
        plans[i].approach = true;
        break;
      case Kind::free:
        if (in_approach_range(robot.goal_distance(), robot.state.v, params)) {
          plans[i].path = make_approach(robot.state, robot.goal, params);
          plans[i].approach = true;
        } else {
          plans[i] = free_plan(robot, params, arena);
        }
        break;
      case Kind::planned:
        command[i] = context.planner.plan(request_of(i));  // raw: the observer sees it first
        break;
    }
  });
  // The observer sees every planner call in robot order, on the calling thread.
  for (int i = 0; i < n; ++i) {
    if (kind[i] != Kind::planned) continue;
    if (context.observer) context.observer(request_of(i), command[i]);
    command[i].deviation_rad = std::clamp(command[i].deviation_rad, -theta_max, theta_max);
    command[i].accel =
        std::clamp(command[i].accel, traits.may_brake ? -params.b_max : params.a_min, params.a_max);
  }

  // Phase 3: roles (SPEC 7). A conflict is two robots that are each other's most critical.
  for (int i = 0; i < n; ++i) {
    if (kind[i] != Kind::planned) continue;
    const int j = critical[i].critical;
    if (j < 0) continue;  // planned every interval without a critical robot: free
    const bool mutual = kind[j] == Kind::planned && critical[j].critical == i;
    if (context.strategy == Strategy::one) {
      role[i] = mutual ? Role::zero : Role::free;
      continue;
    }
    if (params.yield_to_parked && robots[j].phase != RobotPhase::moving) {
      role[i] = Role::partial;
    } else if (mutual) {
      const double mine = std::abs(command[i].deviation_rad);
      const double theirs = std::abs(command[j].deviation_rad);
      const bool yields = mine > theirs || (mine == theirs && robots[i].id > robots[j].id);
      role[i] = yields ? Role::partial : Role::zero;
    }
  }

  // Phase 4: every planned robot's own plan, checked against the constraints. The path goes
  // into plans[i]; only the heading and acceleration (what decisions record) are kept aside.
  struct Chosen {
    double heading = 0.0, accel = 0.0;
  };
  std::vector<Chosen> chosen(n);
  for_each_robot(pool, n, [&](int i) {
    if (kind[i] != Kind::planned) return;
    const RobotView& robot = robots[i];
    CheckedPath seg = checked_segment(robot, robot.goal_heading() + command[i].deviation_rad,
                                      command[i].accel, params, arena);
    chosen[i] = {seg.heading, seg.accel};
    plans[i].path = seg.path;
    plans[i].violations = seg.violations;
  });

  // Phase 5: yielding robots re-pick their heading against the others' phase-4 plans.
  PathBook book;
  const bool sampled = params.partial_coordination == PartialCoordination::sampled;
  if (sampled || scored || (context.strategy == Strategy::two && params.rounds > 1)) {
    book.reset(n, params);
    for_each_robot(pool, n, [&](int i) { book.set(i, plans[i].path); });
  }
  // Scored and sampled re-picks read the others' phase-4 plans through the book only, so each
  // robot's plan is replaced in place; tangent coordination reads the other's plan itself, from
  // this frozen copy.
  const bool tangent = !sampled && !scored;
  const std::vector<RobotPlan> frozen = tangent ? plans : std::vector<RobotPlan>();
  // A robot whose sampled re-pick found no clear path: whoever has right of way over it re-picks
  // too in the next decision round, as it cannot get out of the way alone [ours].
  std::vector<char> stuck(n, 0);
  // The accelerations coordination works with: the planner's, or a_max for a free robot.
  auto planned_accel = [&](int i) {
    return kind[i] == Kind::planned ? command[i].accel : params.a_max;
  };
  // Scored: the choice, which the next interval's hysteresis reads.
  auto scored_repick = [&](int i, const CheckedPath& own, RobotPlan& plan) {
    const SampledChoice choice = scored_motion(robots, i, planned_accel(i), own, neighbors.of(i),
                                               book, memory[i].previous, params, arena);
    if (!choice.own) {
      plan.choice = {true, choice.path.heading,
                     wrap_angle(choice.path.heading - robots[i].goal_heading())};
    }
    plan.path = choice.path.path;
    plan.approach = choice.approach;
    return choice;
  };
  for_each_robot(pool, n, [&](int i) {
    RobotPlan& plan = plans[i];
    if (scored && context.strategy == Strategy::two && kind[i] != Kind::parked &&
        kind[i] != Kind::approach && !plan.approach) {
      // Scored (Strategy 2): yielding robots, and any robot whose plan would leave the arena
      // within the look-ahead, take the best safe motion; the planner's command comes first.
      const bool planned = kind[i] == Kind::planned;
      const CheckedPath own =
          planned ? CheckedPath{plan.path, chosen[i].heading, chosen[i].accel, plan.violations}
                  : CheckedPath{plan.path, robots[i].goal_heading(), params.a_max, 0};
      const bool inside = keeps_clear(robots, i, own.path, {}, book, params, arena);
      if (role[i] != Role::partial && inside) return;
      const int own_violations = plan.violations;
      const SampledChoice choice = scored_repick(i, own, plan);
      if (planned) chosen[i] = {choice.path.heading, choice.path.accel};
      stuck[i] = !choice.clear;
      plan.violations = std::max(own_violations, choice.path.violations);
      return;
    }
    if (role[i] != Role::partial) return;
    const RobotView& robot = robots[i];
    CheckedPath repicked;
    if (sampled) {
      SampledChoice choice =
          sampled_heading(robots, i, command[i].accel, neighbors.of(i), book, params, arena);
      repicked = std::move(choice.path);
      stuck[i] = !choice.clear;
    } else {
      const int j = critical[i].critical;
      const Vec2 other_velocity = frozen[j].path.state_at(params.dt_s).velocity();
      const double heading =
          tangent_heading(robot, command[i].accel, robots[j], other_velocity, params);
      repicked = checked_segment(robot, heading, command[i].accel, params, arena);
    }
    chosen[i] = {repicked.heading, repicked.accel};
    plan.path = repicked.path;
    plan.violations = repicked.violations;
  });

  if (decisions) {
    for (int i = 0; i < n; ++i) {
      if (kind[i] != Kind::planned) continue;
      const CriticalInfo& c = critical[i];
      decisions->push_back({context.interval, 0, i, c.critical, c.distance_m, c.angle_rad,
                            wrap_angle(chosen[i].heading - robots[i].goal_heading()),
                            chosen[i].accel, role[i]});
    }
  }

  // Decision rounds (safe, after Strategy 2 only): robots whose chosen paths still come too close
  // re-pick by sampling, all from the previous round's paths (two-phase: order-independent). Of
  // each close pair only the one that gives way re-picks: when both did, two robots blocking each
  // other both stopped, every interval, forever [ours].
  // A robot's plan changes only when it re-picks: the book re-samples only those (stale).
  const int rounds = context.strategy == Strategy::two ? params.rounds : 1;
  std::vector<char> stale(n, 1);
  // Per robot: whether it re-picked in this round, and its decision; concatenated in robot order.
  std::vector<char> repicked(n, 0);
  std::vector<Decision> repick(n);
  // Whose inputs to the conflict search changed in the previous round (its plan or whether it
  // is stuck): a robot none of whose neighbours, nor itself, changed finds what it found then,
  // which was no conflict (else it re-picked and changed), so it is not searched again.
  std::vector<char> touched(n, 1);
  for (int round = 1; round < rounds; ++round) {
    for_each_robot(pool, n, [&](int i) {
      if (stale[i]) book.set(i, plans[i].path);
    });
    std::vector<char> next_stuck(n, 0);
    // Each robot reads the others only through the book and `stuck` (the previous round's), so
    // its plan is replaced in place.
    for_each_robot(pool, n, [&](int i) {
      repicked[i] = 0;
      if (robots[i].phase != RobotPhase::moving || plans[i].approach) return;
      const std::span<const int> near = neighbors.of(i);
      if (!touched[i] && std::none_of(near.begin(), near.end(), [&](int j) { return touched[j]; }))
        return;
      int worst = -1;
      double worst_ratio = 1.0;
      for (int j : neighbors.of(i)) {
        if (!stuck[j] && !gives_way(robots[i], robots[j], params)) continue;
        const double ratio = clearance_ratio(book.samples(i), book.samples(j),
                                             required_clearance(robots[i], robots[j], params));
        if (ratio < worst_ratio) {
          worst_ratio = ratio;
          worst = j;
        }
      }
      if (worst < 0) return;
      const double accel = planned_accel(i);
      RobotPlan& plan = plans[i];
      const SampledChoice choice =
          scored ? scored_repick(i, CheckedPath{plan.path, 0.0, accel, 0}, plan)
                 : sampled_heading(robots, i, accel, neighbors.of(i), book, params, arena);
      plan.path = choice.path.path;
      plan.violations = std::max(plan.violations, choice.path.violations);
      plan.approach = choice.approach;
      next_stuck[i] = !choice.clear;
      repicked[i] = 1;
      const Vec2 r = robots[worst].state.p - robots[i].state.p;
      repick[i] = {context.interval,
                   round,
                   i,
                   worst,
                   r.norm(),
                   wrap_angle(heading_of(r) - robots[i].goal_heading()),
                   wrap_angle(choice.path.heading - robots[i].goal_heading()),
                   choice.path.accel,
                   Role::partial};
    });
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      stale[i] = repicked[i];
      touched[i] = repicked[i] || next_stuck[i] != stuck[i];
      if (!repicked[i]) continue;
      changed = true;
      if (decisions) decisions->push_back(repick[i]);
    }
    stuck = std::move(next_stuck);
    if (!changed) break;
  }
  if (scored && context.strategy == Strategy::two) {
    brake_where_unsafe(pool, robots, neighbors, params, context.interval, book, plans, stale,
                       decisions);
  }
  return plans;
}

}  // namespace multinav
