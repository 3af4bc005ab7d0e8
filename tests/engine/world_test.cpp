// The Box2D executor: bodies follow plans under physics, and contacts are caught (SPEC 2, 8).
#include "engine/world.hpp"
#include "../fleet_defaults.hpp"

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "scenes/foundation/parallel.hpp"

namespace multinav {
namespace {

/// One fleet robot's model per start.
std::vector<RobotModel> fleet(std::span<const Vec2> starts, const Params& params) {
  return std::vector<RobotModel>(starts.size(), default_robot_model(params));
}

TEST(Box2DExecutor, BodyTracksItsPlan) {
  const Params params;
  const std::vector<Vec2> starts{Vec2(2, 2)};
  auto world = make_box2d_executor(Arena{19.95, 19.95}, starts, fleet(starts, params), params);
  const Trajectory plan = make_segment({Vec2(2, 2), 0.0, 0.0}, 0.7, 0.05, 16.0, params);
  int samples = 0;
  world->execute(std::vector<Trajectory>{plan}, 0.0, 16.0, 0.5,
                 [&](double, std::span<const Vec2>) { ++samples; });
  EXPECT_EQ(samples, 32);  // every 0.5 s up to 16 s
  // Box2D works in float: centimetre agreement with the closed form after 16 s.
  EXPECT_NEAR((world->position(0) - plan.state_at(16.0).p).norm(), 0.0, 1e-3);
  EXPECT_TRUE(world->contacts().empty());
}

const std::vector<Vec2> kHeadOnStarts{Vec2(5, 10), Vec2(15, 10)};

// The two robots of kHeadOnStarts driving at each other from 0.3 m/s (accelerating at `accel`)
// for 20 s, in `world`.
void run_head_on(Executor& world, double accel, const Params& params) {
  const std::vector<Trajectory> plans{
      make_segment({kHeadOnStarts[0], 0.0, 0.3}, 0.0, accel, 20.0, params),
      make_segment({kHeadOnStarts[1], kPi, 0.3}, kPi, accel, 20.0, params)};
  world.execute(plans, 0.0, 20.0, 0.0, {});
}

TEST(Box2DExecutor, HeadOnCollisionIsRecordedAsAContact) {
  const Params params;
  auto world =
      make_box2d_executor(Arena{19.95, 19.95}, kHeadOnStarts, fleet(kHeadOnStarts, params), params);
  run_head_on(*world, 0.05, params);
  ASSERT_FALSE(world->contacts().empty());
  const ContactEvent& c = world->contacts().front();
  EXPECT_EQ(c.a, 0);
  EXPECT_EQ(c.b, 1);
  // They meet when the 9 m gap between the disks closes at 0.6 m/s: t = 15 s, at x = 10.
  EXPECT_NEAR(c.t, 9.0 / 0.6, 0.05);
  EXPECT_NEAR(c.point.x(), 10.0, 0.05);
  EXPECT_NEAR(world->closest_pair().distance, 1.0, 0.02);
  EXPECT_EQ(world->closest_pair().a, 0);
  EXPECT_EQ(world->closest_pair().b, 1);
  EXPECT_NEAR(world->closest_pair().point.x(), 10.0, 0.05);
  // Physics keeps them apart: the disks do not pass through each other.
  EXPECT_LT(world->position(0).x(), world->position(1).x());
}

TEST(Box2DExecutor, WallContactIsRecorded) {
  const Params params;
  const std::vector<Vec2> starts{Vec2(2, 10)};
  auto world = make_box2d_executor(Arena{19.95, 19.95}, starts, fleet(starts, params), params);
  const std::vector<Trajectory> plans{make_segment({starts[0], kPi, 0.3}, kPi, 0.0, 10.0, params)};
  world->execute(plans, 0.0, 10.0, 0.0, {});
  ASSERT_EQ(world->contacts().size(), 1u);
  EXPECT_EQ(world->contacts()[0].b, ContactEvent::kWall);
  EXPECT_NEAR(world->contacts()[0].point.x(), 0.0, 0.02);
  EXPECT_GT(world->position(0).x(), 0.45);  // the wall stops it
}

// Robots on a ring driving through its centre: contacts, pushes and samples, so every output of
// the executor depends on the targets of every sub-step.
struct CrowdRun {
  std::vector<Vec2> positions;
  std::vector<ContactEvent> contacts;
  ClosestPair closest;
  double tracking_error_m = 0.0;
  std::vector<Vec2> sampled;
};

CrowdRun run_crowd(ThreadPool* pool) {
  const Params params;
  std::vector<Vec2> starts;
  std::vector<Trajectory> plans;
  for (int i = 0; i < 24; ++i) {
    const double a = 2.0 * kPi * i / 24.0;
    starts.push_back(Vec2(10.0, 10.0) + 8.0 * Vec2(std::cos(a), std::sin(a)));
    const double heading = a + kPi + 0.1 * (i % 3);
    plans.push_back(make_segment({starts.back(), heading, 0.2}, heading + 0.3, 0.05, 2.0, params));
  }
  auto world =
      make_box2d_executor(Arena{19.95, 19.95}, starts, fleet(starts, params), params, pool);
  CrowdRun run;
  for (int interval = 0; interval < 20; ++interval) {
    world->execute(plans, 2.0 * interval, 2.0, 0.25, [&](double, std::span<const Vec2> positions) {
      run.sampled.push_back(positions[interval % 24]);
    });
    for (int i = 0; i < 24; ++i) {
      const RobotState s = plans[i].state_at(2.0);
      plans[i] =
          make_segment({world->position(i), s.heading, s.v}, s.heading + 0.2, 0.05, 2.0, params);
    }
  }
  for (int i = 0; i < 24; ++i) run.positions.push_back(world->position(i));
  run.contacts = world->contacts();
  run.closest = world->closest_pair();
  run.tracking_error_m = world->max_tracking_error_m();
  return run;
}

TEST(Box2DExecutor, TargetsComputedAheadOnASecondThreadGiveTheSameRun) {
  const CrowdRun alone = run_crowd(nullptr);
  ThreadPool pool(2);
  const CrowdRun pooled = run_crowd(&pool);
  ASSERT_FALSE(alone.contacts.empty());
  EXPECT_GT(alone.tracking_error_m, 0.01);  // pushes: the bodies left their plans
  ASSERT_EQ(pooled.positions.size(), alone.positions.size());
  for (std::size_t i = 0; i < alone.positions.size(); ++i) {
    EXPECT_EQ(pooled.positions[i], alone.positions[i]) << "robot " << i;
  }
  ASSERT_EQ(pooled.contacts.size(), alone.contacts.size());
  for (std::size_t k = 0; k < alone.contacts.size(); ++k) {
    EXPECT_EQ(pooled.contacts[k].t, alone.contacts[k].t);
    EXPECT_EQ(pooled.contacts[k].a, alone.contacts[k].a);
    EXPECT_EQ(pooled.contacts[k].b, alone.contacts[k].b);
  }
  EXPECT_EQ(pooled.closest.distance, alone.closest.distance);
  EXPECT_EQ(pooled.closest.t, alone.closest.t);
  EXPECT_EQ(pooled.tracking_error_m, alone.tracking_error_m);
  EXPECT_EQ(pooled.sampled, alone.sampled);
}

TEST(Box2DExecutor, AThrowingSampleCallbackEndsTheIntervalOnBothThreads) {
  const Params params;
  // 4000 robots over a 10 s interval (600 sub-steps): more than the target ring holds (32 MiB is
  // 524 rows of 4000), so the target thread fills it and waits for the stepping thread, which
  // meanwhile hands over samples; the callback then runs on the target thread.
  std::vector<Vec2> starts;
  for (int i = 0; i < 4000; ++i) starts.push_back(Vec2(1.0 + 1.5 * (i % 64), 1.0 + 1.5 * (i / 64)));
  ThreadPool pool(2);
  auto world =
      make_box2d_executor(Arena{100.0, 100.0}, starts, fleet(starts, params), params, &pool);
  std::vector<Trajectory> plans;
  for (const Vec2& p : starts) plans.push_back(make_segment({p, 0.0, 0.2}, 0.0, 0.0, 10.0, params));
  int samples = 0;
  // Thrown at the first sample (0.25 s, sub-step 15): no later sample reaches the callback, and
  // the run ends with the callback's exception.
  EXPECT_THROW(world->execute(plans, 0.0, 10.0, 0.25,
                              [&](double, std::span<const Vec2>) {
                                ++samples;
                                throw std::runtime_error("disk full");
                              }),
               std::runtime_error);
  EXPECT_EQ(samples, 1);
  // The pool and the executor still work afterwards.
  world->execute(plans, 0.0, 0.5, 0.0, {});
  EXPECT_GT(world->position(0).x(), 1.05);
}

// Every sample (time and positions) for awkward spacings: finer than the sub-steps, not dividing
// the interval, coarser than it, and intervals that start off the sample grid. With a pool the
// samples go through the hand-over, which must have made room for all of them.
TEST(Box2DExecutor, SamplesAreTheSameWithAndWithoutAPool) {
  const Params params;
  const std::vector<Vec2> starts{Vec2(3, 3), Vec2(8, 4), Vec2(12, 15)};
  auto record = [&](ThreadPool* pool, double every, double t0, double duration) {
    auto world =
        make_box2d_executor(Arena{19.95, 19.95}, starts, fleet(starts, params), params, pool);
    std::vector<Trajectory> plans;
    for (const Vec2& p : starts)
      plans.push_back(make_segment({p, 0.3, 0.2}, 0.8, 0.05, 8.0, params));
    std::vector<double> times;
    std::vector<Vec2> positions;
    for (int interval = 0; interval < 3; ++interval) {
      world->execute(plans, t0 + interval * duration, duration, every,
                     [&](double t, std::span<const Vec2> p) {
                       times.push_back(t);
                       positions.insert(positions.end(), p.begin(), p.end());
                     });
    }
    return std::make_pair(times, positions);
  };
  ThreadPool pool(2);
  for (double every : {0.005, 0.1, 0.3, 0.7, 5.0}) {
    for (double t0 : {0.0, 0.37}) {
      for (double duration : {2.0, 1.3}) {
        const auto alone = record(nullptr, every, t0, duration);
        const auto pooled = record(&pool, every, t0, duration);
        ASSERT_FALSE(alone.first.empty());
        EXPECT_EQ(pooled.first, alone.first) << every << " " << t0 << " " << duration;
        EXPECT_EQ(pooled.second, alone.second) << every << " " << t0 << " " << duration;
      }
    }
  }
}

// engine/world.cpp defines Box2D's profiling timer as free; Box2D's own would time every island
// solve of these steps (200 isolated bodies: 200 islands), and the profile would not read 0.
TEST(Box2DTimer, Box2DCallsTheFreeTimer) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2CircleShape disk;
  disk.m_radius = 0.5f;
  for (int i = 0; i < 200; ++i) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(3.0f * static_cast<float>(i % 20), 3.0f * static_cast<float>(i / 20));
    def.linearVelocity.Set(1.0f, 0.5f);
    world.CreateBody(&def)->CreateFixture(&disk, 1.0f);
  }
  float profiled_ms = 0.0f;
  for (int k = 0; k < 20; ++k) {
    world.Step(0.01f, 8, 3);
    const b2Profile& p = world.GetProfile();
    profiled_ms += p.step + p.collide + p.solve + p.solveInit + p.solveVelocity + p.solvePosition +
                   p.broadphase + p.solveTOI;
  }
  EXPECT_EQ(profiled_ms, 0.0f);
}

