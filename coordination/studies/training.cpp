#include "coordination/studies/training.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <mutex>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coordination/partial_coordination.hpp"
#include "coordination/run.hpp"
#include "engine/trajectory.hpp"
#include "planners/nn_planner.hpp"
#include "planners/oracle_planner.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {

namespace {

constexpr std::array<std::pair<FitnessMode, std::string_view>, 2> kFitnessNames{{
    {FitnessMode::imitation, "imitation"},
    {FitnessMode::travel_time, "travel-time"},
}};
constexpr std::array<std::pair<Preset, std::string_view>, 2> kPresetNames{{
    {Preset::safe, "safe"},
    {Preset::paper, "paper"},
}};
constexpr std::array<std::pair<WeightRange, std::string_view>, 2> kWeightNames{{
    {WeightRange::unit, "0..1"},
    {WeightRange::symmetric, "-1..1"},
}};

using options::Choice;
using options::Integer;
using options::Unsigned;

constexpr std::array<TrainingOption, 6> kTrainingOptions{{
    {{"fitness", "",
      "imitation: oracle targets, paper eq. 2; travel-time: the robots follow the network, paper "
      "eq. 1 (slow)."},
     Choice<TrainingOptions, FitnessMode>{&TrainingOptions::fitness, kFitnessNames}},
    {{"preset", "", "Parameter preset of the training scenes."},
     Choice<TrainingOptions, Preset>{&TrainingOptions::preset, kPresetNames}},
    {{"scenes", "", "Random training scenes (paper 200)."},
     Integer<TrainingOptions>{&TrainingOptions::scenes, 1, 100000}},
    {{"robots", "", "Robots per training scene (paper 8)."},
     Integer<TrainingOptions>{&TrainingOptions::robots, 1, 1000}},
    {{"seed", "", "Seed of the training scenes and of the GA."},
     Unsigned<TrainingOptions>{&TrainingOptions::seed}},
    {{"weights", "", "Range of the network's weights: the paper's 0..1, or -1..1."},
     Choice<TrainingOptions, WeightRange>{&TrainingOptions::weights, kWeightNames}},
}};

}  // namespace

std::span<const TrainingOption> training_option_table() {
  return kTrainingOptions;
}

std::string_view fitness_mode_name(FitnessMode mode) {
  return options::choice_name<FitnessMode>(kFitnessNames, mode);
}

std::optional<FitnessMode> parse_fitness_mode(std::string_view name) {
  for (const auto& [mode, text] : kFitnessNames) {
    if (text == name) return mode;
  }
  return std::nullopt;
}

std::string check_training_options(const TrainingOptions& o) {
  const std::string problem = options::check(training_option_table(), o);
  return problem.empty() ? check_ga_params(o.ga) : problem;
}

std::string training_command(const TrainingOptions& o) {
  // The options that always appear, then those that differ from their defaults, in the order
  // earlier versions wrote them (the command is part of the network file).
  const nlohmann::json given = options::to_json(training_option_table(), o);
  const nlohmann::json given_ga = options::to_json(ga_option_table(), o.ga);
  const nlohmann::json defaults = options::to_json(training_option_table(), TrainingOptions{});
  const nlohmann::json defaults_ga = options::to_json(ga_option_table(), GaParams{});
  std::string cmd = "multinav train";
  auto add = [&](const nlohmann::json& values, const char* name) {
    cmd += std::string(" --") + name + " " + options::command_text(values.at(name));
  };
  add(given, "fitness");
  add(given, "preset");
  add(given, "seed");
  add(given, "scenes");
  add(given_ga, "population");
  add(given_ga, "generations");
  for (const char* name : {"crossover", "mutation", "tournament", "elitism"}) {
    if (given_ga.at(name) != defaults_ga.at(name)) add(given_ga, name);
  }
  if (given.at("robots") != defaults.at("robots")) add(given, "robots");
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
  const int steps = p.check_steps(p.dt_s);
  for (int k = 1; k <= steps && !d.may_hit; ++k) {
    const double t = p.dt_s * k / steps;
    const Vec2 o = d.other_p + d.other_v * t;
    d.may_hit = (o - d.self.p).norm() - reach_bound(d.self.v, t, p) < contact + 1e-9;
  }
  const double wall = Arena{arena_w, arena_h}.wall_distance_m(d.self.p);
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
    oo.arena = scene.arena();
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
  const Trajectory path = make_segment(d.self, heading, cmd.accel, p.dt_s, p);
  const double r = p.radius_m;
  const double contact = 2.0 * r;
  const Arena arena{d.arena_w, d.arena_h};
  // NOTE: the start is measured with coordination's gap (Arena::kPlanGapM) but the samples below
  // without one, unlike both leaves_arena (gap at both ends) and the oracle (none at either); kept
  // as it is here, as the training hashes depend on it.
  const double leave_at = arena.outside_m(d.self.p, r, Arena::kPlanGapM) + 1e-9;
  const double v_self = path.max_speed();
  const double v_rel = v_self + d.other_v.norm();
  const int steps = p.check_steps(p.dt_s);
  const double step_s = p.dt_s / steps;
  // The sample times of coordination's leaves_arena (dT k / steps), so both agree on what a
  // violation is. Samples are skipped only where a check provably passes: the distance to the
  // critical robot shrinks by at most v_rel per second, the signed distance past a wall grows by
  // at most v_self per second (a 0.999 factor keeps the skip strictly conservative).
  for (int k = 1; k <= steps && (check_hit || check_leave);) {
    const double t = p.dt_s * k / steps;
    const Vec2 q = path.state_at(t).p;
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
      const double past = arena.past_walls_m(q, r, 0.0);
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
    csv += std::to_string(c.generation) + "," + options::number_text(c.best) + "," +
           options::number_text(c.mean) + "\n";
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

[[noreturn]] void bad(const std::string& source, const std::string& field,
                      const std::string& problem) {
  throw std::invalid_argument(source + ": " + field + ": " + problem);
}

/// Rejects keys `j` (an object) has beyond `known`, as the network reader does.
void only_keys(const nlohmann::json& j, std::initializer_list<const char*> known,
               const std::string& source, const std::string& prefix) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) bad(source, prefix + it.key(), "unknown key");
  }
}

