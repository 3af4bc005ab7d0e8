// multinav scene: make, show and check scene files.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string_view>

#include "scenes/foundation/file_io.hpp"
#include "scenes/foundation/json_input.hpp"
#include "scenes/scene.hpp"
#include "tools/admission.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/run_setup.hpp"

namespace multinav::cli {
namespace {

void emit(const Scene& scene, const std::string& out_path) {
  const std::string text = scene_to_json(scene).dump(1) + "\n";
  if (out_path.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    write_file_atomic(out_path, text);
  }
}

/// The generators name a bad definition by its field, spelled as the option without its dashes
/// ("spacing"); on the command line the message names the option ("--spacing").
template <class Make>
Scene generate(Make make) {
  try {
    return make();
  } catch (const InputError& e) {
    for (const std::string_view option : kGeneratorFields) {
      if (e.field() == option) throw UsageError("--" + e.field() + ": " + e.problem());
    }
    throw;
  }
}

/// --robots within [fewest, kMaxRobots], before anything is generated.
void check_robots(int robots, int fewest) {
  if (robots < fewest || static_cast<std::size_t>(robots) > kMaxRobots) {
    throw UsageError("--robots " + std::to_string(robots) + ": must be in [" +
                     std::to_string(fewest) + ", " + std::to_string(kMaxRobots) + "]");
  }
}

using CrowdGenerator = Scene (*)(const CrowdSceneDef&, const Params&);

/// `multinav scene NAME --robots N [--spacing S] [--out FILE]` for one crowd scene.
void add_crowd_command(CLI::App* scene, const char* name, const char* help, const char* neighbours,
                       CrowdGenerator make, int& exit_code) {
  struct CrowdArgs {
    int robots = 8;
    std::optional<double> spacing;
    std::string out;
  };
  auto args = std::make_shared<CrowdArgs>();
  CLI::App* command = scene->add_subcommand(name, help);
  command->add_option("--robots", args->robots, "Number of robots (default 8)");
  command->add_option("--spacing", args->spacing,
                      std::string("Distance between ") + neighbours + " [m] (default " +
                          number_text(kCrowdSpacingPerDMin) + " d_min_m)");
  command->add_option("--out", args->out, "Write to this file instead of stdout")
      ->check(file_name());
  command->callback([args, make, &exit_code] {
    check_robots(args->robots, 2);
    CrowdSceneDef def;
    def.robots = args->robots;
    def.spacing_m = args->spacing;
    if (!args->out.empty()) admit_files({{{"--out", args->out}}, {}, ""});
    emit(generate([&] { return make(def, preset_params(Preset::safe)); }), args->out);
    exit_code = 0;
  });
}

}  // namespace

void register_scene(CLI::App& app, int& exit_code) {
  CLI::App* scene = app.add_subcommand("scene", "Make, show and check scenes");
  scene->require_subcommand(1);

  struct RandomArgs {
    int robots = 8;
    std::uint64_t seed = 1;
    std::vector<double> arena;
    std::optional<double> density;
    std::optional<double> spacing;
    std::vector<double> radius_range, speed_range, accel_range;
    std::string out;
  };
  auto ra = std::make_shared<RandomArgs>();
  CLI::App* random = scene->add_subcommand("random", "Random scene of the paper's setting");
  random->add_option("--robots", ra->robots, "Number of robots (default 8)");
  random->add_option("--seed", ra->seed, "Random seed (default 1)")->check(seed_text());
  CLI::Option* arena =
      random
          ->add_option("--arena", ra->arena, "Arena width and height [m] (default: paper density)")
          ->expected(2);
  random
      ->add_option("--density", ra->density,
                   "Robots per m^2: a square arena of side sqrt(N / RHO) (instead of --arena)")
      ->excludes(arena);
  random->add_option("--spacing", ra->spacing,
                     "Smallest distance between starts and between goals [m] (default: starts "
                     "d_min_m, goals max(parked_clearance_m, 2 radius_m) apart)");
  random
      ->add_option("--radius-range", ra->radius_range,
                   "Each robot's radius_m uniform in [A, B] [m]")
      ->expected(2);
  random->add_option("--speed-range", ra->speed_range, "Each robot's v_max uniform in [A, B] [m/s]")
      ->expected(2);
  random
      ->add_option(
          "--accel-range", ra->accel_range,
          "Each robot's a_max uniform in [A, B] [m/s^2] (a_min: the default, at most a_max)")
      ->expected(2);
  random->add_option("--out", ra->out, "Write to this file instead of stdout")->check(file_name());
  random->callback([ra, &exit_code] {
    check_robots(ra->robots, 1);
    RandomSceneDef def;
    def.robots = ra->robots;
    def.seed = ra->seed;
    def.density_per_m2 = ra->density;
    def.spacing_m = ra->spacing;
    const auto range = [](const std::vector<double>& v) {
      return v.empty() ? std::optional<ValueRange>() : ValueRange{v[0], v[1]};
    };
    def.radius_range_m = range(ra->radius_range);
    def.speed_range = range(ra->speed_range);
    def.accel_range = range(ra->accel_range);
    if (ra->arena.empty()) {
      def.arena_w = def.arena_h = 0.0;  // the paper's density: 19.95 m square for 8 robots
    } else {
      if (!(ra->arena[0] > 0.0 && ra->arena[1] > 0.0 && ra->arena[0] <= kMaxArenaSideM &&
            ra->arena[1] <= kMaxArenaSideM)) {
        throw UsageError("--arena: width and height must be in " + arena_side_allowed() + " m");
      }
      def.arena_w = ra->arena[0];
      def.arena_h = ra->arena[1];
    }
    if (!ra->out.empty()) admit_files({{{"--out", ra->out}}, {}, ""});
    emit(generate([&] { return random_scene(def, preset_params(Preset::safe)); }), ra->out);
    exit_code = 0;
  });

  add_crowd_command(scene, "circle", "Robots on a circle, each going to the antipode",
                    "neighbours on the circle", circle_scene, exit_code);
  add_crowd_command(scene, "swap", "Two rows facing each other exchange sides",
                    "neighbours in a row", swap_scene, exit_code);
  add_crowd_command(scene, "flows", "Two perpendicular streams cross the arena centre",
                    "neighbours in a stream", flows_scene, exit_code);
  add_crowd_command(scene, "antipodal",
                    "Robots on the boundary of a square, each going to the opposite point",
                    "neighbours on the square", antipodal_scene, exit_code);

  auto show_name = std::make_shared<std::string>();
  auto show_out = std::make_shared<std::string>();
  CLI::App* show = scene->add_subcommand("show", "Print a built-in scene");
  show->add_option("name", *show_name, "Built-in scene name")->required();
  show->add_option("--out", *show_out, "Write to this file instead of stdout")->check(file_name());
  show->callback([show_name, show_out, &exit_code] {
    if (!show_out->empty()) admit_files({{{"--out", *show_out}}, {}, ""});
    emit(builtin_scene(*show_name), *show_out);
    exit_code = 0;
  });

  auto check_file = std::make_shared<std::string>();
  auto check_preset = std::make_shared<std::string>("safe");
  CLI::App* check = scene->add_subcommand("check", "Validate a scene file");
  check->add_option("file", *check_file, "Scene file")->required();
  check->add_option("--preset", *check_preset, "Preset to validate against (default safe)");
  check->callback([check_file, check_preset, &exit_code] {
    const Preset preset = parse_preset_arg(*check_preset);
    const Scene scene = load_scene(*check_file, preset);
    std::printf("%s: ok (%zu robots, arena %g x %g m)\n", check_file->c_str(), scene.robots.size(),
                scene.arena_w, scene.arena_h);
    exit_code = 0;
  });
}

}  // namespace multinav::cli
