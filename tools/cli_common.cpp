#include "tools/cli_common.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "scenes/file_io.hpp"

namespace multinav::cli {

void check_frames_dir(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw FileError(dir + ": frame folder does not exist (create it first)");
  }
  check_writable((std::filesystem::path(dir) / "frame_00000.png").string());
}

bool stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

std::string fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

}  // namespace multinav::cli
