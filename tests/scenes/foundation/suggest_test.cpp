// Tests of the "did you mean" suggestions shared by the parameter table and the command line.
#include "scenes/foundation/suggest.hpp"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

namespace multinav {
namespace {

TEST(Suggest, ClosestNameIsATypoOrAPrefix) {
  const std::vector<std::string_view> names{"run", "render", "render-training", "scene"};
  EXPECT_EQ(closest_name("rn", names), "run");
  EXPECT_EQ(closest_name("rendr", names), "render");
  EXPECT_EQ(closest_name("render-train", names), "render-training");
  EXPECT_EQ(closest_name("xyzzyq", names), "");
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
}

TEST(Suggest, DidYouMeanQuotesTheNameOrSaysNothing) {
  const std::vector<std::string_view> names{"--planner", "--plot", "--preset"};
  EXPECT_EQ(did_you_mean("--planer", names), "; did you mean \"--planner\"?");
  EXPECT_EQ(did_you_mean("--zzzzzzzzzz", names), "");
}

}  // namespace
}  // namespace multinav
