// An experiment's jobs shared among ranks (coordination/studies/experiment_ranks.hpp): the job
// results' bytes, and run_experiment_shared against run_experiment. ctest also runs this binary
// under `mpirun -n 3` when MPI is found.
#include "coordination/studies/experiment_ranks.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "coordination/studies/experiment_format.hpp"

namespace multinav {
namespace {

RankGroup& group() {
  static const std::unique_ptr<RankGroup> g = make_rank_group();
  return *g;
}

ExperimentSpec small_spec(bool box2d) {
  ExperimentSpec spec;
  spec.scenes = random_experiment_scenes(3, 4, 11);
  spec.scenes.push_back({builtin_scene("head-on"), "built-in scene head-on"});
  spec.planners = {"pfm", "straight", "orca"};
  spec.strategies = {Strategy::one, Strategy::two};
  spec.presets = {Preset::safe};
  spec.box2d = box2d;
  return spec;
}

std::string json_of(const ExperimentSpec& spec, const std::vector<JobResult>& results,
                    bool timings) {
  CompareOutput output;
  output.format = CompareFormat::json;
  output.timings = timings;
  return format_experiment(spec, results, output);
}

TEST(JobResultBytes, RoundTripKeepsEveryNumberBitForBit) {
  const ExperimentSpec spec = small_spec(true);
  const ExperimentRun run = run_experiment(spec, 1);
  ASSERT_TRUE(run.complete);
  std::vector<JobResult> decoded;
  bool some_contact = false;
  for (const JobResult& r : run.results) {
    decoded.push_back(decode_job_result(encode_job_result(r)));
    EXPECT_EQ(decoded.back().run.contacts.size(), r.run.contacts.size());
    EXPECT_EQ(decoded.back().run.closest.distance, r.run.closest.distance);
    EXPECT_EQ(decoded.back().run.end_time_s, r.run.end_time_s);
    ASSERT_EQ(decoded.back().run.robots.size(), r.run.robots.size());
    for (std::size_t k = 0; k < r.run.robots.size(); ++k) {
      const auto& a = decoded.back().run.robots[k].path;
      const auto& b = r.run.robots[k].path;
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].x, b[i].x);
    }
    some_contact = some_contact || !r.run.contacts.empty();
  }
  // Timings included: the CPU times must survive too.
  EXPECT_EQ(json_of(spec, decoded, true), json_of(spec, run.results, true));
  // The straight planner collides head-on, so contacts are carried, not just empty.
  EXPECT_TRUE(some_contact);
}

TEST(JobResultBytes, RoundTripKeepsEachRobotsOwnModel) {
  JobResult result;
  result.run.robots.resize(2);
  result.run.robots[0].model = RobotModel{0.3, 0.45, 0.01, 0.07, 0.25};
  result.run.robots[1].model = RobotModel{0.8, 0.2, 0.004, 0.03, 0.1};
  const JobResult decoded = decode_job_result(encode_job_result(result));
  ASSERT_EQ(decoded.run.robots.size(), 2u);
  EXPECT_EQ(decoded.run.robots[0].model, result.run.robots[0].model);
  EXPECT_EQ(decoded.run.robots[1].model, result.run.robots[1].model);
}

TEST(JobResultBytes, OtherBytesAreRefused) {
  const ExperimentSpec spec = small_spec(false);
  const ExperimentRun run = run_experiment(spec, 1);
  ASSERT_TRUE(run.complete);
  const std::string bytes = encode_job_result(run.results[0]);
  EXPECT_THROW(decode_job_result(bytes.substr(0, bytes.size() - 1)), std::logic_error);
  EXPECT_THROW(decode_job_result(bytes + "x"), std::logic_error);
  EXPECT_THROW(decode_job_result(""), std::logic_error);
  JobResult with_decision = run.results[0];
  with_decision.run.decisions.emplace_back();
  EXPECT_THROW(encode_job_result(with_decision), std::logic_error);
}

TEST(ExperimentShared, SameResultsAsOneProcess) {
  for (const bool box2d : {false, true}) {
    const ExperimentSpec spec = small_spec(box2d);
    const ExperimentRun one = run_experiment(spec, 1);
    for (int threads : {1, 2}) {
      int last = 0;
      const ExperimentRun shared = run_experiment_shared(
          spec, threads, group(), [&](int done, int) { last = std::max(last, done); });
      ASSERT_TRUE(shared.complete);
      if (group().leader()) {
        EXPECT_EQ(json_of(spec, shared.results, false), json_of(spec, one.results, false));
        EXPECT_EQ(last, static_cast<int>(one.results.size()));
      } else {
        EXPECT_TRUE(shared.results.empty());
        EXPECT_EQ(last, 0);  // progress is rank 0's
      }
    }
  }
}

TEST(ExperimentShared, AStopEndsEveryRank) {
  const ExperimentSpec spec = small_spec(false);
  const ExperimentRun run = run_experiment_shared(spec, 1, group(), {}, [] { return true; });
  EXPECT_FALSE(run.complete);
  EXPECT_TRUE(run.results.empty());
}

}  // namespace
}  // namespace multinav
