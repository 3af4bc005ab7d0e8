#include "coordination/interval_planner.hpp"

#include <algorithm>
#include <cmath>

#include "coordination/partial_coordination.hpp"
#include "coordination/robot_lifecycle.hpp"
#include "coordination/step_aside.hpp"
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

// fn(i) for every robot i, on the run's pool when it has one. fn(i) writes only robot i's
// results and reads only what the phase froze before, so the thread count never shows.
void for_each_robot(ThreadPool* pool, int n, const std::function<void(int)>& fn) {
  if (pool) {
    pool->parallel_for(n, fn);
  } else {
    for (int i = 0; i < n; ++i) fn(i);
  }
}

// A free robot heads for its goal at its a_max; when the goal distance falls to the final-approach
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
    const Trajectory raw = make_segment(robot.state, robot.goal_heading(), robot.model.a_max,
                                        plan_length_s(params), robot.model, params);
    for (int k = 1; k <= steps; ++k) {
      const double t = params.dt_s * k / steps;
      const RobotState s = raw.state_at(t);
      if (!in_approach_range((robot.goal - s.p).norm(), s.v, robot.model, params)) continue;
      Trajectory path = raw.truncated(t);
      path.append_all(make_approach(s, robot.goal, robot.model, params));
      if (leaves_arena(path, robot.model, params, arena, Arena::kPlanGapM)) break;
      plan.path = path;
      plan.approach = true;
      return plan;
    }
  }
  const CheckedPath seg =
      checked_segment(robot, robot.goal_heading(), robot.model.a_max, params, arena);
  plan.path = seg.path;
  plan.violations = seg.violations;
  for (int k = 1; k <= steps; ++k) {
    const double t = params.dt_s * k / steps;
    const RobotState s = seg.path.state_at(t);
    if (in_approach_range((robot.goal - s.p).norm(), s.v, robot.model, params)) {
      plan.path = seg.path.truncated(t);
      plan.path.append_all(make_approach(s, robot.goal, robot.model, params));
      plan.approach = true;
      break;
    }
  }
  return plan;
}

// Right of way in decision rounds: robots in their end game first (they are about to park); then,
// when either robot is blocked (coordination/step_aside.hpp), the one nearer its goal: by the id
// alone, two robots that each stand in the other's way in front of their goals held each other
// until the time limit, and the one nearer its goal frees the way by parking [ours]; then the
// lower id (the SPEC's tie rule: the higher id yields).
bool gives_way(const RobotView& self, const RobotView& other, const Params& params) {
  const bool mine = in_end_game(self, params), theirs = in_end_game(other, params);
  if (mine != theirs) return theirs;
  if (is_blocked(self, params) || is_blocked(other, params)) {
    const double d_self = self.goal_distance(), d_other = other.goal_distance();
    if (d_self != d_other) return d_other < d_self;
  }
  return other.id < self.id;
}

// One robot's record through the phases of an interval: its course, what it sees, what its
// planner said and what coordination made of it (its plan, the phases' output, is built in place
// in the workspace's plans). A phase run over all robots in parallel writes only robot
// i's record and plan and reads of the others only what earlier phases (or, in the rounds and
// braking passes, the previous pass) left, so the thread count never shows.
struct RobotWork {
  Course course = Course::free;
  CriticalInfo critical;
  /// The planner's command (planned robots), clamped to the limits once the observer saw it.
  PlanCommand command;
  Role role = Role::free;
  /// The chosen heading and acceleration (what decisions record).
  double heading = 0.0, accel = 0.0;
  /// A sampled re-pick found no clear path: whoever has right of way over it re-picks too in the
  /// next decision round, as it cannot get out of the way alone [ours].
  bool stuck = false;
  /// The plan changed since the book last sampled it (the rounds and the braking passes
  /// re-sample only those).
  bool stale = true;
  /// The robot it gave way to last (RobotPlan::gave_way_to).
  int gave_way_to = -1;
};

