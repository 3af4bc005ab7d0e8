#include "planners/training_options.hpp"

#include <nlohmann/json.hpp>

namespace multinav {

namespace {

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
     Choice<TrainingOptions, WeightRange>{&TrainingOptions::weights, kWeightRangeNames}},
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

}  // namespace multinav
