#include "coordination/studies/training.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coordination/partial_coordination.hpp"
#include "coordination/run.hpp"
#include "engine/trajectory.hpp"
#include "planners/nn_path.hpp"
#include "planners/nn_planner.hpp"
#include "planners/oracle_planner.hpp"
#include "scenes/foundation/json_input.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {

std::string_view fitness_mode_name(FitnessMode mode) {
  return mode == FitnessMode::imitation ? "imitation" : "travel-time";
}

std::optional<FitnessMode> parse_fitness_mode(std::string_view name) {
  if (name == "imitation") return FitnessMode::imitation;
  if (name == "travel-time") return FitnessMode::travel_time;
  return std::nullopt;
}

std::string check_training_options(const TrainingOptions& o) {
  if (o.scenes < 1 || o.scenes > 100000) return "scenes must be in [1, 100000]";
  if (o.robots < 1 || o.robots > 1000) return "robots must be in [1, 1000]";
  return check_ga_params(o.ga);
}

std::string training_command(const TrainingOptions& o) {
  std::string cmd = "multinav train --fitness " + std::string(fitness_mode_name(o.fitness)) +
                    " --preset " + std::string(preset_name(o.preset)) + " --seed " +
                    std::to_string(o.seed) + " --scenes " + std::to_string(o.scenes) +
                    " --population " + std::to_string(o.ga.population) + " --generations " +
                    std::to_string(o.ga.generations);
  const GaParams defaults;
  if (o.ga.crossover != defaults.crossover) cmd += " --crossover " + number_text(o.ga.crossover);
  if (o.ga.mutation != defaults.mutation) cmd += " --mutation " + number_text(o.ga.mutation);
  if (o.ga.tournament != defaults.tournament) {
    cmd += " --tournament " + std::to_string(o.ga.tournament);
  }
  if (o.ga.elitism != defaults.elitism) cmd += " --elitism " + std::to_string(o.ga.elitism);
  if (o.robots != 8) cmd += " --robots " + std::to_string(o.robots);
  if (o.weights == WeightRange::symmetric) cmd += " --signed-weights";
  return cmd;
}

std::uint64_t training_scene_seed(std::uint64_t seed, int k) {
  return derive_seed(seed, static_cast<std::uint64_t>(k)) | (1ull << 63);
}

std::uint64_t training_ga_seed(std::uint64_t seed) {
  // Index 2^40 is far beyond any scene index: the GA's stream is independent of the scenes'.
  return derive_seed(seed, 1ull << 40);
}

Scene training_scene(const TrainingOptions& options, const Params& params, int k) {
  RandomSceneDef def;
  def.robots = options.robots;
  def.seed = training_scene_seed(options.seed, k);
  Scene scene = random_scene(def, params);
  scene.name = "train-" + std::to_string(k);
  return scene;
}

namespace {

// Farthest the robot can travel in time t from speed v0 (at a_max, capped at v_max): an upper
// bound for every action the network may choose.
double reach_bound(double v0, double t, const Params& p) {
  return t * std::min(std::max(v0, 0.0) + p.a_max * t, std::max(p.v_max, v0));
}

ImitationDecision record_decision(const PlanRequest& req, const PlanCommand& cmd, double arena_w,
                                  double arena_h) {
  const Params& p = req.params;
  const RobotView& self = req.robots[req.self];
  const RobotView& other = req.robots[req.critical];
  ImitationDecision d;
  const NnInputs in = encode_inputs(req.distance_m, req.angle_rad, p);
  d.closeness = in.closeness;
  d.frontness = in.frontness;
  d.turn_sign = in.turn_sign;
  d.target_deviation = cmd.deviation_rad;
  d.target_accel = cmd.accel;
  d.self = self.state;
  d.goal_line = self.goal_heading();
  d.other_p = other.state.p;
  d.other_v = other.velocity();
  d.arena_w = arena_w;
  d.arena_h = arena_h;
  const double contact = 2.0 * p.radius_m;
  d.may_hit = false;
  const int steps = std::max(1, static_cast<int>(std::ceil(p.dt_s / p.check_step_s)));
  for (int k = 1; k <= steps && !d.may_hit; ++k) {
    const double t = p.dt_s * k / steps;
    const Vec2 o = d.other_p + d.other_v * t;
    d.may_hit = (o - d.self.p).norm() - reach_bound(d.self.v, t, p) < contact + 1e-9;
  }
  const Vec2& s = d.self.p;
  const double wall = std::min({s.x(), s.y(), arena_w - s.x(), arena_h - s.y()});
  // Within reach of a wall, or already touching one (then any outward motion counts).
  d.may_leave = wall - reach_bound(d.self.v, p.dt_s, p) < p.radius_m + 1e-6;
  return d;
}

FitnessBreakdown finish(FitnessBreakdown b, const Network& net, const FitnessPenalties& pen) {
  b.few_neurons = net.hidden_count() < pen.min_neurons;
  b.fitness = b.base + pen.hit * static_cast<double>(b.hits) +
              pen.violation * static_cast<double>(b.violations) +
              (b.few_neurons ? pen.few_neurons : 0.0);
  return b;
}

}  // namespace

