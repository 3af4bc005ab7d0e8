// RankGroup (coordination/studies/rank_group.hpp): one process here; ctest also runs this binary
// under `mpirun -n 3` when MPI is found, where the same expectations hold for the MPI world.
#include "coordination/studies/rank_group.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>

namespace multinav {
namespace {

// MPI may be initialised once per process: one group serves every test.
RankGroup& group() {
  static const std::unique_ptr<RankGroup> g = make_rank_group();
  return *g;
}

std::string payload_of(int i) {
  return "job " + std::to_string(i) + std::string(static_cast<std::size_t>(i % 7), 'x');
}

TEST(RankGroup, EveryJobRunsOnceAndPayloadsAreByIndex) {
  for (int threads : {1, 3}) {
    std::atomic<int> ran{0};
    const SharedRun run = group().share(50, threads,
                                        [&](int i) -> std::optional<std::string> {
                                          ++ran;
                                          return payload_of(i);
                                        },
                                        true, {});
    EXPECT_FALSE(run.stopped());
    ASSERT_EQ(run.payloads.size(), 50u);
    for (int i = 0; i < 50; ++i) EXPECT_EQ(run.payloads[i], payload_of(i));
    if (group().size() == 1) {
      EXPECT_EQ(ran.load(), 50);
    }
  }
}

TEST(RankGroup, GatheredOnTheLeaderOnly) {
  const SharedRun run = group().share(
      9, 1, [](int i) -> std::optional<std::string> { return payload_of(i); }, false, {});
  if (group().leader()) {
    ASSERT_EQ(run.payloads.size(), 9u);
    EXPECT_EQ(run.payloads[8], payload_of(8));
  } else {
    EXPECT_TRUE(run.payloads.empty());
  }
}

TEST(RankGroup, AFailingJobEndsTheShareOnEveryRank) {
  bool own = false, peer = false;
  try {
    group().share(40, 2,
                  [](int i) -> std::optional<std::string> {
                    if (i == 5) throw std::runtime_error("job 5 failed");
                    return payload_of(i);
                  },
                  true, {});
  } catch (const PeerRankFailed& e) {
    peer = true;
    EXPECT_EQ(e.exit_status(), 3);
  } catch (const std::runtime_error& e) {
    own = true;
    EXPECT_STREQ(e.what(), "job 5 failed");
  }
  EXPECT_TRUE(own || peer);
  // Exactly one rank ran job 5 and rethrew.
  EXPECT_EQ(group().agree(own ? 1 : 0), 1);
}

TEST(RankGroup, AStopRequestEndsTheShareWithItsSignal) {
  const SharedRun run = group().share(
      30, 1, [](int i) -> std::optional<std::string> { return payload_of(i); }, true,
      [] { return 15; });
  EXPECT_EQ(run.stop_signal, 15);
  EXPECT_TRUE(run.payloads.empty());
  const SharedRun early = group().share(30, 1,
                                        [](int i) -> std::optional<std::string> {
                                          if (i == 0) return std::nullopt;
                                          return payload_of(i);
                                        },
                                        true, {});
  EXPECT_TRUE(early.stopped());
}

TEST(RankGroup, LeaderDoesRethrowsOnTheLeaderOnly) {
  int calls = 0;
  group().leader_does([&] { ++calls; });
  EXPECT_EQ(calls, group().leader() ? 1 : 0);
  try {
    group().leader_does([] { throw std::invalid_argument("out.json: cannot write"); });
    ADD_FAILURE() << "no exception";
  } catch (const PeerRankFailed& e) {
    EXPECT_FALSE(group().leader());
    EXPECT_EQ(e.exit_status(), 2);
  } catch (const std::invalid_argument&) {
    EXPECT_TRUE(group().leader());
  }
}

TEST(RankGroup, ExitStatusOfAnError) {
  EXPECT_EQ(exit_status_of(std::make_exception_ptr(std::invalid_argument("x"))), 2);
  EXPECT_EQ(exit_status_of(std::make_exception_ptr(std::logic_error("x"))), 3);
}

}  // namespace
}  // namespace multinav