// The decision rounds' own per-robot flags, scanned in full every round: compact arrays, not
// records.
struct RoundFlags {
  // Whose inputs to the conflict search (its plan or whether it is stuck) changed in the
  // previous round.
  std::vector<char> touched;
  // Per robot, in the round being run: whether it re-picked, with this decision, and whether
  // it is stuck now.
  std::vector<char> repicked, next_stuck;
  std::vector<Decision> repick;
};

// The braking passes' own per-robot flags, likewise: braked and re-picked (each robot at most
// once each); braked or re-picked in the previous pass; re-picked in this pass, with the
// decision; the robot whose plan it threatens in this pass (-1: none).
struct BrakeFlags {
  std::vector<char> braked, repicked, just_changed, changed;
  std::vector<int> threat;
  std::vector<Decision> repick;
};

}  // namespace

// Every phase starts by resetting what it uses, so nothing left from the previous interval shows.
struct IntervalWorkspace::Buffers {
  SpatialGrid grid;
  NeighborLists neighbors;
  PathBook book;
  std::vector<RobotWork> work;
  std::vector<RobotPlan> plans;
  // Tangent coordination's copy of the phase-4 paths.
  std::vector<Trajectory> frozen;
  RoundFlags rounds;
  BrakeFlags brakes;
};

IntervalWorkspace::IntervalWorkspace() : buffers_(std::make_unique<Buffers>()) {}
IntervalWorkspace::~IntervalWorkspace() = default;
IntervalWorkspace::IntervalWorkspace(IntervalWorkspace&&) noexcept = default;
IntervalWorkspace& IntervalWorkspace::operator=(IntervalWorkspace&&) noexcept = default;

namespace {

// plan_interval's phases, in the order run() calls them, over one RobotWork per robot; the plans
// are built in place in the workspace.
class IntervalPhases {
 public:
  IntervalPhases(const IntervalContext& context, const Snapshot& robots,
                 std::span<const RobotMemory> memory, std::vector<Decision>* decisions,
                 IntervalWorkspace::Buffers& buffers)
      : context_(context),
        params_(context.params),
        robots_(robots),
        memory_(memory),
        decisions_(decisions),
        n_(static_cast<int>(robots.size())),
        scored_(params_.partial_coordination == PartialCoordination::scored),
        traits_(context.planner.traits()),
        buffers_(buffers),
        neighbors_(buffers.neighbors),
        book_(buffers.book),
        work_(buffers.work),
        plans_(buffers.plans) {
    find_neighbors(robots_, params_, buffers.grid, neighbors_, context.pool);
    // Reset per robot by phase 1, on all threads.
    work_.resize(n_);
    plans_.resize(n_);
  }

  void run() {
    find_courses();
    plan_uncoordinated();
    observe_commands();
    assign_roles();
    check_own_plans();
    coordinate();
    record_strategy_decisions();
    run_decision_rounds();
    if (scored_ && context_.strategy == Strategy::two) brake_where_unsafe();
    for (int i = 0; i < n_; ++i) {
      plans_[i].critical = work_[i].critical.critical;
      plans_[i].gave_way_to = work_[i].gave_way_to;
    }
  }

 private:
  // Phase 1: every robot's record and plan reset, its course, and its most critical robot, from
  // the frozen snapshot.
  void find_courses() {
    for_each_robot(context_.pool, n_, [&](int i) {
      work_[i] = RobotWork{};
      plans_[i] = RobotPlan{};
      RobotWork& w = work_[i];
      const RobotView& robot = robots_[i];
      if (const std::optional<Course> settled = settled_course(robot, params_)) {
        w.course = *settled;
        return;
      }
      w.critical = most_critical(robots_, i, neighbors_.of(i), params_);
      w.course =
          open_course(robot, w.critical.critical >= 0, traits_.plans_every_interval, params_);
    });
  }

