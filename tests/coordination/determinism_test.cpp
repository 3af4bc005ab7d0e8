// Determinism: the same input gives the same report, byte for byte, whatever the build type, the
// compiler or the number of worker threads. Each case's report (without CPU timings) is hashed
// (FNV-1a 64) and compared with the committed golden values in determinism_golden.txt.
//
// An intended behaviour change (planner, coordination, physics, report format) changes the
// hashes: rerun this test with MULTINAV_UPDATE_GOLDEN=1, which rewrites determinism_golden.txt
// in the source tree and prints the new values, and commit that file in the same commit as the
// change, saying why the numbers moved. An unexplained change is a bug.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "coordination/report.hpp"
#include "coordination/run.hpp"
#include "coordination/studies/training.hpp"
#include "planners/ga.hpp"
#include "planners/planner.hpp"

namespace multinav {
namespace {

const std::string kGoldenPath =
    std::string(MULTINAV_SOURCE_DIR) + "/tests/coordination/determinism_golden.txt";

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

bool updating() {
  const char* v = std::getenv("MULTINAV_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

/// "name hash" lines; '#' starts a comment.
std::map<std::string, std::string> read_golden() {
  std::map<std::string, std::string> golden;
  std::ifstream in(kGoldenPath);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name, hash;
    if (fields >> name >> hash) golden[name] = hash;
  }
  return golden;
}

/// Rewrites the golden file with the new values of one test's cases, keeping the other test's.
void write_golden(const std::map<std::string, std::string>& values) {
  std::map<std::string, std::string> golden = read_golden();
  for (const auto& [k, v] : values) golden[k] = v;
  std::ofstream out(kGoldenPath, std::ios::trunc);
  out << "# FNV-1a 64 hashes of reports (timings off) and trained networks; written by\n"
         "# MULTINAV_UPDATE_GOLDEN=1 tests/coordination/determinism_test. Update only together\n"
         "# with the intended behaviour change that moves them, in the same commit.\n";
  for (const auto& [k, v] : golden) out << k << " " << v << "\n";
  std::printf("wrote %zu golden values to %s\n", values.size(), kGoldenPath.c_str());
}

struct RunCase {
  std::string scene, planner;
  Strategy strategy;
  Preset preset;
  std::string name() const {
    return "run/" + scene + "/" + planner + "/s" + std::to_string(static_cast<int>(strategy)) +
           "/" + std::string(preset_name(preset));
  }
};

std::vector<RunCase> run_cases() {
  std::vector<RunCase> cases;
  for (const char* scene : {"crossing", "paper-3"}) {
    for (const char* planner : {"nn", "pfm", "straight", "orca"}) {
      for (Strategy s : {Strategy::one, Strategy::two}) {
        for (Preset p : {Preset::safe, Preset::paper}) cases.push_back({scene, planner, s, p});
      }
    }
  }
  return cases;
}

std::string report_hash(const Scene& scene, const Params& params, const Planner& planner,
                        const RunCase& c, int planning_threads) {
  RunOptions options;
  options.strategy = c.strategy;  // Box2D, paths and decisions recorded: the full report
  options.threads = planning_threads;
  const RunResult result = run_scene(scene, params, planner, options);
  const ReportHeader header{c.planner, c.strategy, c.preset, /*timings=*/false};
  return hex(fnv1a64(report_text(report_to_json(scene, params, header, result))));
}

std::string run_hash(const RunCase& c, int planning_threads = 1) {
  const Scene scene = builtin_scene(c.scene);
  const std::unique_ptr<Planner> planner = make_planner(c.planner);
  // With the planner's declared defaults, as `multinav run` resolves them (none but orca's).
  const Params params = resolve_params(scene, planner_preset_params(c.preset, *planner),
                                       "preset " + std::string(preset_name(c.preset)), c.scene);
  validate_scene(scene, params, c.scene);
  return report_hash(scene, params, *planner, c, planning_threads);
}

/// Compares computed hashes with the golden ones (or records them when updating).
void check_against_golden(const std::map<std::string, std::string>& computed) {
  if (updating()) {
    write_golden(computed);
    for (const auto& [k, v] : computed) std::printf("%s %s\n", k.c_str(), v.c_str());
    return;
  }
  const auto golden = read_golden();
  for (const auto& [name, hash] : computed) {
    const auto it = golden.find(name);
    if (it == golden.end()) {
      ADD_FAILURE() << name << ": no golden value in " << kGoldenPath
                    << " (run with MULTINAV_UPDATE_GOLDEN=1 to record it)";
    } else {
      EXPECT_EQ(hash, it->second) << name
                                  << " changed. If the change of behaviour is intended, rerun with "
                                  << "MULTINAV_UPDATE_GOLDEN=1 and commit " << kGoldenPath
                                  << " with it.";
    }
  }
}

TEST(Determinism, RunReportsMatchGoldenWithOneAndTwoWorkers) {
  const std::vector<RunCase> cases = run_cases();
  // One worker first: these are the values compared with (or recorded as) the golden ones.
  std::vector<std::string> sequential(cases.size());
  parallel_for(static_cast<int>(cases.size()), 1,
               [&](int i) { sequential[i] = run_hash(cases[i]); });
  std::map<std::string, std::string> computed;
  for (std::size_t i = 0; i < cases.size(); ++i) computed[cases[i].name()] = sequential[i];
  check_against_golden(computed);

  // Two workers, each case on whichever thread picks it up: runs share nothing, so concurrent
  // runs must give the same bytes as the sequential ones.
  std::vector<std::string> parallel(cases.size());
  parallel_for(static_cast<int>(cases.size()), 2, [&](int i) { parallel[i] = run_hash(cases[i]); });
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(parallel[i], sequential[i]) << cases[i].name() << " differs with 2 workers";
  }
}

// One run planned on a pool of 2 threads (RunOptions::threads) must give the single-thread bytes:
// the safe cases (scored coordination, decision rounds, braking) against the golden values, and
// a crowd of 60 robots, where the phases really split, against its own single-thread run.
TEST(Determinism, RunReportsMatchGoldenWithTwoPlanningThreads) {
  std::map<std::string, std::string> computed;
  for (const RunCase& c : run_cases()) {
    if (c.preset == Preset::safe) computed[c.name()] = run_hash(c, 2);
  }
  if (!updating()) check_against_golden(computed);

  RandomSceneDef def;
  def.robots = 60;
  def.seed = 5;
  def.arena_w = def.arena_h = 0.0;
  const Scene scene = random_scene(def, preset_params(Preset::safe));
  Params params = resolve_params(scene, Preset::safe, "random-60");
  params.time_limit_s = 40.0;
  const RunCase c{"random-60", "nn", Strategy::two, Preset::safe};
  const std::unique_ptr<Planner> planner = make_planner(c.planner);
  EXPECT_EQ(report_hash(scene, params, *planner, c, 2), report_hash(scene, params, *planner, c, 1))
      << "a 60-robot run differs with 2 planning threads";
}

std::string training_hash(int threads) {
  TrainingOptions o;
  o.scenes = 4;
  o.robots = 8;
  o.seed = 7;
  o.ga.population = 8;
  o.ga.generations = 3;
  Trainer trainer(o, threads);
  GaState state = trainer.initial();
  while (!trainer.done(state)) trainer.step(state);
  return hex(fnv1a64(format_network_file(trained_network_file(o, state))));
}

TEST(Determinism, TrainingMatchesGoldenWithOneAndTwoThreads) {
  const std::string one = training_hash(1);
  check_against_golden({{"train/imitation/g3/p8/s4", one}});
  EXPECT_EQ(training_hash(2), one) << "training differs with 2 threads";
}

}  // namespace
}  // namespace multinav
