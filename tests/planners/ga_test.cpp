// The binary GA: determinism (seed, thread count), elitism, improvement, state round trips.
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>

#include "planners/ga.hpp"

namespace multinav {
namespace {

// OneMax-like: the number of zero bits, weighted so that ties are rare.
double zeros(const BitString& g) {
  double f = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) f += g[i] ? 0.0 : 1.0 + 1e-3 * (i % 7);
  return f;
}

GaParams small(std::uint64_t seed) {
  GaParams p;
  p.population = 30;
  p.generations = 25;
  p.seed = seed;
  return p;
}

GaState run(const GaParams& p, int threads) {
  GeneticAlgorithm ga(p, 120, zeros, {}, threads);
  GaState s = ga.initial();
  while (!ga.done(s)) ga.step(s);
  return s;
}

TEST(Ga, SameSeedSameResultForAnyThreadCount) {
  const GaState a = run(small(5), 1), b = run(small(5), 2), c = run(small(5), 7);
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.best, c.best);
  EXPECT_EQ(a.population, b.population);
  EXPECT_EQ(a.fitness, c.fitness);
  EXPECT_EQ(a.rng_state, b.rng_state);
  const GaState d = run(small(6), 2);
  EXPECT_NE(a.population, d.population);
}

TEST(Ga, ImprovesAndKeepsItsElite) {
  const GaState s = run(small(3), 2);
  ASSERT_EQ(s.curve.size(), 26u);
  EXPECT_LT(s.curve.back().best, s.curve.front().best);
  for (std::size_t g = 1; g < s.curve.size(); ++g) {
    EXPECT_LE(s.curve[g].best, s.curve[g - 1].best);  // elitism 1
    EXPECT_EQ(s.curve[g].generation, static_cast<int>(g));
  }
  EXPECT_EQ(s.best_fitness, s.curve.back().best);
  EXPECT_EQ(zeros(s.best), s.best_fitness);
}

TEST(Ga, ReusesEvaluationsOnlyForEqualCanonicalForms) {
  std::atomic<int> calls{0};
  GaParams p = small(2);
  p.mutation = 0.0;
  p.crossover = 0.0;  // children are copies: everything after generation 0 is reused
  GeneticAlgorithm ga(
      p, 64,
      [&](const BitString& g) {
        ++calls;
        return zeros(g);
      },
      {}, 2);
  GaState s = ga.initial();
  const int first = calls.load();
  ga.step(s);
  ga.step(s);
  EXPECT_EQ(calls.load(), first);
  EXPECT_LE(first, p.population);
}

TEST(Ga, StateRoundTripsThroughJson) {
  GeneticAlgorithm ga(small(4), 120, zeros, {}, 2);
  GaState s = ga.initial();
  ga.step(s);
  const GaState t =
      ga_state_from_json(nlohmann::json::parse(ga_state_to_json(s).dump()), 120, 30, "ckpt");
  EXPECT_EQ(t.population, s.population);
  EXPECT_EQ(t.fitness, s.fitness);
  EXPECT_EQ(t.rng_state, s.rng_state);
  EXPECT_EQ(t.best, s.best);
  EXPECT_EQ(t.best_fitness, s.best_fitness);
  ASSERT_EQ(t.curve.size(), s.curve.size());
  EXPECT_EQ(t.curve[1].mean, s.curve[1].mean);
  // Continuing either gives the same next generation.
  GaState u = t;
  ga.step(s);
  ga.step(u);
  EXPECT_EQ(u.population, s.population);

  nlohmann::json bad = ga_state_to_json(s);
  bad["rng_state"] = "xyz";
  EXPECT_THROW(ga_state_from_json(bad, 120, 30, "ckpt"), std::invalid_argument);
  bad = ga_state_to_json(s);
  bad["population"].erase(0);
  EXPECT_THROW(ga_state_from_json(bad, 120, 30, "ckpt"), std::invalid_argument);
  bad = ga_state_to_json(s);
  bad["best"] = "01";
  EXPECT_THROW(ga_state_from_json(bad, 120, 30, "ckpt"), std::invalid_argument);
}

TEST(Ga, RejectsBadParameters) {
  GaParams p;
  p.population = 1;
  EXPECT_FALSE(check_ga_params(p).empty());
  p = GaParams{};
  p.mutation = 1.5;
  EXPECT_FALSE(check_ga_params(p).empty());
  p = GaParams{};
  p.elitism = p.population;
  EXPECT_FALSE(check_ga_params(p).empty());
  p = GaParams{};
  p.tournament = 0;
  EXPECT_THROW(GeneticAlgorithm(p, 10, zeros), std::invalid_argument);
  EXPECT_TRUE(check_ga_params(GaParams{}).empty());
}

TEST(Ga, ParallelForRunsEveryIndexAndRethrows) {
  std::vector<int> hit(100, 0);
  parallel_for(100, 3, [&](int i) { hit[i] += 1; });
  for (int h : hit) EXPECT_EQ(h, 1);
  EXPECT_THROW(parallel_for(10, 2,
                            [](int i) {
                              if (i == 4) throw std::runtime_error("boom");
                            }),
               std::runtime_error);
}

}  // namespace
}  // namespace multinav
