#include "engine/world.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <utility>

#include "engine/spatial_grid.hpp"
#include "engine/targets_ahead.hpp"
#include "scenes/foundation/cpu_time.hpp"
#include "scenes/foundation/parallel.hpp"

// Box2D 2.4 times every island solve with b2Timer (gettimeofday, up to six reads per island per
// step) for b2World::GetProfile(), which multinav never reads. An isolated robot is an island of
// its own, so with many robots the clock reads are a large part of the physics. These definitions
// replace Box2D's own, which Debian's libbox2d 2.4.1 has: it exports b2Timer and calls it through
// its PLT, so the dynamic linker binds those calls to the first definition in its search order,
// the executable's (in Python, the extension module's). Box2D's behaviour does not depend on the
// timer; only the profile reads 0, which tests/engine/world_test.cpp checks, so that a Box2D which
// binds its calls internally (and would leave these unused) is noticed. Measured on a 1000-robot
// random scene (seed 1), 200 s, one thread, median of 5: physics CPU 1.53 s with these, 3.76 s
// without; reports (--no-timings) byte-identical.
b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const {
  return 0.0f;
}

namespace multinav {
namespace {

/// Smallest centre distance between robots, probed with a grid whose cells are d_min wide; keeps
/// where and when it happened (the first time, on ties).
class ClearanceProbe {
 public:
  explicit ClearanceProbe(double d_min) : d_min_(d_min) {}
  /// Updates the closest approach at time t; calls on_pair(i, j, d) for each pair closer than
  /// the grid's cell size (at least d_min).
  template <class F>
  void probe(double t, std::span<const Vec2> positions, F&& on_pair) {
    grid_.build(positions, d_min_);
    grid_.for_each_close_pair([&](int i, int j, double d) {
      if (d < closest_.distance) closest_ = {t, i, j, d, 0.5 * (positions[i] + positions[j])};
      on_pair(i, j, d);
    });
  }

  /// The same update of the closest approach as probe() (no pairs reported), without a grid at
  /// every call. Once the closest approach is below d_min, only pairs that could still beat it
  /// can change it: the pairs closer than closest + 2 kSlack when the candidates were gathered,
  /// while no robot has moved more than kSlack from where it was then (measured from positions,
  /// so pushes in contacts count too). A pair not among them is at least as far as the closest
  /// approach was then, which never grows. The result is probe()'s, bit for bit: the same
  /// distances, and where two candidates tie for a new closest the step falls back to probe(),
  /// whose visiting order decides ties.
  void probe_closest(double t, std::span<const Vec2> positions) {
    if (!(closest_.distance < d_min_)) {
      probe(t, positions, [](int, int, double) {});
      gathered_ = false;
      return;
    }
    if (!gathered_ || moved_too_far(positions)) gather(positions);
    double best = closest_.distance;
    int bi = -1, bj = -1;
    bool tie = false;
    for (const auto& [i, j] : candidates_) {
      const double d = std::sqrt((positions[i] - positions[j]).squaredNorm());
      if (d < best) {
        best = d;
        bi = i;
        bj = j;
        tie = false;
      } else if (bi >= 0 && d == best) {
        tie = true;
      }
    }
    if (tie) {
      probe(t, positions, [](int, int, double) {});
    } else if (bi >= 0) {
      closest_ = {t, bi, bj, best, 0.5 * (positions[bi] + positions[bj])};
    }
  }
  const ClosestPair& closest() const { return closest_; }

 private:
  /// How far a robot may move before the candidates are gathered again [m].
  static constexpr double kSlack = 0.25;

  bool moved_too_far(std::span<const Vec2> positions) const {
    for (std::size_t i = 0; i < positions.size(); ++i) {
      if ((positions[i] - reference_[i]).squaredNorm() > kSlack * kSlack) return true;
    }
    return false;
  }
  void gather(std::span<const Vec2> positions) {
    reference_.assign(positions.begin(), positions.end());
    // A little beyond the bound, for rounding in the distances.
    const double range = closest_.distance + 2.0 * kSlack + 1e-6;
    candidates_.clear();
    grid_.build(positions, range);
    grid_.for_each_close_pair([&](int i, int j, double d) {
      if (d < range) candidates_.emplace_back(i, j);
    });
    gathered_ = true;
  }