  PlanRequest request_of(int i) const {
    const CriticalInfo& c = work_[i].critical;
    return PlanRequest{params_,          robots_,           i,
                       c.critical,       c.distance_m,      c.angle_rad,
                       neighbors_.of(i), context_.interval, context_.arena};
  }

  // Phase 2: plans without coordination; planned robots ask their planner.
  void plan_uncoordinated() {
    for_each_robot(context_.pool, n_, [&](int i) {
      RobotWork& w = work_[i];
      const RobotView& robot = robots_[i];
      switch (w.course) {
        case Course::parked:
          plans_[i].path = Trajectory(robot.state);
          break;
        case Course::approach:
          plans_[i].path = memory_[i].approach;
          plans_[i].approach = true;
          break;
        case Course::free:
          if (in_approach_range(robot.goal_distance(), robot.state.v, robot.model, params_)) {
            plans_[i].path = make_approach(robot.state, robot.goal, robot.model, params_);
            plans_[i].approach = true;
          } else {
            plans_[i] = free_plan(robot, params_, context_.arena);
          }
          break;
        case Course::planned:
          w.command = context_.planner.plan(request_of(i));  // raw: the observer sees it first
          break;
      }
    });
  }

  // The observer sees every planner call in robot order, on the calling thread; then the commands
  // are clamped to the limits.
  void observe_commands() {
    const double theta_max = params_.theta_max_rad();
    for (int i = 0; i < n_; ++i) {
      RobotWork& w = work_[i];
      if (w.course != Course::planned) continue;
      if (context_.observer) context_.observer(request_of(i), w.command);
      w.command.deviation_rad = std::clamp(w.command.deviation_rad, -theta_max, theta_max);
      const RobotModel& own = robots_[i].model;
      w.command.accel =
          std::clamp(w.command.accel, traits_.may_brake ? -own.b_max : own.a_min, own.a_max);
    }
  }

  // Phase 3: roles (SPEC 7). A conflict is two robots that are each other's most critical.
  void assign_roles() {
    for (int i = 0; i < n_; ++i) {
      RobotWork& w = work_[i];
      if (w.course != Course::planned) continue;
      const int j = w.critical.critical;
      if (j < 0) continue;  // planned every interval without a critical robot: free
      const RobotWork& other = work_[j];
      const bool mutual = other.course == Course::planned && other.critical.critical == i;
      if (context_.strategy == Strategy::one) {
        w.role = mutual ? Role::zero : Role::free;
        continue;
      }
      if (params_.yield_to_parked && robots_[j].phase != RobotPhase::moving) {
        w.role = Role::partial;
      } else if (mutual) {
        const double mine = std::abs(w.command.deviation_rad);
        const double theirs = std::abs(other.command.deviation_rad);
        const bool yields = mine > theirs || (mine == theirs && robots_[i].id > robots_[j].id);
        w.role = yields ? Role::partial : Role::zero;
      }
      if (w.role == Role::partial) w.gave_way_to = j;
    }
  }

  // Phase 4: every planned robot's own plan, checked against the constraints.
  void check_own_plans() {
    for_each_robot(context_.pool, n_, [&](int i) {
      RobotWork& w = work_[i];
      if (w.course != Course::planned) return;
      const RobotView& robot = robots_[i];
      const CheckedPath seg = checked_segment(robot, robot.goal_heading() + w.command.deviation_rad,
                                              w.command.accel, params_, context_.arena);
      w.heading = seg.heading;
      w.accel = seg.accel;
      plans_[i].path = seg.path;
      plans_[i].violations = seg.violations;
    });
  }

  // The accelerations coordination works with: the planner's, or its a_max for a free robot.
  double planned_accel(int i) const {
    return work_[i].course == Course::planned ? work_[i].command.accel : robots_[i].model.a_max;
  }

