#include "tools/cli_common.hpp"

#include <unistd.h>

#include <cstdio>

namespace multinav::cli {

bool stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

std::string fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

}  // namespace multinav::cli
