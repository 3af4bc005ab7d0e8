// multinav train: tune Approach 1's network with the GA (docs/training.md). Progress on stderr, a
// checkpoint after every generation, resumable after Ctrl-C or kill with the same final network.
//
// Exit status: 0 done; 2 bad options or input (nothing written); 130 / 143 stopped by SIGINT /
// SIGTERM, within a genome's evaluation or one interval of a training run; the checkpoint of the
// last complete generation, if any, is the one to resume from.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "coordination/studies/rank_group.hpp"
#include "coordination/studies/training.hpp"
#include "planners/genome.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/admission.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"

namespace multinav::cli {
namespace {

struct TrainArgs {
  /// The options that shape the result, one per row of training_option_table() and
  /// ga_option_table(), as given on the command line (CLI::Option::count() says whether given).
  std::map<std::string, std::string, std::less<>> text;
  std::vector<std::pair<std::string, CLI::Option*>> result_options;
  bool signed_weights = false;
  int threads = 0;
  std::string out;
  std::string curve;
  std::string checkpoint;
  std::string resume;
  bool quiet = false;
};

std::string format_duration(double s) {
  if (!(s >= 0.0)) return "?";
  const long long total = static_cast<long long>(s + 0.5);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", total / 3600, total / 60 % 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", total / 60, total % 60);
  }
  return buf;
}

/// Sets `target`'s option `name` from its command-line text, through the option's row.
template <typename Row, typename Target>
void apply_option_text(std::span<const Row> rows, Target& target, const std::string& name,
                       const std::string& text) {
  const Row* row = options::find(rows, name);
  if (row == nullptr) return;
  const std::string problem = options::apply(*row, target, options::from_text(*row, text));
  if (!problem.empty()) throw UsageError("--" + name + ": " + problem);
}

TrainingOptions options_from_args(const TrainArgs& a) {
  TrainingOptions o;
  bool weights_given = false;
  for (const auto& [flag, opt] : a.result_options) {
    if (opt->count() == 0 || flag == "--signed-weights") continue;
    const std::string name = flag.substr(2);
    const std::string& text = a.text.at(name);
    apply_option_text(training_option_table(), o, name, text);
    apply_option_text(ga_option_table(), o.ga, name, text);
    weights_given = weights_given || name == "weights";
  }
  if (a.signed_weights) {
    if (weights_given && o.weights != WeightRange::symmetric) {
      throw UsageError("--signed-weights contradicts --weights " + a.text.at("weights"));
    }
    o.weights = WeightRange::symmetric;
  }
  const std::string problem = check_training_options(o);
  if (!problem.empty()) throw UsageError(problem);
  return o;
}

/// Whether option `name` has the same value in both (rows of either table).
bool same_option(const TrainingOptions& a, const TrainingOptions& b, const std::string& name) {
  if (const auto* row = options::find(training_option_table(), name)) {
    return options::value_of(*row, a) == options::value_of(*row, b);
  }
  if (const auto* row = options::find(ga_option_table(), name)) {
    return options::value_of(*row, a.ga) == options::value_of(*row, b.ga);
  }
  return true;
}

void progress(const GaState& state, const TrainingOptions& o, double elapsed_s, int done_here,
              bool terminal, bool quiet) {
  if (quiet) return;
  const GaCurvePoint& c = state.curve.back();
  const int hidden = decode_genome(state.best, o.weights).hidden_count();
  const int left = o.ga.generations - state.generation;
  const double eta = done_here > 0 ? elapsed_s / done_here * left : -1.0;
  const std::string nums = "best " + fixed(c.best, 4) + "  mean " + fixed(c.mean, 4) + "  hidden " +
                           std::to_string(hidden);
  if (terminal) {
    constexpr int kWidth = 24;
    const int filled = o.ga.generations > 0 ? kWidth * state.generation / o.ga.generations : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r\033[K[%s] gen %d/%d  %s  left %s", bar.c_str(), state.generation,
                 o.ga.generations, nums.c_str(), format_duration(eta).c_str());
    if (left == 0) std::fputc('\n', stderr);
  } else {
    std::fprintf(stderr, "generation %d/%d  %s  elapsed %s  left %s\n", state.generation,
                 o.ga.generations, nums.c_str(), format_duration(elapsed_s).c_str(),
                 format_duration(eta).c_str());
  }
  std::fflush(stderr);
}