  // Scored: robot i's best safe motion, and the choice the next interval's hysteresis reads.
  // `own` is robot i's plan, which the book holds: its samples are read from there.
  SampledChoice scored_repick(int i, const CheckedPath& own) {
    const SampledChoice choice =
        scored_motion(robots_, i, planned_accel(i), own, neighbors_.of(i), book_,
                      memory_[i].previous, params_, context_.arena, book_.samples(i));
    take_scored(i, choice);
    return choice;
  }

  // Robot i's plan becomes a scored choice (the choice the next interval's hysteresis reads
  // only when coordination made it).
  void take_scored(int i, const SampledChoice& choice) {
    RobotPlan& plan = plans_[i];
    if (!choice.own) {
      plan.choice = {true, choice.path.heading,
                     wrap_angle(choice.path.heading - robots_[i].goal_heading())};
    }
    plan.path = choice.path.path;
    plan.approach = choice.approach;
  }

  // The decision a re-pick of robot i records, in `round`, against robot `critical`.
  Decision repick_decision(int i, int critical, int round, const CheckedPath& picked) const {
    const Vec2 r = robots_[critical].state.p - robots_[i].state.p;
    return {context_.interval,
            round,
            i,
            critical,
            r.norm(),
            wrap_angle(heading_of(r) - robots_[i].goal_heading()),
            wrap_angle(picked.heading - robots_[i].goal_heading()),
            picked.accel,
            Role::partial};
  }

  // Phase 5: yielding robots re-pick their heading against the others' phase-4 plans.
  void coordinate() {
    const bool sampled = params_.partial_coordination == PartialCoordination::sampled;
    if (sampled || scored_ || (context_.strategy == Strategy::two && params_.rounds > 1)) {
      book_.reset(n_, params_);
      for_each_robot(context_.pool, n_, [&](int i) {
        book_.set(i, plans_[i].path);
        work_[i].stale = false;
      });
    }
    // Scored and sampled re-picks read the others' phase-4 plans through the book only, so each
    // robot's plan is replaced in place; tangent coordination reads the other's plan itself, from
    // this frozen copy.
    const bool tangent = !sampled && !scored_;
    std::vector<Trajectory>& frozen = buffers_.frozen;
    frozen.clear();
    if (tangent) {
      for (const RobotPlan& plan : plans_) frozen.push_back(plan.path);
    }
    for_each_robot(context_.pool, n_, [&](int i) {
      RobotWork& w = work_[i];
      RobotPlan& plan = plans_[i];
      if (scored_ && context_.strategy == Strategy::two && w.course != Course::parked &&
          w.course != Course::approach && !plan.approach) {
        // Scored (Strategy 2): yielding robots, and any robot whose plan would leave the arena
        // within the look-ahead, take the best safe motion; the planner's command comes first.
        const bool planned = w.course == Course::planned;
        const CheckedPath own =
            planned ? CheckedPath{plan.path, w.heading, w.accel, plan.violations}
                    : CheckedPath{plan.path, robots_[i].goal_heading(), robots_[i].model.a_max, 0};
        const bool inside =
            stays_inside(book_.samples(i), own.path.start().p, robots_[i].model, context_.arena);
        if (w.role != Role::partial && inside) return;
        const int own_violations = plan.violations;
        const SampledChoice choice = scored_repick(i, own);
        w.stale = true;
        if (planned) {
          w.heading = choice.path.heading;
          w.accel = choice.path.accel;
        }
        w.stuck = !choice.clear;
        plan.violations = std::max(own_violations, choice.path.violations);
        return;
      }
      if (w.role != Role::partial) return;
      const RobotView& robot = robots_[i];
      CheckedPath repicked;
      if (sampled) {
        SampledChoice choice = sampled_heading(robots_, i, w.command.accel, neighbors_.of(i), book_,
                                               params_, context_.arena);
        repicked = std::move(choice.path);
        w.stuck = !choice.clear;
      } else {
        const int j = w.critical.critical;
        const Vec2 other_velocity = frozen[j].state_at(params_.dt_s).velocity();
        const double heading =
            tangent_heading(robot, w.command.accel, robots_[j], other_velocity, params_);
        repicked = checked_segment(robot, heading, w.command.accel, params_, context_.arena);
      }
      w.heading = repicked.heading;
      w.accel = repicked.accel;
      plan.path = repicked.path;
      plan.violations = repicked.violations;
      w.stale = true;
    });
  }