  double d_min_;
  ClosestPair closest_;
  SpatialGrid grid_;
  bool gathered_ = false;
  std::vector<Vec2> reference_;
  std::vector<std::pair<int, int>> candidates_;
};

/// Samples at the first step at or after each time k * every of the absolute grid, and at each
/// interval's end (with the defaults, 60 Hz steps and 0.25 s samples, these coincide).
class Sampler {
 public:
  Sampler(double t0, double t1, double every) : t1_(t1), every_(every) {
    next_ = every > 0.0 ? (std::floor(t0 / every + 1e-9) + 1.0) * every : t1;
  }
  /// Called after advancing to time t: the time of the sample due now, if one is.
  std::optional<double> due(double t) {
    const bool at_end = t >= t1_ - 1e-9;
    if (!(t >= next_ - 1e-9 || at_end)) return std::nullopt;
    while (next_ <= t + 1e-9) next_ += every_ > 0.0 ? every_ : t1_;
    return at_end ? t1_ : t;
  }
  /// The most samples an interval of `steps` steps (0: any number) of `duration_s` can have: at
  /// most one per step, one per grid time in the interval (each sample moves past at least one,
  /// but the last), the end's, and one for rounding. (Intervals of a 1000 Hz run after 3e8 s
  /// would need more: the 1e-9 tolerances are then below the rounding of the times.)
  static int max_samples(double duration_s, double every, int steps) {
    if (!(every > 0.0)) return 1;
    const double grid = std::floor(duration_s / every + 1e-9) + 3.0;
    return static_cast<int>(steps > 0 ? std::min(static_cast<double>(steps), grid) : grid);
  }

 private:
  double t1_, every_, next_;
};

// The sample callback at time ts, with the CPU time it took [s], which the executor's own CPU
// time excludes. The clock is read only around a callback: a thread CPU clock read is a system
// call (about 2 us on a VM), and reading it twice per sub-step cost more than the 8-robot physics
// itself.
double timed_sample(const SampleCallback& cb, double ts, std::span<const Vec2> positions) {
  if (!cb) return 0.0;
  const double cpu0 = thread_cpu_seconds();
  cb(ts, positions);
  return thread_cpu_seconds() - cpu0;
}

// ---------------------------------------------------------------------------------------------
// Box2D

constexpr uintptr_t kWallTag = 0;  // body user data: 0 = wall, i + 1 = robot i

class ContactRecorder : public b2ContactListener {
 public:
  void BeginContact(b2Contact* contact) override {
    const uintptr_t ta = contact->GetFixtureA()->GetBody()->GetUserData().pointer;
    const uintptr_t tb = contact->GetFixtureB()->GetBody()->GetUserData().pointer;
    b2WorldManifold manifold;
    contact->GetWorldManifold(&manifold);
    ContactEvent e;
    e.t = time;
    int a = ta == kWallTag ? ContactEvent::kWall : static_cast<int>(ta - 1);
    int b = tb == kWallTag ? ContactEvent::kWall : static_cast<int>(tb - 1);
    if (a == ContactEvent::kWall || (b != ContactEvent::kWall && b < a)) std::swap(a, b);
    e.a = a;
    e.b = b;
    const int points = contact->GetManifold()->pointCount;
    e.point = points > 0 ? Vec2(manifold.points[0].x, manifold.points[0].y) : Vec2::Zero();
    events.add(e);
  }

