// The project's version, written once: CMake's project(VERSION) and, when the sources were a git
// checkout at configure time, `git describe` of that commit. `multinav --version` prints it.
#pragma once

#include <string_view>

namespace multinav {

/// The release number, e.g. "0.1.0" (the CMake package's version too).
std::string_view version();

/// `git describe --tags --always` at configure time (e.g. "9c0e400"), empty outside a checkout.
std::string_view version_git_describe();

/// "0.1.0" or "0.1.0 (git 9c0e400)".
std::string_view version_text();

}  // namespace multinav
