// What `run` and the other scene-consuming commands share: finding a scene (file or built-in name)
// and resolving the parameters in force (preset < scene params < command line).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "coordination/studies/experiment.hpp"
#include "planners/planner.hpp"
#include "scenes/scene.hpp"
#include "tools/cli_common.hpp"

namespace multinav::cli {

struct LoadedScene {
  Scene scene;
  /// The file name, or "built-in scene NAME", for messages.
  std::string source;
  /// The file it was read from (an input no output may replace), empty for a built-in or
  /// generated scene.
  std::string path;
};

/// A path to a scene file, or the name of a built-in scene when no such file exists.
LoadedScene load_scene_arg(const std::string& arg);

/// Parses "--param name=value" overrides (value: JSON, or a bare word taken as a string; a
/// number that is not a finite double, such as 1e999 or nan, is refused as such).
ParamOverrides parse_param_overrides(const std::vector<std::string>& args);

/// False when `text` reads as a number but not as a finite double (1e999, nan, inf).
bool finite_number_text(const std::string& text);
/// The error for such a value, from `origin` ("--param", or "params" in Python).
UsageError non_finite_param(const std::string& origin, const std::string& name,
                            const std::string& text);

/// params_in_force (coordination/studies/experiment.hpp) for a scene the command line named.
Params resolve_run_params(const LoadedScene& loaded, Preset preset, const ParamOverrides& overrides,
                          const Planner* planner = nullptr);

Preset parse_preset_arg(const std::string& name);

/// Throws UsageError unless the strategy, when given, is 1 or 2 and the path spacing is in
/// [0, RunOptions::kMaxPathEveryS] (run and the Python module take both).
void check_strategy_and_path_every(std::optional<int> strategy, double path_every_s);

/// The strategy a run uses: `asked` (checked by check_strategy_and_path_every), else the
/// planner's own default (strategy_in_force, planners/planner.hpp).
Strategy run_strategy(std::optional<int> asked, const Planner& planner);

}  // namespace multinav::cli