/// Where a training starts: its options and, when resuming, the checkpoint's state.
struct TrainingStart {
  TrainingOptions options;
  std::optional<GaState> resumed;
};

/// The options of the command line, or those of --resume's checkpoint (whose outputs stand in for
/// those not given); a result-shaping option that differs from the checkpoint is a mistake.
TrainingStart training_start(TrainArgs& args) {
  if (args.resume.empty()) return {options_from_args(args), std::nullopt};
  const Checkpoint cp =
      parse_checkpoint(read_text_file(args.resume, kMaxCheckpointBytes), args.resume);
  TrainingStart start{options_from_args(args), cp.state};
  for (const auto& [flag, opt] : args.result_options) {
    if (opt->count() == 0) continue;
    const std::string name = flag == "--signed-weights" ? "weights" : flag.substr(2);
    if (!same_option(start.options, cp.options, name)) {
      throw UsageError(flag + " differs from the checkpoint " + args.resume +
                       " (resume takes the training options from the checkpoint)");
    }
  }
  if (args.out.empty()) args.out = cp.out_path;
  if (args.curve.empty()) args.curve = cp.curve_path;
  if (args.checkpoint.empty()) args.checkpoint = args.resume;
  start.options = cp.options;
  return start;
}

/// Checks every output before the (long) training starts, so that a typo fails now, not in an
/// hour: the checkpoint may be the resumed file (it is rewritten), the network and curve may not.
/// Then sweeps what a SIGKILL may have left of them (temporary files).
void prepare_outputs(TrainArgs& args) {
  if (args.out.empty()) args.out = "net.json";
  std::vector<NamedPath> outputs{{"--out", args.out}};
  if (!args.curve.empty()) outputs.push_back({"--curve", args.curve});
  if (!args.checkpoint.empty()) outputs.push_back({"--checkpoint", args.checkpoint});
  if (!args.resume.empty()) {
    const auto not_checkpoint = outputs.begin() + (args.curve.empty() ? 1 : 2);
    check_outputs({outputs.begin(), not_checkpoint}, {{"--resume", args.resume}});
  }
  admit_files({outputs, {}, ""});  // checks each, then sweeps their temporary files
}