  double time = 0.0;
  ContactLog events;
};

class Box2DExecutor final : public Executor {
 public:
  Box2DExecutor(const Arena& arena, std::span<const Vec2> starts,
                std::span<const RobotModel> models, const Params& params, ThreadPool* pool)
      : params_(params), pool_(pool), world_(b2Vec2(0.0f, 0.0f)), probe_(params.d_min_m) {
    world_.SetContactListener(&recorder_);
    configure_box2d_world(world_, models, params);

    b2BodyDef wall_def;
    wall_def.type = b2_staticBody;
    wall_def.userData.pointer = kWallTag;
    b2Body* walls = world_.CreateBody(&wall_def);
    const b2Vec2 corners[4] = {{0.0f, 0.0f},
                               {static_cast<float>(arena.w_m), 0.0f},
                               {static_cast<float>(arena.w_m), static_cast<float>(arena.h_m)},
                               {0.0f, static_cast<float>(arena.h_m)}};
    for (int k = 0; k < 4; ++k) {
      b2EdgeShape edge;
      edge.SetTwoSided(corners[k], corners[(k + 1) % 4]);
      b2FixtureDef fd;
      fd.shape = &edge;
      fd.friction = 0.0f;
      walls->CreateFixture(&fd);
    }

    bodies_.reserve(starts.size());
    v_caps_.reserve(starts.size());
    for (std::size_t i = 0; i < starts.size(); ++i) {
      // Each body its own disk: Box2D copies the shape into the fixture.
      b2CircleShape disk;
      disk.m_radius = static_cast<float>(models[i].radius_m);
      v_caps_.push_back(tracking_speed_cap_mps(models[i]));
      b2BodyDef def;
      def.type = b2_dynamicBody;
      def.position.Set(static_cast<float>(starts[i].x()), static_cast<float>(starts[i].y()));
      def.fixedRotation = true;  // heading is the plan's; a disk's collisions ignore rotation
      def.userData.pointer = static_cast<uintptr_t>(i + 1);
      b2Body* body = world_.CreateBody(&def);
      b2FixtureDef fd;
      fd.shape = &disk;
      fd.density = 1.0f;
      fd.friction = 0.0f;
      fd.restitution = 0.0f;
      body->CreateFixture(&fd);
      bodies_.push_back(body);
    }
    positions_.resize(starts.size());
    targets_.resize(starts.size());
    read_positions();
  }

  void execute(std::span<const Trajectory> plans, double t0, double duration_s,
               double sample_every_s, const SampleCallback& on_sample) override {
    const int steps = box2d_steps(duration_s);
    if (pool_ == nullptr || pool_->threads() < 2) {
      const double cpu0 = thread_cpu_seconds();
      step_all(plans, t0, duration_s, steps, sample_every_s, on_sample, nullptr, nullptr);
      cpu_ += thread_cpu_seconds() - cpu0;
      return;
    }
    // The targets are a pure function of the plans, so one core can compute them ahead while the
    // other steps Box2D: the same numbers, only sooner. Role 0 steps, role 1 computes, each on a
    // thread of its own (parallel_for's promise for n <= threads()); computing cannot throw, so
    // stepping never waits for a row that will not come.
    // Then role 1 gives the callback the samples role 0 hands over, so that stepping goes on
    // meanwhile.
    targets_ahead_.start(bodies_.size(), steps);
    SampleHandOver* samples = on_sample ? &samples_ : nullptr;
    if (samples) samples->start(bodies_.size(), max_samples(duration_s, sample_every_s));
    double role_cpu[2] = {0.0, 0.0};
    pool_->parallel_for(2, [&](int role) {
      const double cpu0 = thread_cpu_seconds();
      if (role == 0) {
        // However the stepping ends (it stops when the callback failed), the other role must not
        // wait for rows that will never be taken, nor for samples that will never come.
        struct Stop {
          TargetsAhead& ring;
          SampleHandOver* samples;
          ~Stop() {
            ring.stop();
            if (samples) samples->close();
          }
        } stop{targets_ahead_, samples};
        step_all(plans, t0, duration_s, steps, sample_every_s, on_sample, &targets_ahead_, samples);
        role_cpu[0] = thread_cpu_seconds() - cpu0;
      } else {
        targets_ahead_.compute(plans, steps, duration_s / steps);
        // The callback's time is not the executor's.
        role_cpu[1] = thread_cpu_seconds() - cpu0;
        if (samples) samples->give(on_sample);
      }
    });
    cpu_ += role_cpu[0] + role_cpu[1];
  }

  Vec2 position(int i) const override { return positions_[i]; }
  const ContactLog& contact_log() const override { return recorder_.events; }
  const ClosestPair& closest_pair() const override { return probe_.closest(); }
  double cpu_seconds() const override { return cpu_ - excluded_cpu_; }
  double max_tracking_error_m() const override { return std::sqrt(max_error2_); }
  int max_samples(double duration_s, double sample_every_s) const override {
    return Sampler::max_samples(duration_s, sample_every_s, box2d_steps(duration_s));
  }

