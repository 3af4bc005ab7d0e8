// Training of Approach 1: scene seeds, penalties, fitness, determinism and checkpoint/resume.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <variant>

#include <nlohmann/json.hpp>

#include "../../fleet_defaults.hpp"
#include "coordination/studies/training.hpp"
#include "planners/genome.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/foundation/rng.hpp"
#include "tests/generated_docs.hpp"

namespace multinav {
namespace {

TEST(TrainingScenes, SeedsNeverCollideWithTheTestScenes) {
  for (std::uint64_t seed : {0ull, 1ull, 2ull, 5ull, 42ull, ~0ull}) {
    for (int k = 0; k < 2000; ++k) {
      const std::uint64_t s = training_scene_seed(seed, k);
      EXPECT_FALSE(s >= 1 && s <= 5) << seed << " " << k;
      EXPECT_NE(s, training_scene_seed(seed, k + 1));
    }
  }
  TrainingOptions o;
  const Params p = preset_params(o.preset);
  for (int t = 1; t <= 5; ++t) {
    const Scene test = builtin_scene("paper-" + std::to_string(t));
    for (int k = 0; k < 20; ++k) {
      const Scene train = training_scene(o, p, k);
      ASSERT_EQ(train.robots.size(), 8u);
      EXPECT_NE(train.robots[0].start, test.robots[0].start);
    }
  }
  EXPECT_EQ(training_scene(o, p, 3).robots[2].goal, training_scene(o, p, 3).robots[2].goal);
}

ImitationSet one_decision_set(const ImitationDecision& d) {
  ImitationSet set;
  set.params = preset_params(Preset::safe);
  set.decisions = {d};
  set.scene_begin = {0, 1};
  return set;
}

ImitationDecision open_field_decision() {
  ImitationDecision d;
  d.closeness = 0.4;
  d.frontness = 0.7;
  d.turn_sign = -1.0;
  d.target_deviation = deg_to_rad(-20.0);
  d.target_accel = 0.02;
  d.self.p = Vec2(10, 10);
  d.self.v = 0.2;
  d.goal_line = 0.0;
  d.other_p = Vec2(15, 13);
  d.arena_w = d.arena_h = 19.95;
  return d;
}

Network neurons(int n) {
  Network net;
  net.c = {1.0, 1.0, 1.0};
  for (int j = 0; j < n; ++j) net.hidden[j] = {true, 0.5, 0.5, 0.3, 0.2};
  return net;
}

TEST(ImitationFitness, FewerThanThreeNeuronsCost2000) {
  const ImitationSet set = one_decision_set(open_field_decision());
  Network two = neurons(2);
  Network three = two;
  three.hidden[5] = {true, 0.5, 0.5, 0.0, 0.0};  // same outputs, one more neuron
  const FitnessBreakdown a = imitation_fitness(two, set), b = imitation_fitness(three, set);
  EXPECT_TRUE(a.few_neurons);
  EXPECT_FALSE(b.few_neurons);
  EXPECT_EQ(a.hits + a.violations + b.hits + b.violations, 0);
  EXPECT_EQ(a.base, b.base);
  EXPECT_DOUBLE_EQ(a.fitness, b.fitness + 2000.0);
  EXPECT_DOUBLE_EQ(b.fitness, b.base);
}

TEST(ImitationFitness, ErrorIsPaperEquation2) {
  const ImitationSet set = one_decision_set(open_field_decision());
  const Network net = neurons(4);
  const ImitationDecision& d = set.decisions[0];
  const PlanCommand c =
      decode_outputs(net.forward(d.closeness, d.frontness), d.turn_sign, set.params);
  const double expected =
      std::abs(c.deviation_rad - d.target_deviation) / deg_to_rad(90.0) +
      std::abs(c.accel - d.target_accel) / (set.params.a_max - set.params.a_min);
  EXPECT_NEAR(imitation_fitness(net, set).base, expected, 1e-12);
  EXPECT_EQ(imitation_fitness(net, set).decisions, 1);
}

TEST(ImitationFitness, HitsAndViolationsArePenalised) {
  const Params p = preset_params(Preset::safe);
  ImitationDecision d = open_field_decision();
  d.other_p = Vec2(11.3, 10.0);  // just ahead, coming at us
  d.other_v = Vec2(-0.3, 0.0);
  d.may_hit = true;
  EXPECT_TRUE(decision_penalty(d, PlanCommand{0.0, p.a_max}, p).hit);
  EXPECT_FALSE(decision_penalty(d, PlanCommand{0.0, p.a_max}, p).violation);
  d.may_hit = false;  // the prefilter said impossible: not checked
  EXPECT_FALSE(decision_penalty(d, PlanCommand{0.0, p.a_max}, p).hit);

  ImitationDecision w = open_field_decision();
  w.self.p = Vec2(10, 0.6);  // beside the bottom wall, heading along it
  w.self.v = 0.3;
  w.may_leave = true;
  EXPECT_TRUE(decision_penalty(w, PlanCommand{deg_to_rad(-60.0), p.a_max}, p).violation);
  EXPECT_FALSE(decision_penalty(w, PlanCommand{deg_to_rad(30.0), p.a_max}, p).violation);

  d.may_hit = true;
  const ImitationSet set = one_decision_set(d);
  Network net = neurons(3);  // outputs small deviations: drives into the oncoming robot
  const FitnessBreakdown b = imitation_fitness(net, set);
  EXPECT_EQ(b.hits, 1);
  EXPECT_DOUBLE_EQ(b.fitness, b.base + 200.0);

  // Paper preset: a turn beyond omega_max dT is a violation (2000).
  ImitationSet paper = one_decision_set(open_field_decision());
  paper.params = preset_params(Preset::paper);
  paper.params.omega_max_deg_s = 1.0;  // 16 deg per interval
  paper.decisions[0].self.heading = deg_to_rad(90.0);
  const FitnessBreakdown v = imitation_fitness(neurons(3), paper);
  EXPECT_EQ(v.violations, 1);
  EXPECT_DOUBLE_EQ(v.fitness, v.base + 2000.0);
}

TrainingOptions tiny() {
  TrainingOptions o;
  o.scenes = 3;
  o.seed = 9;
  o.ga.population = 12;
  o.ga.generations = 4;
  return o;
}

TEST(Training, ImitationSetIsDeterministicForAnyThreadCount) {
  const ImitationSet a = build_imitation_set(tiny(), 1), b = build_imitation_set(tiny(), 2);
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  ASSERT_GT(a.decisions.size(), 0u);
  EXPECT_EQ(a.scene_begin, b.scene_begin);
  for (std::size_t i = 0; i < a.decisions.size(); ++i) {
    EXPECT_EQ(a.decisions[i].target_deviation, b.decisions[i].target_deviation);
    EXPECT_EQ(a.decisions[i].self.p, b.decisions[i].self.p);
  }
}

TEST(Training, ResumedTrainingWritesTheSameNetwork) {
  const TrainingOptions o = tiny();
  std::string straight;
  {
    Trainer t(o, 2);
    GaState s = t.initial();
    while (!t.done(s)) t.step(s);
    straight = format_network_file(trained_network_file(o, s));
  }
  std::string checkpoint;
  {
    Trainer t(o, 1);
    GaState s = t.initial();
    t.step(s);
    t.step(s);
    checkpoint = format_checkpoint(Checkpoint{o, s, "net.json", ""});
  }
  const Checkpoint c = parse_checkpoint(checkpoint, "ckpt.json");
  EXPECT_EQ(c.state.generation, 2);
  EXPECT_EQ(c.out_path, "net.json");
  Trainer t(c.options, 2);
  GaState s = c.state;
  while (!t.done(s)) t.step(s);
  EXPECT_EQ(format_network_file(trained_network_file(c.options, s)), straight);
  EXPECT_EQ(format_curve_csv(s).substr(0, 37), "generation,best_fitness,mean_fitness\n");
  EXPECT_EQ(s.curve.size(), 5u);
}

TEST(Training, ShortRunImprovesOnTheInitialPopulation) {
  TrainingOptions o = tiny();
  o.scenes = 4;
  o.ga.population = 30;
  o.ga.generations = 12;
  Trainer t(o, 2);
  GaState s = t.initial();
  while (!t.done(s)) t.step(s);
  EXPECT_LT(s.curve.back().best, s.curve.front().best);
  // (Not the mean: one mutant that drops below 3 hidden neurons adds 2000 / population to it.)
  EXPECT_EQ(t.evaluate(s.best).fitness, s.best_fitness);
  const NetworkFile f = trained_network_file(o, s);
  EXPECT_EQ(f.training.options.ga.generations, 12);
  EXPECT_EQ(f.training.command, training_command(o));
  EXPECT_NE(f.training.command.find("--seed 9"), std::string::npos);
}

TEST(Training, BadCheckpointsAreRejectedNamingTheField) {
  const TrainingOptions o = tiny();
  Trainer t(o, 2);
  const GaState s = t.initial();
  const nlohmann::json good = nlohmann::json::parse(format_checkpoint(Checkpoint{o, s, "", ""}));
  auto expect_bad = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& f) {
    nlohmann::json j = good;
    edit(j);
    try {
      parse_checkpoint(j.dump(), "ck.json");
      ADD_FAILURE() << "accepted a bad " << f;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("ck.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  };
  using J = nlohmann::json;
  expect_bad([](J& j) { j["format"] = "other"; }, "format");
  expect_bad([](J& j) { j["options"]["population"] = 1; }, "options.population");
  expect_bad([](J& j) { j["options"]["fitness"] = "speed"; }, "options.fitness");
  expect_bad([](J& j) { j["options"].erase("seed"); }, "options.seed");
  expect_bad([](J& j) { j["ga"]["population"][3] = "0101"; }, "ga.population[3]");
  expect_bad([](J& j) { j["ga"]["fitness"][0] = "x"; }, "ga.fitness[0]");
  expect_bad([](J& j) { j["ga"]["generation"] = 99; }, "ga.");
  expect_bad([](J& j) { j["ga"]["rng_state"] = 5; }, "ga.rng_state");
  EXPECT_THROW(parse_checkpoint("not json", "ck.json"), std::invalid_argument);
  EXPECT_NO_THROW(parse_checkpoint(good.dump(), "ck.json"));
}

TEST(Training, OptionsAreChecked) {
  TrainingOptions o;
  EXPECT_TRUE(check_training_options(o).empty());
  o.scenes = 0;
  EXPECT_FALSE(check_training_options(o).empty());
  o = TrainingOptions{};
  o.ga.mutation = -0.1;
  EXPECT_FALSE(check_training_options(o).empty());
  EXPECT_THROW(Trainer(o, 1), std::invalid_argument);
  EXPECT_EQ(parse_fitness_mode("travel-time"), FitnessMode::travel_time);
  EXPECT_FALSE(parse_fitness_mode("fast").has_value());
}

// Every limit of the option tables is the one the checks apply: each numeric option is accepted
// at its bounds and rejected just beyond them (relations to the population are checked apart).
TEST(TrainingOptionTables, LimitsAreTheCheckedLimits) {
  int checked = 0;
  auto probe = [&](auto rows, auto make) {
    for (const auto& row : rows) {
      const auto* integer = std::get_if<1>(&row.field);
      const auto* real = std::get_if<0>(&row.field);
      if (integer == nullptr && real == nullptr) continue;
      const double lo = integer ? integer->lo : real->lo;
      const double hi = integer ? integer->hi : real->hi;
      const double step = integer ? 1.0 : 1e-9;
      const bool related = integer && !integer->hi_name.empty();
      for (const auto& [value, ok] : {std::pair{lo, true}, std::pair{lo - step, false},
                                      std::pair{hi, true}, std::pair{hi + step, false}}) {
        auto target = make();
        const nlohmann::json v =
            integer ? nlohmann::json(static_cast<long long>(value)) : nlohmann::json(value);
        EXPECT_EQ(options::apply(row, target, v).empty(), ok) << row.info.name << " " << value;
        if (ok && !related) {
          EXPECT_EQ(options::check(rows, target), "") << row.info.name << " " << value;
        }
      }
      ++checked;
    }
  };
  probe(training_option_table(), [] { return TrainingOptions{}; });
  probe(ga_option_table(), [] { return GaParams{}; });
  EXPECT_EQ(checked, 2 + 6);  // scenes, robots; every GA option
  GaParams ga;
  ga.population = 4;
  ga.tournament = 5;
  EXPECT_NE(check_ga_params(ga).find("population"), std::string::npos);
  ga.tournament = 2;
  ga.elitism = 4;
  EXPECT_NE(check_ga_params(ga).find("population"), std::string::npos);
  ga.elitism = 3;
  EXPECT_EQ(check_ga_params(ga), "");
}

TEST(TrainingOptionTables, CommandListsTheOptionsThatDiffer) {
  TrainingOptions o;
  EXPECT_EQ(training_command(o),
            "multinav train --fitness imitation --preset safe --seed 1 --scenes 200 --population "
            "120 --generations 170");
  o.ga.mutation = 0.01;
  o.robots = 4;
  o.weights = WeightRange::symmetric;
  o.seed = 18446744073709551615ull;
  EXPECT_EQ(training_command(o),
            "multinav train --fitness imitation --preset safe --seed 18446744073709551615 "
            "--scenes 200 --population 120 --generations 170 --mutation 0.01 --robots 4 "
            "--signed-weights");
}

/// The options table of docs/training.md, as generated from the two option tables.
std::string markdown_training_options() {
  std::string table = "| option | allowed | default | meaning |\n|---|---|---|---|\n";
  auto add = [&](auto rows, const nlohmann::json& defaults) {
    for (const auto& row : rows) {
      std::string allowed = options::allowed_text(row);
      for (std::size_t i = allowed.find('|'); i != std::string::npos;
           i = allowed.find('|', i + 2)) {
        allowed.replace(i, 1, "\\|");
      }
      table += "| `--" + std::string(row.info.name) + "` | " + allowed + " | " +
               options::command_text(defaults.at(std::string(row.info.name))) + " | " +
               std::string(row.info.doc) + " |\n";
    }
  };
  add(training_option_table(), options::to_json(training_option_table(), TrainingOptions{}));
  add(ga_option_table(), options::to_json(ga_option_table(), GaParams{}));
  return table;
}

// Set MULTINAV_UPDATE_GENERATED_FILES=1 to rewrite the table after changing an option table.
TEST(TrainingOptionTables, TrainingDocumentListsThem) {
  test::expect_generated_section("docs/training.md", "training-options",
                                 markdown_training_options());
}

TEST(Training, TravelTimeFitnessRunsTheScenes) {
  TrainingOptions o = tiny();
  o.fitness = FitnessMode::travel_time;
  o.scenes = 2;
  const Params p = preset_params(o.preset);
  std::vector<Scene> scenes = {training_scene(o, p, 0), training_scene(o, p, 1)};
  Network net = neurons(3);
  const FitnessBreakdown b = travel_time_fitness(net, scenes, p);
  EXPECT_GT(b.base, 0.0);
  EXPECT_DOUBLE_EQ(b.fitness, b.base + 200.0 * b.hits + 2000.0 * b.violations);
  EXPECT_EQ(travel_time_fitness(net, scenes, p).fitness, b.fitness);
}

}  // namespace
}  // namespace multinav
