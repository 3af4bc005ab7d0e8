// The Box2D executor: bodies follow plans under physics, and contacts are caught (SPEC 2, 8).
#include "engine/world.hpp"

#include <gtest/gtest.h>

namespace multinav {
namespace {

TEST(Box2DExecutor, BodyTracksItsPlan) {
  const Params params;
  const std::vector<Vec2> starts{Vec2(2, 2)};
  auto world = make_box2d_executor(Arena{19.95, 19.95}, starts, params);
  const Trajectory plan = make_segment({Vec2(2, 2), 0.0, 0.0}, 0.7, 0.05, 16.0, params);
  int samples = 0;
  world->execute(std::vector<Trajectory>{plan}, 0.0, 16.0, 0.5, [&](double) { ++samples; });
  EXPECT_EQ(samples, 32);  // every 0.5 s up to 16 s
  // Box2D works in float: centimetre agreement with the closed form after 16 s.
  EXPECT_NEAR((world->position(0) - plan.state_at(16.0).p).norm(), 0.0, 1e-3);
  EXPECT_TRUE(world->contacts().empty());
}

TEST(Box2DExecutor, HeadOnCollisionIsRecordedAsAContact) {
  const Params params;
  const std::vector<Vec2> starts{Vec2(5, 10), Vec2(15, 10)};
  auto world = make_box2d_executor(Arena{19.95, 19.95}, starts, params);
  const std::vector<Trajectory> plans{make_segment({starts[0], 0.0, 0.3}, 0.0, 0.05, 20.0, params),
                                      make_segment({starts[1], kPi, 0.3}, kPi, 0.05, 20.0, params)};
  world->execute(plans, 0.0, 20.0, 0.0, {});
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
  auto world = make_box2d_executor(Arena{19.95, 19.95}, starts, params);
  const std::vector<Trajectory> plans{make_segment({starts[0], kPi, 0.3}, kPi, 0.0, 10.0, params)};
  world->execute(plans, 0.0, 10.0, 0.0, {});
  ASSERT_EQ(world->contacts().size(), 1u);
  EXPECT_EQ(world->contacts()[0].b, ContactEvent::kWall);
  EXPECT_NEAR(world->contacts()[0].point.x(), 0.0, 0.02);
  EXPECT_GT(world->position(0).x(), 0.45);  // the wall stops it
}

TEST(AnalyticExecutor, DetectsOverlapAsContact) {
  const Params params;
  const std::vector<Vec2> starts{Vec2(5, 10), Vec2(15, 10)};
  auto world = make_analytic_executor(Arena{19.95, 19.95}, starts, params);
  const std::vector<Trajectory> plans{make_segment({starts[0], 0.0, 0.3}, 0.0, 0.0, 20.0, params),
                                      make_segment({starts[1], kPi, 0.3}, kPi, 0.0, 20.0, params)};
  world->execute(plans, 0.0, 20.0, 0.0, {});
  ASSERT_EQ(world->contacts().size(), 1u);
  EXPECT_NEAR(world->contacts()[0].t, 15.0, params.check_step_s + 1e-9);
}

}  // namespace
}  // namespace multinav
