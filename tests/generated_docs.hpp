// Sections of the docs generated from code (the parameter and option tables): a test keeps each
// equal to what the code generates now, and MULTINAV_UPDATE_GENERATED_FILES=1 rewrites it.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "scenes/foundation/file_io.hpp"

namespace multinav::test {

/// Expects the part of `doc` (relative to the source tree) between "<!-- NAME-begin -->" and
/// "<!-- NAME-end -->" to be `generated`; rewrites it first when asked to.
inline void expect_generated_section(const std::string& doc, const std::string& name,
                                     const std::string& generated) {
  const std::string path = std::string(MULTINAV_SOURCE_DIR) + "/" + doc;
  std::string text = read_text_file(path, 1 << 20);
  const std::string begin = "<!-- " + name + "-begin -->\n";
  const std::size_t from = text.find(begin);
  const std::size_t to = text.find("<!-- " + name + "-end -->");
  ASSERT_NE(from, std::string::npos) << doc << " has no " << begin;
  ASSERT_NE(to, std::string::npos) << doc << " has no end of " << name;
  const std::size_t body = from + begin.size();
  if (std::getenv("MULTINAV_UPDATE_GENERATED_FILES") != nullptr) {
    text.replace(body, to - body, generated);
    write_file_atomic(path, text);
  }
  EXPECT_EQ(text.substr(body, to - body), generated)
      << doc << ": regenerate with MULTINAV_UPDATE_GENERATED_FILES=1";
}

}  // namespace multinav::test
