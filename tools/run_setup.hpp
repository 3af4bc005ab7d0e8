// What `run` and the other scene-consuming commands share: finding a scene (file or built-in name)
// and resolving the parameters in force (preset < scene params < command line).
#pragma once

#include <string>
#include <vector>

#include "planners/planner.hpp"
#include "scenes/scene.hpp"

namespace multinav::cli {

struct LoadedScene {
  Scene scene;
  /// The file name, or "built-in scene NAME", for messages.
  std::string source;
};

/// A path to a scene file, or the name of a built-in scene when no such file exists.
LoadedScene load_scene_arg(const std::string& arg);

/// Parses "--param name=value" overrides (value: JSON, or a bare word taken as a string).
std::vector<std::pair<std::string, nlohmann::json>> parse_param_overrides(
    const std::vector<std::string>& args);

/// Preset, then the planner's declared defaults (when given), then the scene's params, then the
/// command line's; validates the scene against them.
Params resolve_run_params(const LoadedScene& loaded, Preset preset,
                          const std::vector<std::pair<std::string, nlohmann::json>>& overrides,
                          const Planner* planner = nullptr);

Preset parse_preset_arg(const std::string& name);

}  // namespace multinav::cli
