// Timing of Approach 1's training pieces (not run by ctest): the oracle's precomputation, one
// fitness evaluation, one network decision, one oracle decision. Usage:
//   training_bench [safe|paper] [scenes] [threads] [repeats]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../../fleet_defaults.hpp"
#include "coordination/studies/training.hpp"
#include "planners/genome.hpp"
#include "planners/oracle_planner.hpp"
#include "scenes/foundation/rng.hpp"

using namespace multinav;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  TrainingOptions o;
  if (argc > 1) o.preset = std::string(argv[1]) == "paper" ? Preset::paper : Preset::safe;
  o.scenes = argc > 2 ? std::atoi(argv[2]) : 200;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 20;

  double t = now_s();
  const ImitationSet set = build_imitation_set(o, threads);
  std::printf("precompute: %d scenes, %zu decisions, %.2f s wall (%d threads)\n", o.scenes,
              set.decisions.size(), now_s() - t, threads);

  int may_hit = 0, may_leave = 0, target_hits = 0, target_violations = 0;
  for (const ImitationDecision& d : set.decisions) {
    may_hit += d.may_hit;
    may_leave += d.may_leave;
    const DecisionPenalty pen =
        decision_penalty(d, PlanCommand{d.target_deviation, d.target_accel}, set.params);
    target_hits += pen.hit;
    target_violations += pen.violation;
    if (pen.violation && std::getenv("NN_BENCH_DEBUG") && target_violations < 4) {
      RobotView self, other;
      self.state = d.self;
      self.goal = d.self.p + 10.0 * unit_vector(d.goal_line);
      other.state.p = d.other_p;
      OracleOptions oo;
      oo.arena = {d.arena_w, d.arena_h};
      const OracleResult r = oracle_decision(self, other, set.params, oo);
      std::printf(
          "violating target: p (%.3f, %.3f) heading %.1f v %.3f goal line %.1f target %.1f "
          "%.4f | oracle now %.1f feasible %d\n",
          d.self.p.x(), d.self.p.y(), rad_to_deg(d.self.heading), d.self.v, rad_to_deg(d.goal_line),
          rad_to_deg(d.target_deviation), d.target_accel, rad_to_deg(r.command.deviation_rad),
          r.feasible);
    }
  }
  std::printf("prefilters: may_hit %d, may_leave %d; oracle targets: %d hits, %d violations\n",
              may_hit, may_leave, target_hits, target_violations);

  Rng rng(7);
  std::vector<BitString> genomes(repeats, BitString(kGenomeBits));
  for (auto& g : genomes)
    for (auto& b : g) b = rng.next_u64() & 1u;
  std::vector<double> per_eval;
  double sink = 0.0;
  for (const BitString& g : genomes) {
    const Network net = decode_genome(g);
    t = now_s();
    sink += imitation_fitness(net, set).fitness;
    per_eval.push_back(now_s() - t);
  }
  std::sort(per_eval.begin(), per_eval.end());
  std::printf("fitness evaluation: median %.3f ms (%zu decisions: %.1f ns per decision)\n",
              per_eval[per_eval.size() / 2] * 1e3, set.decisions.size(),
              per_eval[per_eval.size() / 2] / set.decisions.size() * 1e9);

  const Network net = decode_genome(genomes[0]);
  const int n = 2000000;
  t = now_s();
  for (int i = 0; i < n; ++i) {
    const ImitationDecision& d = set.decisions[i % set.decisions.size()];
    sink += network_decision(net, 3.0 + d.closeness, d.frontness, set.params).accel;
  }
  std::printf("network decision: %.1f ns (%d hidden neurons)\n", (now_s() - t) / n * 1e9,
              net.hidden_count());

  const int m = std::min<int>(2000, static_cast<int>(set.decisions.size()));
  t = now_s();
  for (int i = 0; i < m; ++i) {
    const ImitationDecision& d = set.decisions[i];
    RobotView self, other;
    self.state = d.self;
    self.goal = d.self.p + 10.0 * unit_vector(d.goal_line);
    other.state.p = d.other_p;
    other.state.v = d.other_v.norm();
    other.state.heading = heading_of(d.other_v);
    sink += oracle_decision(self, other, set.params).command.accel;
  }
  std::printf("oracle decision: %.1f us\n", (now_s() - t) / m * 1e6);
  return sink == 12345.678 ? 1 : 0;
}