  void record_strategy_decisions() {
    if (!decisions_) return;
    for (int i = 0; i < n_; ++i) {
      const RobotWork& w = work_[i];
      if (w.course != Course::planned) continue;
      const CriticalInfo& c = w.critical;
      decisions_->push_back({context_.interval, 0, i, c.critical, c.distance_m, c.angle_rad,
                             wrap_angle(w.heading - robots_[i].goal_heading()), w.accel, w.role});
    }
  }

  // Decision rounds (safe, after Strategy 2 only): robots whose chosen paths still come too close
  // re-pick by sampling, all from the previous round's paths (two-phase: order-independent). Of
  // each close pair only the one that gives way re-picks: when both did, two robots blocking each
  // other both stopped, every interval, forever [ours].
  // A robot's plan changes only when it re-picks: the book re-samples only those (stale). A robot
  // none of whose neighbours, nor itself, was touched in the previous round finds what it found
  // then, which was no conflict (else it re-picked and changed), so it is not searched again.
  void run_decision_rounds() {
    const int rounds = context_.strategy == Strategy::two ? params_.rounds : 1;
    if (rounds <= 1) return;
    RoundFlags& flags = buffers_.rounds;
    flags.touched.assign(n_, 1);
    flags.repicked.assign(n_, 0);
    flags.next_stuck.assign(n_, 0);
    flags.repick.assign(n_, Decision{});
    for (int round = 1; round < rounds; ++round) {
      for_each_robot(context_.pool, n_, [&](int i) {
        if (work_[i].stale) book_.set(i, plans_[i].path);
      });
      // Each robot reads the others only through the book and their `stuck` and `touched` (the
      // previous round's), so its plan is replaced in place.
      for_each_robot(context_.pool, n_, [&](int i) { repick_in_round(i, round, flags); });
      bool changed = false;
      for (int i = 0; i < n_; ++i) {
        RobotWork& w = work_[i];
        const bool repicked = flags.repicked[i], next_stuck = flags.next_stuck[i];
        w.stale = repicked;
        flags.touched[i] = repicked || next_stuck != w.stuck;
        w.stuck = next_stuck;
        if (!repicked) continue;
        w.gave_way_to = flags.repick[i].critical;
        changed = true;
        if (decisions_) decisions_->push_back(flags.repick[i]);
      }
      if (!changed) break;
    }
  }

  void repick_in_round(int i, int round, RoundFlags& flags) {
    flags.repicked[i] = 0;
    flags.next_stuck[i] = 0;
    if (robots_[i].phase != RobotPhase::moving || plans_[i].approach) return;
    const std::span<const int> near = neighbors_.of(i);
    if (!flags.touched[i] &&
        std::none_of(near.begin(), near.end(), [&](int j) { return flags.touched[j]; })) {
      return;
    }
    int worst = -1;
    double worst_ratio = 1.0;
    for (int j : near) {
      if (!work_[j].stuck && !gives_way(robots_[i], robots_[j], params_)) continue;
      const double ratio = clearance_ratio(book_.samples(i), book_.samples(j),
                                           required_clearance(robots_[i], robots_[j], params_));
      if (ratio < worst_ratio) {
        worst_ratio = ratio;
        worst = j;
      }
    }
    if (worst < 0) return;
    const double accel = planned_accel(i);
    RobotPlan& plan = plans_[i];
    const SampledChoice choice =
        scored_ ? scored_repick(i, CheckedPath{plan.path, 0.0, accel, 0})
                : sampled_heading(robots_, i, accel, near, book_, params_, context_.arena);
    plan.path = choice.path.path;
    plan.violations = std::max(plan.violations, choice.path.violations);
    plan.approach = choice.approach;
    flags.next_stuck[i] = !choice.clear;
    flags.repicked[i] = 1;
    flags.repick[i] = repick_decision(i, worst, round, choice.path);
  }

