#include "tools/run_setup.hpp"

#include <sys/stat.h>

#include "coordination/run.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/cli_common.hpp"

namespace multinav::cli {

LoadedScene load_scene_arg(const std::string& arg) {
  struct stat st {};
  if (::stat(arg.c_str(), &st) == 0) {
    const std::string text = read_text_file(arg, kMaxSceneFileBytes);
    Scene scene = parse_scene(text, arg);
    return {std::move(scene), arg};
  }
  for (const std::string& name : builtin_scene_names()) {
    if (name == arg) return {builtin_scene(name), "built-in scene " + name};
  }
  std::string names;
  for (const std::string& name : builtin_scene_names()) names += (names.empty() ? "" : ", ") + name;
  throw UsageError(arg + ": no such file, and not a built-in scene (built-in: " + names + ")");
}

ParamOverrides parse_param_overrides(const std::vector<std::string>& args) {
  ParamOverrides out;
  for (const std::string& arg : args) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--param " + arg + ": expected NAME=VALUE, e.g. --param dt_s=4");
    }
    const std::string name = arg.substr(0, eq), text = arg.substr(eq + 1);
    nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) value = text;  // a bare word such as tangent
    out.emplace_back(name, std::move(value));
  }
  return out;
}

Preset parse_preset_arg(const std::string& name) {
  const auto preset = parse_preset(name);
  if (!preset) throw UsageError("--preset " + name + ": unknown preset (allowed: safe, paper)");
  return *preset;
}

Params resolve_run_params(const LoadedScene& loaded, Preset preset, const ParamOverrides& overrides,
                          const Planner* planner) {
  return params_in_force(loaded.scene, loaded.source, preset, planner, overrides);
}

void check_strategy_and_path_every(int strategy, double path_every_s) {
  if (strategy != 1 && strategy != 2) {
    throw UsageError("--strategy " + std::to_string(strategy) + ": allowed values are 1, 2");
  }
  if (!(path_every_s >= 0.0 && path_every_s <= RunOptions::kMaxPathEveryS)) {
    throw UsageError("--path-every: must be in " + range_text(0, RunOptions::kMaxPathEveryS) +
                     " s");
  }
}

}  // namespace multinav::cli