ImitationSet build_imitation_set(const TrainingOptions& options, int threads,
                                 const TrainingStop& stop) {
  ImitationSet set;
  set.params = preset_params(options.preset);
  std::vector<std::vector<ImitationDecision>> per_scene(options.scenes);
  parallel_for(options.scenes, threads, [&](int k) {
    const Scene scene = training_scene(options, set.params, k);
    OracleOptions oo;
    oo.arena_w = scene.arena_w;
    oo.arena_h = scene.arena_h;
    const OraclePlanner oracle(oo);
    std::vector<ImitationDecision>& out = per_scene[k];
    std::mutex m;  // the observer's calls are not promised to be on one thread
    RunOptions ro;
    ro.box2d = false;
    ro.path_every_s = 0.0;
    ro.record_decisions = false;
    ro.observer = [&](const PlanRequest& req, const PlanCommand& cmd) {
      if (req.critical < 0) return;
      std::lock_guard<std::mutex> lock(m);
      out.push_back(record_decision(req, cmd, scene.arena_w, scene.arena_h));
    };
    ro.stop = stop;
    if (run_scene(scene, set.params, oracle, ro).stopped) throw TrainingStopped();
  });
  set.scene_begin.push_back(0);
  for (const auto& v : per_scene) {
    set.decisions.insert(set.decisions.end(), v.begin(), v.end());
    set.scene_begin.push_back(static_cast<int>(set.decisions.size()));
  }
  return set;
}

DecisionPenalty decision_penalty(const ImitationDecision& d, const PlanCommand& cmd,
                                 const Params& p) {
  DecisionPenalty out;
  const double heading = d.goal_line + cmd.deviation_rad;
  out.violation =
      p.on_violation == OnViolation::stop &&
      std::abs(wrap_angle(heading - d.self.heading)) > p.omega_max_rad_s() * p.dt_s + 1e-9;
  bool check_hit = d.may_hit, check_leave = d.may_leave && !out.violation;
  if (!check_hit && !check_leave) return out;
  const FastPath path(make_segment(d.self, heading, cmd.accel, p.dt_s, p));
  const double r = p.radius_m;
  const double contact = 2.0 * r;
  const double leave_at = outside_amount(d.self.p, r, Arena{d.arena_w, d.arena_h}) + 1e-9;
  const double v_self = path.max_speed();
  const double v_rel = v_self + d.other_v.norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(p.dt_s / p.check_step_s)));
  const double step_s = p.dt_s / steps;
  // The sample times of coordination's leaves_arena (dT k / steps), so both agree on what a
  // violation is. Samples are skipped only where a check provably passes: the distance to the
  // critical robot shrinks by at most v_rel per second, the signed distance past a wall grows by
  // at most v_self per second (a 0.999 factor keeps the skip strictly conservative).
  for (int k = 1; k <= steps && (check_hit || check_leave);) {
    const double t = p.dt_s * k / steps;
    const Vec2 q = path.position(t);
    double skip_s = 1e300;
    if (check_hit) {
      const double gap = (q - (d.other_p + d.other_v * t)).norm() - contact;
      if (gap < 0.0) {
        out.hit = true;
        check_hit = false;
      } else if (v_rel > 0.0) {
        skip_s = std::min(skip_s, 0.999 * gap / v_rel);
      }
    }
    if (check_leave) {
      const double past =
          std::max({r - q.x(), r - q.y(), q.x() - (d.arena_w - r), q.y() - (d.arena_h - r)});
      if (past > leave_at) {
        out.violation = true;
        check_leave = false;
      } else if (v_self > 0.0) {
        skip_s = std::min(skip_s, 0.999 * (leave_at - past) / v_self);
      }
    }
    k += std::max(1, static_cast<int>(std::min(skip_s / step_s, 1e9)));
  }
  return out;
}