  // The last line of defence (scored coordination) [ours]: a plan whose part inside this interval
  // still breaks the separation from the plan of a robot it gives way to (or of one that already
  // braked) is not executed; its robot brakes at b_max instead (a braking robot stays on its old
  // line, behind where it planned to be). Robots are stopped in synchronous passes until no such
  // conflict is left, each at most once, so the result does not depend on the order of robots.
  // A robot threatened by one that has braked first re-picks its motion once against the plans
  // as they are now: the one that braked may have been what it could not get away from. Recorded
  // as decisions of the round after the last, with the most threatening robot as the critical
  // one.
  void brake_where_unsafe() {
    const int committed = std::min(book_.count(), params_.check_steps(params_.dt_s, 1e-9) + 1);
    for_each_robot(context_.pool, n_, [&](int i) {
      if (work_[i].stale) book_.set(i, plans_[i].path);
    });
    BrakeFlags& flags = buffers_.brakes;
    flags.braked.assign(n_, 0);
    flags.repicked.assign(n_, 0);
    flags.just_changed.assign(n_, 0);
    flags.changed.assign(n_, 0);
    flags.threat.assign(n_, -1);
    flags.repick.assign(n_, Decision{});
    // After the first pass a robot's threat can only have changed if it or a neighbour has just
    // braked or re-picked: every other input is as in that pass.
    for (int pass = 0; pass < 2 * n_; ++pass) {
      for_each_robot(context_.pool, n_, [&](int i) { find_threat(i, pass, committed, flags); });
      if (std::all_of(flags.threat.begin(), flags.threat.end(), [](int j) { return j < 0; }) &&
          std::none_of(flags.changed.begin(), flags.changed.end(), [](char c) { return c; }))
        return;
      for (int i = 0; i < n_; ++i) {
        flags.just_changed[i] = flags.threat[i] >= 0 || flags.changed[i];
        if (flags.changed[i]) {
          flags.repicked[i] = 1;
          work_[i].gave_way_to = flags.repick[i].critical;
          book_.set(i, plans_[i].path);
          if (decisions_) decisions_->push_back(flags.repick[i]);
          continue;
        }
        if (flags.threat[i] < 0) continue;
        const RobotView& robot = robots_[i];
        flags.braked[i] = 1;
        work_[i].gave_way_to = flags.threat[i];
        plans_[i].path = stop_path(i);
        plans_[i].approach = false;
        plans_[i].choice = {};
        book_.set(i, plans_[i].path);
        if (decisions_) {
          const Vec2 r = robots_[flags.threat[i]].state.p - robot.state.p;
          decisions_->push_back({context_.interval, params_.rounds, i, flags.threat[i], r.norm(),
                                 wrap_angle(heading_of(r) - robot.goal_heading()),
                                 wrap_angle(robot.state.heading - robot.goal_heading()),
                                 -robot.model.b_max, Role::partial});
        }
      }
    }
  }