const nlohmann::json& need(const nlohmann::json& j, const char* key, const std::string& source,
                           const std::string& prefix) {
  auto it = j.find(key);
  if (it == j.end()) bad(source, prefix + key, "missing");
  return *it;
}

long long int_in(const nlohmann::json& v, long long lo, long long hi, const std::string& source,
                 const std::string& name) {
  if (!v.is_number_integer()) bad(source, name, "expected an integer");
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
    bad(source, name, "out of range");
  }
  const long long x = v.get<long long>();
  if (x < lo || x > hi) {
    bad(source, name, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return x;
}

std::string text_of(const nlohmann::json& v, const std::string& source, const std::string& name) {
  if (!v.is_string()) bad(source, name, "expected a string");
  return v.get<std::string>();
}

double prob(const nlohmann::json& v, const std::string& source, const std::string& name) {
  if (!v.is_number()) bad(source, name, "expected a number");
  const double x = v.get<double>();
  if (!(x >= 0.0 && x <= 1.0)) bad(source, name, "must be in [0, 1]");
  return x;
}

}  // namespace

Checkpoint parse_checkpoint(const std::string& text, const std::string& source) {
  nlohmann::json j;
  // A NUL byte would end nlohmann's parse early and silently accept what follows it.
  if (text.find('\0') != std::string::npos) {
    throw std::invalid_argument(source + ": not valid JSON: NUL byte at offset " +
                                std::to_string(text.find('\0')));
  }
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) bad(source, "(top level)", "expected a JSON object");
  only_keys(j, {"format", "options", "ga"}, source, "");
  const std::string format = text_of(need(j, "format", source, ""), source, "format");
  if (format != kCheckpointFormat) {
    bad(source, "format", "\"" + format + "\" is not \"" + std::string(kCheckpointFormat) + "\"");
  }
  const nlohmann::json& o = need(j, "options", source, "");
  if (!o.is_object()) bad(source, "options", "expected an object");
  const std::string p = "options.";
  only_keys(o,
            {"fitness", "preset", "scenes", "robots", "seed", "weights", "population",
             "generations", "crossover", "mutation", "tournament", "elitism", "out", "curve"},
            source, p);
  Checkpoint c;
  TrainingOptions& t = c.options;
  const std::string fitness = text_of(need(o, "fitness", source, p), source, p + "fitness");
  const auto mode = parse_fitness_mode(fitness);
  if (!mode) bad(source, p + "fitness", "\"" + fitness + "\" is not imitation or travel-time");
  t.fitness = *mode;
  const std::string preset = text_of(need(o, "preset", source, p), source, p + "preset");
  const auto pr = parse_preset(preset);
  if (!pr) bad(source, p + "preset", "\"" + preset + "\" is not safe or paper");
  t.preset = *pr;
  t.scenes =
      static_cast<int>(int_in(need(o, "scenes", source, p), 1, 100000, source, p + "scenes"));
  t.robots = static_cast<int>(int_in(need(o, "robots", source, p), 1, 1000, source, p + "robots"));
  const nlohmann::json& seed = need(o, "seed", source, p);
  if (!seed.is_number_unsigned()) bad(source, p + "seed", "expected an unsigned integer");
  t.seed = seed.get<std::uint64_t>();
  const std::string weights = text_of(need(o, "weights", source, p), source, p + "weights");
  if (weights == weight_range_name(WeightRange::unit)) {
    t.weights = WeightRange::unit;
  } else if (weights == weight_range_name(WeightRange::symmetric)) {
    t.weights = WeightRange::symmetric;
  } else {
    bad(source, p + "weights", "\"" + weights + "\" is not 0..1 or -1..1");
  }
  t.ga.population = static_cast<int>(
      int_in(need(o, "population", source, p), 2, 100000, source, p + "population"));
  t.ga.generations = static_cast<int>(
      int_in(need(o, "generations", source, p), 0, 1000000, source, p + "generations"));
  t.ga.crossover = prob(need(o, "crossover", source, p), source, p + "crossover");
  t.ga.mutation = prob(need(o, "mutation", source, p), source, p + "mutation");
  t.ga.tournament = static_cast<int>(
      int_in(need(o, "tournament", source, p), 1, t.ga.population, source, p + "tournament"));
  t.ga.elitism = static_cast<int>(
      int_in(need(o, "elitism", source, p), 0, t.ga.population - 1, source, p + "elitism"));
  c.out_path = text_of(need(o, "out", source, p), source, p + "out");
  c.curve_path = text_of(need(o, "curve", source, p), source, p + "curve");
  c.state = ga_state_from_json(need(j, "ga", source, ""), kGenomeBits, t.ga.population, source);
  if (c.state.generation > t.ga.generations) {
    bad(source, "ga.generation", "is beyond options.generations");
  }
  return c;
}

}  // namespace multinav
