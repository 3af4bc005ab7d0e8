// The hand-over of path samples from the Box2D executor's stepping thread to the thread that
// runs the sample callback.
#include "engine/sample_hand_over.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace multinav {
namespace {

std::vector<Vec2> positions_at(int k) {
  return {Vec2(k, 0.5 * k), Vec2(-k, 2.0), Vec2(0.0, k * k)};
}

TEST(SampleHandOver, GivesEverySampleInOrderOnTheOtherThread) {
  SampleHandOver samples;
  for (int interval = 0; interval < 3; ++interval) {
    const int count = 9 + interval;
    samples.start(3, count);
    ASSERT_EQ(samples.capacity(), count);
    std::vector<double> times;
    int wrong = 0;
    std::thread giving([&] {
      samples.give([&](double t, std::span<const Vec2> positions) {
        const std::vector<Vec2> expected = positions_at(static_cast<int>(times.size()));
        if (positions.size() != expected.size() ||
            !std::equal(positions.begin(), positions.end(), expected.begin()))
          ++wrong;
        times.push_back(t);
      });
    });
    for (int k = 0; k < count; ++k) {
      const std::vector<Vec2> p = positions_at(k);
      samples.put(interval + 0.25 * k, p);
      // Now and then the giving thread has to wait for the next sample.
      if (k % 3 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    samples.close();
    giving.join();
    EXPECT_EQ(wrong, 0);
    ASSERT_EQ(static_cast<int>(times.size()), count);
    for (int k = 0; k < count; ++k) EXPECT_EQ(times[k], interval + 0.25 * k);
  }
}

TEST(SampleHandOver, CloseEndsTheWaitWithNoSampleLeft) {
  SampleHandOver samples;
  samples.start(3, 4);
  int given = 0;
  std::thread giving([&] { samples.give([&](double, std::span<const Vec2>) { ++given; }); });
  // Long enough for the giving thread to wait for a sample that never comes: only close() ends
  // that wait.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  samples.close();
  giving.join();
  EXPECT_EQ(given, 0);
}

TEST(SampleHandOver, AThrowingCallbackSetsFailedAndTheLaterSamplesAreDropped) {
  SampleHandOver samples;
  samples.start(3, 5);
  for (int k = 0; k < 3; ++k) samples.put(k, positions_at(k));
  samples.close();
  int given = 0;
  EXPECT_THROW(samples.give([&](double, std::span<const Vec2>) {
    if (++given == 2) throw std::runtime_error("disk full");
  }),
               std::runtime_error);
  EXPECT_EQ(given, 2);  // the third sample is dropped
  EXPECT_TRUE(samples.failed());
  samples.start(3, 5);
  EXPECT_FALSE(samples.failed());
}

TEST(SampleHandOver, RefusesMoreSamplesThanItMadeRoomFor) {
  SampleHandOver samples;
  samples.start(3, 2);
  samples.put(0.0, positions_at(0));
  samples.put(1.0, positions_at(1));
  EXPECT_THROW(samples.put(2.0, positions_at(2)), std::logic_error);
  samples.start(3, 2);
  EXPECT_THROW(samples.put(0.0, std::vector<Vec2>(2)), std::logic_error);  // two robots, not 3
}

}  // namespace
}  // namespace multinav
