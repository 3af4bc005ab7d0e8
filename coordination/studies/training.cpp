#include "coordination/studies/training.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coordination/partial_coordination.hpp"
#include "coordination/run.hpp"
#include "engine/trajectory.hpp"
#include "planners/nn_planner.hpp"
#include "planners/oracle_planner.hpp"
#include "scenes/foundation/json_input.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {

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

// Farthest the robot can travel in time t from speed v0 (at its a_max, capped at its v_max): an
// upper bound for every action the network may choose.
double reach_bound(double v0, double t, const RobotModel& m) {
  return t * std::min(std::max(v0, 0.0) + m.a_max * t, std::max(m.v_max, v0));
}

ImitationDecision record_decision(const PlanRequest& req, const PlanCommand& cmd, double arena_w,
                                  double arena_h) {
  const Params& p = req.params;
  const RobotView& self = req.robots[req.self];
  const RobotView& other = req.robots[req.critical];
  ImitationDecision d;
  const NnInputs in = encode_inputs(req.distance_m, req.angle_rad, self.model, p);
  d.closeness = in.closeness;
  d.frontness = in.frontness;
  d.turn_sign = in.turn_sign;
  d.target_deviation = cmd.deviation_rad;
  d.target_accel = cmd.accel;
  d.self = self.state;
  d.self_model = self.model;
  d.other_radius_m = other.model.radius_m;
  d.goal_line = self.goal_heading();
  d.other_p = other.state.p;
  d.other_v = other.velocity();
  d.arena_w = arena_w;
  d.arena_h = arena_h;
  const double contact = self.model.radius_m + other.model.radius_m;
  d.may_hit = false;
  const int steps = p.check_steps(p.dt_s);
  for (int k = 1; k <= steps && !d.may_hit; ++k) {
    const double t = p.dt_s * k / steps;
    const Vec2 o = d.other_p + d.other_v * t;
    d.may_hit = (o - d.self.p).norm() - reach_bound(d.self.v, t, self.model) < contact + 1e-9;
  }
  const double wall = Arena{arena_w, arena_h}.wall_distance_m(d.self.p);
  // Within reach of a wall, or already touching one (then any outward motion counts).
  d.may_leave = wall - reach_bound(d.self.v, p.dt_s, self.model) < self.model.radius_m + 1e-6;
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

namespace {

// Training scene k run once with the oracle; its decisions in the order of the observer's calls.
std::vector<ImitationDecision> scene_decisions(const TrainingOptions& options, const Params& params,
                                               int k, const TrainingStop& stop) {
  const Scene scene = training_scene(options, params, k);
  OracleOptions oo;
  oo.arena = scene.arena();
  const OraclePlanner oracle(oo);
  std::vector<ImitationDecision> out;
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
  if (run_scene(scene, params, oracle, ro).stopped) throw TrainingStopped();
  return out;
}

// A scene's decisions as bytes, for the ranks of a group (their doubles bit for bit).
// Every member the fitness reads, the deciding robot's model and the other's radius included: a
// rank that left them out would score with the defaults instead of the recorded fleet.
constexpr std::size_t kDecisionDoubles = 22;
constexpr std::size_t kDecisionBytes = kDecisionDoubles * sizeof(double) + 2;

std::string encode_decisions(const std::vector<ImitationDecision>& decisions) {
  std::string out;
  out.reserve(decisions.size() * kDecisionBytes);
  for (const ImitationDecision& d : decisions) {
    const std::array<double, kDecisionDoubles> x = {
        d.closeness,        d.frontness,           d.turn_sign,
        d.target_deviation, d.target_accel,        d.self.p.x(),
        d.self.p.y(),       d.self.heading,        d.self.v,
        d.goal_line,        d.other_p.x(),         d.other_p.y(),
        d.other_v.x(),      d.other_v.y(),         d.arena_w,
        d.arena_h,          d.self_model.radius_m, d.self_model.v_max,
        d.self_model.a_min, d.self_model.a_max,    d.self_model.b_max,
        d.other_radius_m};
    out.append(reinterpret_cast<const char*>(x.data()), sizeof x);
    out += static_cast<char>(d.may_hit);
    out += static_cast<char>(d.may_leave);
  }
  return out;
}

std::vector<ImitationDecision> decode_decisions(const std::string& bytes) {
  if (bytes.size() % kDecisionBytes != 0) {
    throw std::logic_error("training: a rank sent a truncated set of decisions");
  }
  std::vector<ImitationDecision> out(bytes.size() / kDecisionBytes);
  for (std::size_t k = 0; k < out.size(); ++k) {
    std::array<double, kDecisionDoubles> x;
    const char* at = bytes.data() + k * kDecisionBytes;
    std::memcpy(x.data(), at, sizeof x);
    ImitationDecision& d = out[k];
    d.closeness = x[0];
    d.frontness = x[1];
    d.turn_sign = x[2];
    d.target_deviation = x[3];
    d.target_accel = x[4];
    d.self.p = Vec2(x[5], x[6]);
    d.self.heading = x[7];
    d.self.v = x[8];
    d.goal_line = x[9];
    d.other_p = Vec2(x[10], x[11]);
    d.other_v = Vec2(x[12], x[13]);
    d.arena_w = x[14];
    d.arena_h = x[15];
    d.self_model = RobotModel{x[16], x[17], x[18], x[19], x[20]};
    d.other_radius_m = x[21];
    d.may_hit = at[sizeof x] != 0;
    d.may_leave = at[sizeof x + 1] != 0;
  }
  return out;
}

// A group's stop poll from a training's: 1 stands for "a signal" (the command knows which).
SharedStop shared_stop(const TrainingStop& stop) {
  return [stop] { return stop && stop() ? 1 : 0; };
}

bool shared(const RankGroup* group) {
  return group != nullptr && group->size() > 1;
}

}  // namespace

ImitationSet build_imitation_set(const TrainingOptions& options, int threads,
                                 const TrainingStop& stop, RankGroup* group) {
  ImitationSet set;
  set.params = preset_params(options.preset);
  std::vector<std::vector<ImitationDecision>> per_scene(options.scenes);
  if (shared(group)) {
    const SharedRun run = group->share(
        options.scenes, threads,
        [&](int k) -> std::optional<std::string> {
          try {
            return encode_decisions(scene_decisions(options, set.params, k, stop));
          } catch (const TrainingStopped&) {
            return std::nullopt;
          }
        },
        true, shared_stop(stop));
    if (run.stopped()) throw TrainingStopped();
    for (int k = 0; k < options.scenes; ++k) per_scene[k] = decode_decisions(run.payloads[k]);
  } else {
    parallel_for(options.scenes, threads,
                 [&](int k) { per_scene[k] = scene_decisions(options, set.params, k, stop); });
  }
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
  const Trajectory path = make_segment(d.self, heading, cmd.accel, p.dt_s, d.self_model, p);
  const double r = d.self_model.radius_m;
  const double contact = r + d.other_radius_m;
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
  // The acceleration error in units of each deciding robot's own [a_min, a_max].
  auto acc_scale_of = [](const RobotModel& m) {
    const double range = m.a_max - m.a_min;
    return range > 0.0 ? 1.0 / range : 0.0;
  };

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
      const PlanCommand cmd =
          decode_outputs(net.forward(d.closeness, d.frontness), d.turn_sign, d.self_model, p);
      err += std::abs(d.target_deviation - cmd.deviation_rad) * dev_scale +
             std::abs(d.target_accel - cmd.accel) * acc_scale_of(d.self_model);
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

Trainer::Trainer(const TrainingOptions& options, int threads, TrainingStop stop, RankGroup* group)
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
    set_ = build_imitation_set(options_, nthreads, stop_, group);
  } else {
    scenes_.resize(options_.scenes);
    parallel_for(options_.scenes, nthreads,
                 [&](int k) { scenes_[k] = training_scene(options_, params_, k); });
  }
  if (shared(group)) {
    // Each generation's new genomes are shared among the ranks; the fitness values travel bit
    // for bit, so every rank's GA takes the same steps.
    ga_.set_batch_fitness([this, group, nthreads](const std::vector<BitString>& genomes) {
      const SharedRun run = group->share(
          static_cast<int>(genomes.size()), nthreads,
          [&](int i) -> std::optional<std::string> {
            try {
              const double fitness = evaluate(genomes[i]).fitness;
              return std::string(reinterpret_cast<const char*>(&fitness), sizeof fitness);
            } catch (const TrainingStopped&) {
              return std::nullopt;
            }
          },
          true, shared_stop(stop_));
      if (run.stopped()) throw TrainingStopped();
      std::vector<double> values(genomes.size());
      for (std::size_t i = 0; i < values.size(); ++i) {
        std::memcpy(&values[i], run.payloads[i].data(), sizeof(double));
      }
      return values;
    });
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
  r.options = o;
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
  // Keys are sorted (nlohmann::json), so the bytes do not depend on the tables' order.
  j["options"] = options::to_json(training_option_table(), o);
  j["options"].update(options::to_json(ga_option_table(), o.ga));
  j["options"]["out"] = c.out_path;
  j["options"]["curve"] = c.curve_path;
  j["ga"] = ga_state_to_json(c.state);
  return j.dump() + "\n";
}

namespace {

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
  // The options are read through the rows of the two tables, so a checkpoint has the command
  // line's names and limits.
  std::vector<std::string_view> known{"out", "curve"};
  for (const auto& row : training_option_table()) known.push_back(row.info.name);
  for (const auto& row : ga_option_table()) known.push_back(row.info.name);
  in.only_keys(o, known, "options");
  Checkpoint c;
  auto read_rows = [&](auto rows, auto& target) {
    for (const auto& row : rows) {
      const std::string field = "options." + std::string(row.info.name);
      const std::string problem = options::apply(row, target, in.required(o, row.info.name, field));
      if (!problem.empty()) in.fail(field, problem);
    }
  };
  read_rows(training_option_table(), c.options);
  read_rows(ga_option_table(), c.options.ga);
  const std::string relation = check_ga_params(c.options.ga);
  if (!relation.empty()) in.fail("options", relation);
  const TrainingOptions& t = c.options;
  c.out_path = string_option(in, o, "out");
  c.curve_path = string_option(in, o, "curve");
  c.state = ga_state_from_json(in.required(j, "ga", "ga"), kGenomeBits, t.ga.population, source);
  if (c.state.generation > t.ga.generations) {
    in.fail("ga.generation", "is beyond options.generations");
  }
  return c;
}

}  // namespace multinav
