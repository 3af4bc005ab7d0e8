#include "tools/run_setup.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>

#include "coordination/run.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/cli_common.hpp"

namespace multinav::cli {

LoadedScene load_scene_arg(const std::string& arg) {
  check_no_nul(arg);
  struct stat st {};
  // Anything but "no such file" (a symlink loop, a folder that cannot be searched) is the file's
  // problem, which the reader names; only a missing file may be a built-in name.
  if (::stat(arg.c_str(), &st) == 0 || (errno != ENOENT && errno != ENOTDIR)) {
    const std::string text = read_text_file(arg, kMaxSceneFileBytes);
    Scene scene = parse_scene(text, arg);
    return {std::move(scene), arg, arg};
  }
  for (const std::string& name : builtin_scene_names()) {
    if (name == arg) return {builtin_scene(name), "built-in scene " + name, ""};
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
    if (value.is_discarded()) {
      if (!finite_number_text(text)) throw non_finite_param("--param", name, text);
      value = text;  // a bare word such as tangent
    }
    out.emplace_back(name, std::move(value));
  }
  return out;
}

bool finite_number_text(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ptr != end || text.empty()) return true;  // not a number at all
  return ec == std::errc() && std::isfinite(value);
}

UsageError non_finite_param(const std::string& origin, const std::string& name,
                            const std::string& text) {
  return UsageError(origin + " " + name + "=" + text +
                    ": not a finite number (parameters are finite numbers within their limits; "
                    "`multinav scene check` lists them)");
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

void check_strategy_and_path_every(std::optional<int> strategy, double path_every_s) {
  if (strategy && *strategy != 1 && *strategy != 2) {
    throw UsageError("--strategy " + std::to_string(*strategy) + ": allowed values are 1, 2");
  }
  if (!(path_every_s >= 0.0 && path_every_s <= RunOptions::kMaxPathEveryS)) {
    throw UsageError("--path-every: must be in " + range_text(0, RunOptions::kMaxPathEveryS) +
                     " s");
  }
}

Strategy run_strategy(std::optional<int> asked, const Planner& planner) {
  std::optional<Strategy> strategy;
  if (asked) strategy = *asked == 1 ? Strategy::one : Strategy::two;
  return strategy_in_force(strategy, planner);
}

}  // namespace multinav::cli