 private:
  /// Steps Box2D through one interval of `steps` equal sub-steps. Each sub-step's targets
  /// (where the plans put the robots at its end) come from `ahead` when another thread computes
  /// them, else they are computed here.
  /// Samples go to `samples` when another thread gives them to the callback, else to the
  /// callback here.
  void step_all(std::span<const Trajectory> plans, double t0, double duration_s, int steps,
                double sample_every_s, const SampleCallback& on_sample, TargetsAhead* ahead,
                SampleHandOver* samples) {
    const double h = duration_s / steps;
    Sampler sampler(t0, t0 + duration_s, sample_every_s);
    for (int k = 0; k < steps; ++k) {
      std::span<const Vec2> targets;
      if (ahead != nullptr) {
        targets = ahead->row(k);
      } else {
        TargetsAhead::fill_row(plans, k, h, targets_);
        targets = targets_;
      }
      for (std::size_t i = 0; i < bodies_.size(); ++i) {
        Vec2 v = (targets[i] - positions_[i]) / h;
        const double speed = v.norm();
        if (speed > v_caps_[i]) v *= v_caps_[i] / speed;
        bodies_[i]->SetLinearVelocity(b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())));
      }
      recorder_.time = t0 + k * h;
      world_.Step(static_cast<float>(h), params_.velocity_iterations, params_.position_iterations);
      for (std::size_t i = 0; i < bodies_.size(); ++i) {
        const b2Vec2 p = bodies_[i]->GetPosition();
        positions_[i] = Vec2(p.x, p.y);
        max_error2_ = std::max(max_error2_, (positions_[i] - targets[i]).squaredNorm());
      }
      if (ahead != nullptr) ahead->release(k);
      probe_.probe_closest(t0 + (k + 1) * h, positions_);
      const std::optional<double> ts = sampler.due(t0 + (k + 1) * h);
      if (!ts) continue;
      if (samples == nullptr) {
        excluded_cpu_ += timed_sample(on_sample, *ts, positions_);
      } else if (samples->failed()) {
        return;  // the callback threw: the run ends with its exception
      } else {
        samples->put(*ts, positions_);
      }
    }
  }

  int box2d_steps(double duration_s) const {
    return std::max(1, static_cast<int>(std::ceil(duration_s * params_.physics_hz - 1e-9)));
  }

  void read_positions() {
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const b2Vec2 p = bodies_[i]->GetPosition();
      positions_[i] = Vec2(p.x, p.y);
    }
  }

  Params params_;
  ThreadPool* pool_;
  b2World world_;
  ContactRecorder recorder_;
  TargetsAhead targets_ahead_;
  SampleHandOver samples_;
  std::vector<b2Body*> bodies_;
  /// Each robot's tracking speed limit (tracking_speed_cap_mps).
  std::vector<double> v_caps_;
  std::vector<Vec2> positions_;
  /// Where each robot's plan puts it at the end of the current sub-step (without a pool; with
  /// one, targets_ahead_ holds them).
  std::vector<Vec2> targets_;
  ClearanceProbe probe_;
  double cpu_ = 0.0, excluded_cpu_ = 0.0;
  double max_error2_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Analytic

class AnalyticExecutor final : public Executor {
 public:
  AnalyticExecutor(const Arena& arena, std::span<const Vec2> starts,
                   std::span<const RobotModel> models, const Params& params)
      : params_(params),
        arena_(arena),
        positions_(starts.begin(), starts.end()),
        probe_(params.d_min_m) {
    radii_.reserve(models.size());
    for (const RobotModel& m : models) radii_.push_back(m.radius_m);
  }

