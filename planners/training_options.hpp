// What determines a training's result (SPEC 5), as declared options: the fitness mode, the
// training scenes, the weight range and the GA's settings. Here, below the studies that run
// trainings, because a network file records the options it was trained with (planners/nn_file).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "planners/ga.hpp"
#include "planners/nn_network.hpp"
#include "scenes/foundation/options.hpp"
#include "scenes/params.hpp"

namespace multinav {

enum class FitnessMode { imitation, travel_time };
/// Every mode with its name (in files and on the command line).
inline constexpr std::array<std::pair<FitnessMode, std::string_view>, 2> kFitnessNames{{
    {FitnessMode::imitation, "imitation"},
    {FitnessMode::travel_time, "travel-time"},
}};
/// "imitation" / "travel-time".
std::string_view fitness_mode_name(FitnessMode mode);
std::optional<FitnessMode> parse_fitness_mode(std::string_view name);

/// Everything that determines a training's result (and nothing that does not, such as threads).
/// Units, limits and meaning of each option: training_option_table() and ga_option_table(), the
/// one place they are written; the defaults are the paper's.
struct TrainingOptions {
  FitnessMode fitness = FitnessMode::imitation;
  Preset preset = Preset::safe;
  int scenes = 200;
  int robots = 8;
  std::uint64_t seed = 1;
  WeightRange weights = WeightRange::unit;
  /// GA settings; ga.seed is ignored (the GA's stream is derived from `seed`).
  GaParams ga;
};

using TrainingOption = options::Option<TrainingOptions, FitnessMode, Preset, WeightRange>;
/// fitness, preset, scenes, robots, seed, weights (the GA's own: ga_option_table()).
std::span<const TrainingOption> training_option_table();

/// Empty when valid, else the first problem.
std::string check_training_options(const TrainingOptions& options);

/// The `multinav train` options that reproduce a training (without --out and other outputs).
std::string training_command(const TrainingOptions& options);

}  // namespace multinav
