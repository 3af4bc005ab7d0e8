// Small helpers shared by the subcommands: errors, terminal detection, number formatting.
#pragma once

#include <stdexcept>
#include <string>

namespace multinav::cli {

/// Bad command-line usage or input: printed as "multinav: error: ..." with exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Whether stderr is a terminal (progress bars) or a file/pipe (plain lines).
bool stderr_is_terminal();

/// Throws FileError unless `dir` is an existing, writable folder for frame files.
void check_frames_dir(const std::string& dir);

/// Fixed-point formatting with `digits` decimals (locale-independent).
std::string fixed(double value, int digits);

}  // namespace multinav::cli
