// Small helpers shared by the subcommands: errors, terminal detection, number formatting.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "render/render.hpp"
#include "scenes/foundation/file_io.hpp"

namespace multinav::cli {

/// Bad command-line usage or input: printed as "multinav: error: ..." with exit status 2.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

/// While one lives, SIGINT and SIGTERM ask the command to stop instead of ending the process (train
/// and compare poll stop_requested() before every job, genome and interval, and exit 128 + the
/// signal); the destructor puts the default handlers back. One at a time.
class StopOnSignals {
 public:
  /// The number of the signal that asked to stop; 0 while none has.
  static int signal_number();
  static bool stop_requested() { return signal_number() != 0; }

  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
};

/// After a parse error: the first word of argv that names no subcommand or no option of the
/// (sub)command it is given to, as a message with a "did you mean" suggestion ("run: unknown
/// option --planer; did you mean \"--planner\"?"); empty when every name is known.
std::string unknown_name_message(const CLI::App& app, int argc, const char* const* argv);

/// Whether stderr is a terminal (progress bars) or a file/pipe (plain lines).
bool stderr_is_terminal();

/// For --seed options: a decimal integer in [0, 2^64 - 1], checked on the text (CLI11 alone
/// clamps -1, 2^64 and 1e23 to 2^64 - 1 without a word).
const CLI::Validator& seed_text();
/// The same for counts such as --max-steps (-1 wrapped to 2^64 - 1: no budget at all).
const CLI::Validator& count_text();

/// For options naming a file: an empty name is an error, not "no output".
const CLI::Validator& file_name();

/// For --max-memory: a byte count with an optional binary suffix K, M, G or T (e.g. 8G).
const CLI::Validator& byte_count();
/// Parses what byte_count() accepted.
std::uint64_t parse_byte_count(const std::string& text);

/// Throws UsageError naming `what` if the report needs more than render::kMaxFrames at `fps`.
void check_frame_count(double end_time_s, long frames, double fps, const std::string& what);

/// Adds --threads to `cmd`: `who` (what they are for) in [0, kMaxThreads], 0 for all cores.
void add_threads_option(CLI::App* cmd, int& threads, const std::string& who);
/// Throws UsageError when --threads is outside [0, kMaxThreads].
void check_threads(int threads);

/// "[lo, hi]" (or "(lo, hi]" when `lo_open`), as the option tables write limits.
std::string range_text(double lo, double hi, bool lo_open = false);

/// Fixed-point formatting with `digits` decimals (locale-independent).
std::string fixed(double value, int digits);

/// The temporary files (in `staged`) that a path plot's PNG / SVG / PDF are written to, so that
/// they appear together with the command's other outputs or not at all.
render::PlotOutputs stage_plots(StagedOutputs& staged, const render::PlotOutputs& plots);

}  // namespace multinav::cli