int train_command(TrainArgs& args) {
  check_threads(args.threads);
  TrainingStart start = training_start(args);
  const TrainingOptions& options = start.options;
  const bool resuming = start.resumed.has_value();
  prepare_outputs(args);
  // The ranks of an MPI job share the fitness evaluations; rank 0 alone writes and reports. Made
  // once the input is checked: bad input ends every rank the same way before any MPI call. (Every
  // rank swept the outputs' temporary files above: none is written before all ranks have joined
  // the first generation's hand-out.)
  const std::unique_ptr<RankGroup> group = make_rank_group();
  if (!group->leader()) args.quiet = true;

  const bool terminal = stderr_is_terminal();
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const StopOnSignals signals;

  if (!args.quiet) {
    std::fprintf(stderr, "%s: %s fitness, preset %s, %d scenes, population %d, %d generations\n",
                 resuming ? "resuming" : "training",
                 std::string(fitness_mode_name(options.fitness)).c_str(),
                 std::string(preset_name(options.preset)).c_str(), options.scenes,
                 options.ga.population, options.ga.generations);
  }
  // Stopped by a signal at `generation` (-1: before the first one was complete).
  auto report_stop = [&](int generation) {
    // Every rank reaches here together (the stop was agreed), but the signal may have reached
    // only some of them: the group agrees on its number too.
    const int sig = group->agree(StopOnSignals::signal_number());
    if (!group->leader()) return 128 + sig;
    if (terminal && !args.quiet) std::fputc('\n', stderr);
    const std::string at = generation < 0 ? "before the first generation"
                                          : "at generation " + std::to_string(generation);
    if (args.checkpoint.empty() || (generation < 0 && !resuming)) {
      std::fprintf(stderr,
                   "multinav: stopped by signal %d %s; no checkpoint was written, so this "
                   "training cannot be resumed\n",
                   sig, at.c_str());
    } else {
      std::fprintf(stderr,
                   "multinav: stopped by signal %d %s; resume with: multinav train --resume %s\n",
                   sig, at.c_str(), args.checkpoint.c_str());
    }
    return 128 + sig;
  };
  const auto stop_requested = [] { return StopOnSignals::stop_requested(); };
  std::optional<Trainer> trainer_storage;
  try {
    trainer_storage.emplace(options, args.threads, stop_requested, group.get());
  } catch (const TrainingStopped&) {
    return report_stop(-1);
  }
  Trainer& trainer = *trainer_storage;
  if (!args.quiet && options.fitness == FitnessMode::imitation) {
    std::fprintf(stderr, "oracle decisions recorded: %zu (%.1f s)\n", trainer.decision_count(),
                 seconds_since(t0));
  }

  auto save = [&](const GaState& state) {
    group->leader_does([&] {
      if (!args.checkpoint.empty()) {
        write_file_atomic(args.checkpoint,
                          format_checkpoint(Checkpoint{options, state, args.out, args.curve}));
      }
      if (!args.curve.empty()) write_file_atomic(args.curve, format_curve_csv(state));
    });
  };

  const auto loop_start = std::chrono::steady_clock::now();
  int done_here = 0;
  GaState state;
  if (resuming) {
    state = std::move(*start.resumed);
  } else {
    try {
      state = trainer.initial();
    } catch (const TrainingStopped&) {
      return report_stop(-1);
    }
    save(state);
    progress(state, options, seconds_since(loop_start), ++done_here, terminal, args.quiet);
  }
  int complete = state.generation;  // the generation of the last checkpoint
  bool stopped = false;
  try {
    while (!trainer.done(state)) {
      // Agreed by the group: a rank that stopped here alone would leave the others waiting in
      // the next generation's hand-out.
      stopped = group->agree(StopOnSignals::stop_requested() ? 1 : 0) != 0;
      if (stopped) break;
      // Stopped inside a step, `state` is half-stepped and is not saved: the last checkpoint is
      // that of the previous generation.
      trainer.step(state);
      save(state);
      complete = state.generation;
      progress(state, options, seconds_since(loop_start), ++done_here, terminal, args.quiet);
    }
  } catch (const TrainingStopped&) {
    return report_stop(complete);
  }
  if (stopped) return report_stop(state.generation);
  save(state);
  group->leader_does([&] {
    write_file_atomic(args.out, format_network_file(trained_network_file(options, state)));
  });
  if (!args.quiet) {
    std::fprintf(stderr,
                 "wrote %s: best fitness %s, %d hidden neurons, %lld evaluations, %s wall\n",
                 args.out.c_str(), fixed(state.best_fitness, 6).c_str(),
                 decode_genome(state.best, options.weights).hidden_count(), trainer.evaluations(),
                 format_duration(seconds_since(t0)).c_str());
  }
  return 0;
}

}  // namespace

void register_train(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Tune the nn planner's network with the GA (see docs/training.md)");
  // One flag per row of the two option tables, its help from the row: meaning, limits, default.
  auto add_rows = [&](auto rows, const nlohmann::json& defaults) {
    for (const auto& row : rows) {
      const std::string name(row.info.name);
      const std::string help = std::string(row.info.doc) + " Allowed " +
                               options::allowed_text(row) + ", default " +
                               options::command_text(defaults.at(name)) + ".";
      std::string& text = args->text[name];
      text = options::command_text(defaults.at(name));
      const char first = options::allowed_text(row).front();
      const bool numeric = first == '[' || first == '(';
      args->result_options.emplace_back(
          "--" + name, cmd->add_option("--" + name, text, help)->type_name(numeric ? "N" : "NAME"));
    }
  };
  add_rows(training_option_table(), options::to_json(training_option_table(), TrainingOptions{}));
  add_rows(ga_option_table(), options::to_json(ga_option_table(), GaParams{}));
  args->result_options.emplace_back(
      "--signed-weights",
      cmd->add_flag("--signed-weights", args->signed_weights, "Shorthand for --weights -1..1"));
  add_threads_option(cmd, args->threads, "Fitness threads");
  cmd->add_option("--out", args->out, "Network file to write (default net.json)")
      ->check(file_name());
  cmd->add_option("--curve", args->curve, "Write the CSV generation,best_fitness,mean_fitness")
      ->check(file_name());
  cmd->add_option("--checkpoint", args->checkpoint,
                  "Write the GA state here after every generation (for --resume)")
      ->check(file_name());
  cmd->add_option("--resume", args->resume,
                  "Continue an interrupted training from its checkpoint (same final network)")
      ->check(file_name());
  cmd->add_flag("--quiet", args->quiet, "No progress output");
  cmd->callback([args, &exit_code] { exit_code = train_command(*args); });
}

}  // namespace multinav::cli
