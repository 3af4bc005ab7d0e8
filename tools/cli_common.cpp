#include "tools/cli_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "render/render.hpp"
#include "scenes/foundation/file_io.hpp"
#include "scenes/foundation/options.hpp"
#include "scenes/foundation/parallel.hpp"
#include "scenes/foundation/suggest.hpp"

namespace multinav::cli {

namespace {

// The one piece of global mutable state: the number of the signal that asked a long command
// (train, compare) to stop (0: none). Set by the handler, polled by the worker threads before
// each job, genome and interval of a run; a lock-free atomic is safe in both roles (a volatile
// sig_atomic_t is not meant for other threads).
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  g_stop_signal.store(sig);
}

std::optional<std::uint64_t> bytes_of(const std::string& text) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr == text.data()) return std::nullopt;
  int shift = 0;
  if (ptr != end) {
    if (ptr + 1 != end) return std::nullopt;
    switch (*ptr) {
      case 'K':
        shift = 10;
        break;
      case 'M':
        shift = 20;
        break;
      case 'G':
        shift = 30;
        break;
      case 'T':
        shift = 40;
        break;
      default:
        return std::nullopt;
    }
  }
  if (value > (UINT64_MAX >> shift)) return std::nullopt;
  return value << shift;
}

std::string joined(const std::vector<std::string_view>& names) {
  std::string text;
  for (const std::string_view name : names) text += (text.empty() ? "" : ", ") + std::string(name);
  return text;
}

}  // namespace

StopOnSignals::StopOnSignals() {
  g_stop_signal.store(0);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

StopOnSignals::~StopOnSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

int StopOnSignals::signal_number() {
  return g_stop_signal.load();
}

std::string unknown_name_message(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* command = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;  // positionals only from here on
    const std::string where = command == &app ? "" : command->get_name() + ": ";
    if (arg.starts_with("--")) {
      const std::string name(arg.substr(0, arg.find('=')));
      if (command->get_option_no_throw(name) != nullptr) continue;
      std::vector<std::string> spelled;  // "--" + each long name
      for (const CLI::Option* option : command->get_options()) {
        for (const std::string& long_name : option->get_lnames())
          spelled.push_back("--" + long_name);
      }
      const std::vector<std::string_view> options(spelled.begin(), spelled.end());
      return where + "unknown option " + name + did_you_mean(name, options);
    }
    if (arg.starts_with("-")) continue;  // a short option, or a negative number given to one
    const std::vector<const CLI::App*> subcommands = command->get_subcommands({});
    const bool takes_positionals =
        !command
             ->get_options([](const CLI::Option* option) {
               return option->get_lnames().empty() && option->get_snames().empty();
             })
             .empty();
    // Otherwise a positional argument or an option's value.
    if (subcommands.empty() || takes_positionals) continue;
    const auto found = std::find_if(subcommands.begin(), subcommands.end(),
                                    [&](const CLI::App* sub) { return sub->check_name(argv[i]); });
    if (found != subcommands.end()) {
      command = *found;
      continue;
    }
    std::vector<std::string_view> names;
    for (const CLI::App* sub : subcommands) names.push_back(sub->get_name());
    return where + "unknown command \"" + std::string(arg) + "\"" + did_you_mean(arg, names) +
           " (commands: " + joined(names) + ")";
  }
  return {};
}

void add_threads_option(CLI::App* cmd, int& threads, const std::string& who) {
  cmd->add_option("--threads", threads,
                  who + ", in [0, " + std::to_string(kMaxThreads) +
                      "] (0, the default: all cores; results do not depend on it)");
}

std::string range_text(double lo, double hi, bool lo_open) {
  return std::string(lo_open ? "(" : "[") + options::limit_text(lo) + ", " +
         options::limit_text(hi) + "]";
}

void check_threads(int threads) {
  if (threads < 0 || threads > kMaxThreads) {
    throw UsageError("--threads: must be in [0, " + std::to_string(kMaxThreads) + "]");
  }
}

namespace {

/// A decimal integer in [0, 2^64 - 1], checked on the text.
CLI::Validator unsigned_validator(const std::string& noun) {
  return CLI::Validator(
      [noun](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ptr != end || ec != std::errc()) {
          return noun + " " + text + " is not an integer in [0, 18446744073709551615]";
        }
        return {};
      },
      "UINT64");
}

}  // namespace

const CLI::Validator& seed_text() {
  static const CLI::Validator v = unsigned_validator("seed");
  return v;
}

const CLI::Validator& count_text() {
  static const CLI::Validator v = unsigned_validator("count");
  return v;
}

const CLI::Validator& file_name() {
  static const CLI::Validator v(
      [](std::string& text) -> std::string {
        return text.empty() ? "empty file name" : std::string();
      },
      "FILE");
  return v;
}

const CLI::Validator& byte_count() {
  static const CLI::Validator v(
      [](std::string& text) -> std::string {
        const auto bytes = bytes_of(text);
        if (!bytes || *bytes == 0) {
          return text + " is not a positive byte count (a number with an optional K, M, G or T)";
        }
        return {};
      },
      "BYTES");
  return v;
}

std::uint64_t parse_byte_count(const std::string& text) {
  const auto bytes = bytes_of(text);
  if (!bytes) throw UsageError(text + ": not a byte count");
  return *bytes;
}

void check_frame_count(double end_time_s, long frames, double fps, const std::string& what) {
  if (frames > render::kMaxFrames) {
    throw UsageError(what + ": " + fixed(end_time_s, 1) + " s at " + fixed(fps, 2) +
                     " fps is more than " + std::to_string(render::kMaxFrames) +
                     " frames; lower --fps");
  }
}

bool stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

std::string fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

render::PlotOutputs stage_plots(StagedOutputs& staged, const render::PlotOutputs& plots) {
  render::PlotOutputs out;
  if (!plots.png.empty()) out.png = staged.stage(plots.png);
  if (!plots.svg.empty()) out.svg = staged.stage(plots.svg);
  if (!plots.pdf.empty()) out.pdf = staged.stage(plots.pdf);
  return out;
}

}  // namespace multinav::cli