FitnessBreakdown imitation_fitness(const Network& net, const ImitationSet& set,
                                   const FitnessPenalties& penalties) {
  const Params& p = set.params;
  const double dev_scale = 1.0 / (0.5 * kPi);
  const double acc_range = p.a_max - p.a_min;
  const double acc_scale = acc_range > 0.0 ? 1.0 / acc_range : 0.0;

  FitnessBreakdown b;
  double sum_of_means = 0.0;
  int scenes_with = 0;
  const int nscenes = static_cast<int>(set.scene_begin.size()) - 1;
  for (int s = 0; s < nscenes; ++s) {
    const int first = set.scene_begin[s], last = set.scene_begin[s + 1];
    if (first == last) continue;
    double err = 0.0;
    for (int i = first; i < last; ++i) {
      const ImitationDecision& d = set.decisions[i];
      const PlanCommand cmd = decode_outputs(net.forward(d.closeness, d.frontness), d.turn_sign, p);
      err += std::abs(d.target_deviation - cmd.deviation_rad) * dev_scale +
             std::abs(d.target_accel - cmd.accel) * acc_scale;
      const DecisionPenalty pen = decision_penalty(d, cmd, p);
      b.hits += pen.hit ? 1 : 0;
      b.violations += pen.violation ? 1 : 0;
    }
    b.decisions += last - first;
    sum_of_means += err / (last - first);
    ++scenes_with;
  }
  b.base = scenes_with > 0 ? sum_of_means / scenes_with : 0.0;
  return finish(b, net, penalties);
}

FitnessBreakdown travel_time_fitness(const Network& net, std::span<const Scene> scenes,
                                     const Params& params, const FitnessPenalties& penalties,
                                     const TrainingStop& stop) {
  const NnPlanner planner(net);
  RunOptions ro;
  ro.stop = stop;
  ro.box2d = false;
  ro.path_every_s = 0.0;
  ro.record_decisions = false;
  FitnessBreakdown b;
  double total = 0.0;
  for (const Scene& scene : scenes) {
    const RunResult result = run_scene(scene, params, planner, ro);
    if (result.stopped) throw TrainingStopped();
    total += result.total_travel_time_s;
    b.hits += result.robot_contacts;
    for (const RobotResult& robot : result.robots) b.violations += robot.violations;
    b.decisions += result.planner_calls;
  }
  b.base = scenes.empty() ? 0.0 : total / static_cast<double>(scenes.size());
  return finish(b, net, penalties);
}

Trainer::Trainer(const TrainingOptions& options, int threads, TrainingStop stop)
    : options_(options),
      stop_(std::move(stop)),
      params_(preset_params(options.preset)),
      ga_(
          [&] {
            const std::string problem = check_training_options(options);
            if (!problem.empty()) throw std::invalid_argument("training: " + problem);
            GaParams ga = options.ga;
            ga.seed = training_ga_seed(options.seed);
            return ga;
          }(),
          kGenomeBits, [this](const BitString& g) { return evaluate(g).fitness; },
          [](const BitString& g) { return canonical_genome(g); }, threads) {
  const int nthreads = resolve_threads(threads);
  if (options_.fitness == FitnessMode::imitation) {
    set_ = build_imitation_set(options_, nthreads, stop_);
  } else {
    scenes_.resize(options_.scenes);
    parallel_for(options_.scenes, nthreads,
                 [&](int k) { scenes_[k] = training_scene(options_, params_, k); });
  }
}

FitnessBreakdown Trainer::evaluate(const BitString& genome) const {
  if (stop_ && stop_()) throw TrainingStopped();
  const Network net = decode_genome(genome, options_.weights);
  if (options_.fitness == FitnessMode::imitation) return imitation_fitness(net, set_);
  return travel_time_fitness(net, scenes_, params_, {}, stop_);
}

NetworkFile trained_network_file(const TrainingOptions& o, const GaState& state) {
  TrainingRecord r;
  r.fitness = std::string(fitness_mode_name(o.fitness));
  r.preset = std::string(preset_name(o.preset));
  r.seed = o.seed;
  r.generations = o.ga.generations;
  r.population = o.ga.population;
  r.scenes = o.scenes;
  r.robots = o.robots;
  r.crossover = o.ga.crossover;
  r.mutation = o.ga.mutation;
  r.tournament = o.ga.tournament;
  r.elitism = o.ga.elitism;
  r.best_fitness = state.best_fitness;
  r.command = training_command(o);
  return make_network_file(state.best, o.weights, r);
}

