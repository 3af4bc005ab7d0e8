// Replays every fuzzing finding (tests/fuzz/regressions/<target>/) and the seed corpora through
// the fuzz targets' bodies: a finding fixed once stays fixed, with every compiler and sanitizer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_bodies.hpp"

namespace multinav::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& folder) {
  std::vector<fs::path> files;
  if (!fs::is_directory(folder)) return files;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

template <typename Body>
int replay(const std::vector<fs::path>& files, Body body) {
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const std::string data = bytes_of(f);
    body(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  }
  return static_cast<int>(files.size());
}

const fs::path kSource = MULTINAV_SOURCE_DIR;

TEST(FuzzRegressions, SceneInputs) {
  const int seeds = replay(files_in(kSource / "scenes/library"), scene_one);
  EXPECT_GE(seeds, 1);
  replay(files_in(kSource / "tests/fuzz/regressions/scene"), scene_one);
}

TEST(FuzzRegressions, NetworkInputs) {
  const int seeds = replay(files_in(kSource / "planners/networks"), network_one);
  EXPECT_GE(seeds, 1);
  replay(files_in(kSource / "tests/fuzz/regressions/network"), network_one);
}

TEST(FuzzRegressions, ReportInputs) {
  const int seeds = replay(files_in(kSource / "tests/fuzz/seeds/report"), report_one);
  EXPECT_GE(seeds, 1);
  replay(files_in(kSource / "tests/fuzz/regressions/report"), report_one);
}

TEST(FuzzRegressions, CheckpointInputs) {
  const int seeds = replay(files_in(kSource / "tests/fuzz/seeds/checkpoint"), checkpoint_one);
  EXPECT_GE(seeds, 1);
  replay(files_in(kSource / "tests/fuzz/regressions/checkpoint"), checkpoint_one);
}

TEST(FuzzRegressions, CurveInputs) {
  const int seeds = replay(files_in(kSource / "tests/fuzz/seeds/curve"), curve_one);
  EXPECT_GE(seeds, 1);
  replay(files_in(kSource / "tests/fuzz/regressions/curve"), curve_one);
}

}  // namespace
}  // namespace multinav::fuzz