// A small disk (0.3 m) and a big one (0.8 m) of kHeadOnStarts driving at each other at 0.3 m/s.
struct UnequalPair {
  std::vector<RobotModel> models;
  std::vector<Trajectory> plans;
  explicit UnequalPair(const Params& params) : models(fleet(kHeadOnStarts, params)) {
    models[0].radius_m = 0.3;
    models[1].radius_m = 0.8;
    plans = {make_segment({kHeadOnStarts[0], 0.0, 0.3}, 0.0, 0.0, 20.0, models[0], params),
             make_segment({kHeadOnStarts[1], kPi, 0.3}, kPi, 0.0, 20.0, models[1], params)};
  }
};

// They touch exactly when their centres are r_i + r_j = 1.1 m apart, and Box2D keeps them there.
TEST(Box2DExecutor, UnequalDisksTouchAtTheSumOfTheirRadii) {
  const Params params;
  const UnequalPair pair(params);
  auto world = make_box2d_executor(Arena{19.95, 19.95}, kHeadOnStarts, pair.models, params);
  double first_contact_gap = -1.0;
  world->execute(pair.plans, 0.0, 20.0, 1.0 / 60.0, [&](double, std::span<const Vec2> p) {
    if (first_contact_gap < 0.0 && !world->contacts().empty()) {
      first_contact_gap = (p[1] - p[0]).norm();
    }
  });
  ASSERT_FALSE(world->contacts().empty());
  const ContactEvent& c = world->contacts().front();
  EXPECT_EQ(c.a, 0);
  EXPECT_EQ(c.b, 1);
  // 10 m between centres close at 0.6 m/s until 1.1 m remain: t = 8.9 / 0.6 s. One sub-step of
  // closing (1 cm) and Box2D's skin are the tolerance.
  EXPECT_NEAR(c.t, 8.9 / 0.6, 0.05);
  // The contact point is on the small disk's rim: 0.3 m ahead of its centre.
  EXPECT_NEAR(c.point.x(), 5.0 + 0.3 * c.t + 0.3, 0.05);
  EXPECT_NEAR(world->closest_pair().distance, 1.1, 0.02);
  ASSERT_GE(first_contact_gap, 0.0);
  EXPECT_NEAR(first_contact_gap, 1.1, 0.02);
  // Not at two of either radius: the small disk alone would have touched at 0.6, the big at 1.6.
  EXPECT_GT(world->closest_pair().distance, 1.05);
}

TEST(AnalyticExecutor, UnequalDisksOverlapAtTheSumOfTheirRadii) {
  const Params params;
  const UnequalPair pair(params);
  auto world = make_analytic_executor(Arena{19.95, 19.95}, kHeadOnStarts, pair.models, params);
  world->execute(pair.plans, 0.0, 20.0, 0.0, {});
  ASSERT_EQ(world->contacts().size(), 1u);
  EXPECT_NEAR(world->contacts()[0].t, 8.9 / 0.6, params.check_step_s + 1e-9);
}

TEST(AnalyticExecutor, DetectsOverlapAsContact) {
  const Params params;
  auto world = make_analytic_executor(Arena{19.95, 19.95}, kHeadOnStarts,
                                      fleet(kHeadOnStarts, params), params);
  run_head_on(*world, 0.0, params);
  ASSERT_EQ(world->contacts().size(), 1u);
  EXPECT_NEAR(world->contacts()[0].t, 15.0, params.check_step_s + 1e-9);
}

}  // namespace
}  // namespace multinav