std::string format_curve_csv(const GaState& state) {
  std::string csv = "generation,best_fitness,mean_fitness\n";
  for (const GaCurvePoint& c : state.curve) {
    csv +=
        std::to_string(c.generation) + "," + number_text(c.best) + "," + number_text(c.mean) + "\n";
  }
  return csv;
}

std::string format_checkpoint(const Checkpoint& c) {
  const TrainingOptions& o = c.options;
  nlohmann::json j;
  j["format"] = kCheckpointFormat;
  j["options"] = {{"fitness", fitness_mode_name(o.fitness)},
                  {"preset", preset_name(o.preset)},
                  {"scenes", o.scenes},
                  {"robots", o.robots},
                  {"seed", o.seed},
                  {"weights", weight_range_name(o.weights)},
                  {"population", o.ga.population},
                  {"generations", o.ga.generations},
                  {"crossover", o.ga.crossover},
                  {"mutation", o.ga.mutation},
                  {"tournament", o.ga.tournament},
                  {"elitism", o.ga.elitism},
                  {"out", c.out_path},
                  {"curve", c.curve_path}};
  j["ga"] = ga_state_to_json(c.state);
  return j.dump() + "\n";
}

namespace {

int int_option(const JsonReader& in, const nlohmann::json& options, const char* key,
               std::int64_t lo, std::int64_t hi) {
  const std::string field = std::string("options.") + key;
  return static_cast<int>(in.integer_in(in.required(options, key, field), field, lo, hi));
}

double probability_option(const JsonReader& in, const nlohmann::json& options, const char* key) {
  const std::string field = std::string("options.") + key;
  return in.number_in(in.required(options, key, field), field, 0, 1);
}

std::string string_option(const JsonReader& in, const nlohmann::json& options, const char* key) {
  const std::string field = std::string("options.") + key;
  return in.string(in.required(options, key, field), field);
}

}  // namespace

Checkpoint parse_checkpoint(const std::string& text, const std::string& source) {
  const JsonReader in(source);
  const nlohmann::json j = in.parse(text);
  in.object(j, "top level");
  in.only_keys(j, {"format", "options", "ga"}, "top level");
  in.format(j, kCheckpointFormat);
  const nlohmann::json& o = in.object(in.required(j, "options", "options"), "options");
  in.only_keys(o,
               {"fitness", "preset", "scenes", "robots", "seed", "weights", "population",
                "generations", "crossover", "mutation", "tournament", "elitism", "out", "curve"},
               "options");
  Checkpoint c;
  TrainingOptions& t = c.options;
  const std::string fitness = string_option(in, o, "fitness");
  const auto mode = parse_fitness_mode(fitness);
  if (!mode) in.fail("options.fitness", not_one_of_problem(fitness, "imitation, travel-time"));
  t.fitness = *mode;
  const std::string preset = string_option(in, o, "preset");
  const auto pr = parse_preset(preset);
  if (!pr) in.fail("options.preset", not_one_of_problem(preset, "safe, paper"));
  t.preset = *pr;
  t.scenes = int_option(in, o, "scenes", 1, 100000);
  t.robots = int_option(in, o, "robots", 1, 1000);
  t.seed = in.unsigned_integer(in.required(o, "seed", "options.seed"), "options.seed");
  const std::string weights = string_option(in, o, "weights");
  const auto range = parse_weight_range(weights);
  if (!range) in.fail("options.weights", not_one_of_problem(weights, "0..1, -1..1"));
  t.weights = *range;
  t.ga.population = int_option(in, o, "population", 2, 100000);
  t.ga.generations = int_option(in, o, "generations", 0, 1000000);
  t.ga.crossover = probability_option(in, o, "crossover");
  t.ga.mutation = probability_option(in, o, "mutation");
  t.ga.tournament = int_option(in, o, "tournament", 1, t.ga.population);
  t.ga.elitism = int_option(in, o, "elitism", 0, t.ga.population - 1);
  c.out_path = string_option(in, o, "out");
  c.curve_path = string_option(in, o, "curve");
  c.state = ga_state_from_json(in.required(j, "ga", "ga"), kGenomeBits, t.ga.population, source);
  if (c.state.generation > t.ga.generations) {
    in.fail("ga.generation", "is beyond options.generations");
  }
  return c;
}

}  // namespace multinav
