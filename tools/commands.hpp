// The `multinav` subcommands. Each registers itself on the CLI11 app and, when it runs, stores its
// exit status in `exit_code` (0 success, 1 completed but not collision-free / not all arrived,
// 2 bad input or usage). Bad input is reported by throwing an InputError (UsageError, FileError).
#pragma once

#include <CLI/CLI.hpp>

namespace multinav::cli {

void register_run(CLI::App& app, int& exit_code);
void register_scene(CLI::App& app, int& exit_code);
void register_render(CLI::App& app, int& exit_code);
void register_train(CLI::App& app, int& exit_code);
void register_compare(CLI::App& app, int& exit_code);
void register_view(CLI::App& app, int& exit_code);
void register_export(CLI::App& app, int& exit_code);

}  // namespace multinav::cli