  void execute(std::span<const Trajectory> plans, double t0, double duration_s,
               double sample_every_s, const SampleCallback& on_sample) override {
    const double cpu0 = thread_cpu_seconds();
    const int steps = params_.check_steps(duration_s, 1e-9);
    const double h = duration_s / steps;
    Sampler sampler(t0, t0 + duration_s, sample_every_s);
    // Path samples need positions often enough: step at least as finely as the sample spacing
    // (samples then fall on the first step at or after each grid time).
    const int sub = sample_every_s > 0.0 && sample_every_s < h
                        ? static_cast<int>(std::ceil(h / sample_every_s - 1e-9))
                        : 1;
    for (int k = 0; k < steps; ++k) {
      for (int s = 1; s <= sub; ++s) {
        const double t_local = (k + static_cast<double>(s) / sub) * h;
        for (std::size_t i = 0; i < positions_.size(); ++i) {
          positions_[i] = plans[i].state_at(t_local).p;
        }
        if (const std::optional<double> ts = sampler.due(t0 + t_local)) {
          excluded_cpu_ += timed_sample(on_sample, *ts, positions_);
        }
      }
      const double t = t0 + (k + 1) * h;
      std::set<std::pair<int, int>> overlapping;
      probe_.probe(t, positions_, [&](int i, int j, double d) {
        if (d >= radii_[i] + radii_[j]) return;
        overlapping.insert({i, j});
        if (!overlapping_.count({i, j})) {
          contacts_.add({t, i, j, 0.5 * (positions_[i] + positions_[j])});
        }
      });
      overlapping_ = std::move(overlapping);
      for (std::size_t i = 0; i < positions_.size(); ++i) {
        const Vec2& p = positions_[i];
        // Real overlaps: no gap (Arena::kPlanGapM is for plans).
        const bool touching = arena_.past_walls_m(p, radii_[i], 0.0) > 0.0;
        const bool was = wall_touching_.count(static_cast<int>(i)) > 0;
        if (touching && !was) {
          contacts_.add({t, static_cast<int>(i), ContactEvent::kWall, arena_.nearest_inside(p)});
          wall_touching_.insert(static_cast<int>(i));
        } else if (!touching && was) {
          wall_touching_.erase(static_cast<int>(i));
        }
      }
    }
    cpu_ += thread_cpu_seconds() - cpu0;
  }

  Vec2 position(int i) const override { return positions_[i]; }
  const ContactLog& contact_log() const override { return contacts_; }
  const ClosestPair& closest_pair() const override { return probe_.closest(); }
  double cpu_seconds() const override { return cpu_ - excluded_cpu_; }
  double max_tracking_error_m() const override { return 0.0; }
  int max_samples(double duration_s, double sample_every_s) const override {
    return Sampler::max_samples(duration_s, sample_every_s, 0);
  }

 private:
  Params params_;
  Arena arena_;
  std::vector<Vec2> positions_;
  std::vector<double> radii_;
  ClearanceProbe probe_;
  ContactLog contacts_;
  std::set<std::pair<int, int>> overlapping_;
  std::set<int> wall_touching_;
  double cpu_ = 0.0, excluded_cpu_ = 0.0;
};

}  // namespace

double tracking_speed_cap_mps(const RobotModel& model) {
  return 2.0 * model.v_max + 0.05;
}

void configure_box2d_world(b2World& world, std::span<const RobotModel> models,
                           const Params& params) {
  // Robots may rest: a parked robot's body sleeps until something touches it.
  world.SetAllowSleeping(true);
  // No forces are ever applied (bodies are driven by their velocities), so there is nothing
  // for Box2D to clear after each step.
  world.SetAutoClearForces(false);
  // Continuous collision (time of impact against the walls) stops fast bodies tunnelling
  // through thin geometry, and Box2D's time of impact only acts on a body that moves more than
  // about three linear slops (1.5 cm) in a step: measured with 100 start offsets per speed, a
  // wall contact came a sub-step later without it from 1.7 cm per step on, never at 1.5 cm or
  // less. Below that (and below a tenth of the radius: no tunnelling) the pass over all bodies
  // at every step is wasted; with the defaults a robot moves at most 1.1 cm per sub-step. Faster
  // robots keep it, so their runs are as before. In a mixed fleet the fastest robot and the
  // smallest decide.
  double fastest_cap = 0.0, smallest_radius = std::numeric_limits<double>::infinity();
  for (const RobotModel& m : models) {
    fastest_cap = std::max(fastest_cap, tracking_speed_cap_mps(m));
    smallest_radius = std::min(smallest_radius, m.radius_m);
  }
  const double step_m = fastest_cap / params.physics_hz;
  world.SetContinuousPhysics(step_m >= std::min(0.1 * smallest_radius, 3.0 * b2_linearSlop));
}

std::unique_ptr<Executor> make_box2d_executor(const Arena& arena, std::span<const Vec2> starts,
                                              std::span<const RobotModel> models,
                                              const Params& params, ThreadPool* pool) {
  return std::make_unique<Box2DExecutor>(arena, starts, models, params, pool);
}

std::unique_ptr<Executor> make_analytic_executor(const Arena& arena, std::span<const Vec2> starts,
                                                 std::span<const RobotModel> models,
                                                 const Params& params) {
  return std::make_unique<AnalyticExecutor>(arena, starts, models, params);
}

}  // namespace multinav