  // One robot's part of a braking pass: the robot whose plan its plan threatens most (-1: none),
  // or, threatened by one that braked, a re-picked plan (changed) when one keeps clear. Writes
  // only robot i's plan and flags; reads the others through the book and the flags.
  void find_threat(int i, int pass, int committed, BrakeFlags& flags) {
    flags.threat[i] = -1;
    flags.changed[i] = 0;
    if (flags.braked[i] || robots_[i].phase == RobotPhase::parked) return;
    const std::span<const int> near = neighbors_.of(i);
    if (pass > 0 && !flags.just_changed[i] &&
        std::none_of(near.begin(), near.end(), [&](int j) { return flags.just_changed[j]; }))
      return;
    double worst_ratio = 1.0;
    for (int j : near) {
      const double ratio =
          clearance_ratio(book_.samples(i).first(committed), book_.samples(j).first(committed),
                          required_clearance(robots_[i], robots_[j], params_));
      if (ratio >= worst_ratio) continue;
      // Braking is for the robot whose braking ends the conflict: the one that gives way, unless
      // the other drives into it even where it stops (then the other brakes, and in the next
      // pass this one brakes too or re-picks against that); when both did, a robot standing next
      // to another's goal and that robot's approach stopped each other, every interval, forever
      // [ours]. A parked robot cannot brake: whoever conflicts with it brakes, as before.
      if (!flags.braked[j] && robots_[j].phase != RobotPhase::parked) {
        const bool brake_mine = gives_way(robots_[i], robots_[j], params_)
                                    ? stop_resolves(i, j, committed)
                                    : !stop_resolves(j, i, committed);
        if (!brake_mine) continue;
      }
      worst_ratio = ratio;
      flags.threat[i] = j;
    }
    const int j = flags.threat[i];
    if (j < 0 || !flags.braked[j] || flags.repicked[i] || plans_[i].approach ||
        robots_[i].phase != RobotPhase::moving)
      return;
    const double accel = planned_accel(i);
    const SampledChoice choice =
        scored_motion(robots_, i, accel, CheckedPath{plans_[i].path, 0.0, accel, 0}, near, book_,
                      memory_[i].previous, params_, context_.arena);
    if (!choice.clear) return;
    take_scored(i, choice);
    plans_[i].violations = std::max(plans_[i].violations, choice.path.violations);
    flags.threat[i] = -1;
    flags.changed[i] = 1;
    flags.repick[i] = repick_decision(i, j, params_.rounds, choice.path);
  }

  // What a braked robot does: brake to rest at its b_max and hold, facing along its goal line.
  Trajectory stop_path(int i) const {
    const RobotView& robot = robots_[i];
    return make_stop(robot.state, robot.goal_heading(), plan_length_s(params_), robot.model,
                     params_);
  }

  // Robot i's positions over the first `count` book times if it braked to rest now.
  std::vector<Vec2> stop_samples(int i, int count) const {
    const Trajectory stop = stop_path(i);
    std::vector<Vec2> out(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) out[k] = stop.state_at(k * book_.step()).p;
    return out;
  }

  // Whether robot `a` braking to rest would keep the separation from robot `b`'s plan.
  bool stop_resolves(int a, int b, int count) const {
    return clearance_ratio(stop_samples(a, count), book_.samples(b).first(count),
                           required_clearance(robots_[a], robots_[b], params_)) >= 1.0;
  }

  const IntervalContext& context_;
  const Params& params_;
  const Snapshot& robots_;
  std::span<const RobotMemory> memory_;
  std::vector<Decision>* decisions_;
  const int n_;
  const bool scored_;
  const PlannerTraits traits_;
  IntervalWorkspace::Buffers& buffers_;
  NeighborLists& neighbors_;
  PathBook& book_;
  std::vector<RobotWork>& work_;
  std::vector<RobotPlan>& plans_;
};

}  // namespace

std::span<const RobotPlan> plan_interval(const IntervalContext& context, const Snapshot& robots,
                                         std::span<const RobotMemory> memory,
                                         std::vector<Decision>* decisions,
                                         IntervalWorkspace& workspace) {
  IntervalPhases(context, robots, memory, decisions, *workspace.buffers_).run();
  return workspace.buffers_->plans;
}

std::vector<RobotPlan> plan_interval(const IntervalContext& context, const Snapshot& robots,
                                     std::span<const RobotMemory> memory,
                                     std::vector<Decision>* decisions) {
  IntervalWorkspace workspace;
  plan_interval(context, robots, memory, decisions, workspace);
  return std::move(workspace.buffers_->plans);
}

}  // namespace multinav
