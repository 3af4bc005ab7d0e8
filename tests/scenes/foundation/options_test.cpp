// Declared options (scenes/foundation/options.hpp) on a struct of their own: limits text, reading,
// checking and writing through the rows.
#include "scenes/foundation/options.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <utility>

namespace multinav {
namespace {

enum class Colour { red, blue };
constexpr std::array<std::pair<Colour, std::string_view>, 2> kColourNames{{
    {Colour::red, "red"},
    {Colour::blue, "blue"},
}};

struct Toy {
  double width_m = 1.0;
  int count = 3;
  int spare = 0;
  std::uint64_t seed = 7;
  bool loud = false;
  Colour colour = Colour::red;
};

using Row = options::Option<Toy, Colour>;
constexpr std::array<Row, 6> kRows{{
    {{"width_m", "m", "Width."}, options::Real<Toy>{&Toy::width_m, 0, 1e6, true}},
    {{"count", "", "Count."}, options::Integer<Toy>{&Toy::count, 1, 100}},
    {{"spare", "", "Spare, at most count."}, options::Integer<Toy>{&Toy::spare, 0, 100, "count"}},
    {{"seed", "", "Seed."}, options::Unsigned<Toy>{&Toy::seed}},
    {{"loud", "", "Loud."}, options::Flag<Toy>{&Toy::loud}},
    {{"colour", "", "Colour."}, options::Choice<Toy, Colour>{&Toy::colour, kColourNames}},
}};
const std::span<const Row> rows(kRows);

TEST(Options, LimitTextIsHowTheDocsWriteLimits) {
  EXPECT_EQ(options::limit_text(0.005), "0.005");
  EXPECT_EQ(options::limit_text(100000), "100000");
  EXPECT_EQ(options::limit_text(1e6), "1e6");
  EXPECT_EQ(options::limit_text(1e9), "1e9");
  EXPECT_EQ(options::limit_text(2.5e6), "2500000");
  EXPECT_EQ(options::allowed_text(kRows[0]), "(0, 1e6]");
  EXPECT_EQ(options::allowed_text(kRows[2]), "[0, count]");
  EXPECT_EQ(options::allowed_text(kRows[4]), "true|false");
  EXPECT_EQ(options::allowed_text(kRows[5]), "red|blue");
}

TEST(Options, ApplyChecksTypeAndLimits) {
  Toy t;
  EXPECT_EQ(options::apply(kRows[0], t, nlohmann::json(2.5)), "");
  EXPECT_EQ(t.width_m, 2.5);
  EXPECT_NE(options::apply(kRows[0], t, nlohmann::json(0.0)), "");  // open lower end
  EXPECT_EQ(t.width_m, 2.5);                                        // unchanged when rejected
  EXPECT_NE(options::apply(kRows[1], t, nlohmann::json(0)).find("[1, 100]"), std::string::npos);
  EXPECT_NE(options::apply(kRows[1], t, nlohmann::json(1.5)).find("integer"), std::string::npos);
  EXPECT_NE(options::apply(kRows[3], t, nlohmann::json(-1)).find("unsigned"), std::string::npos);
  EXPECT_EQ(options::apply(kRows[3], t, nlohmann::json(18446744073709551615ull)), "");
  EXPECT_EQ(t.seed, 18446744073709551615ull);
  EXPECT_NE(options::apply(kRows[5], t, nlohmann::json("green")).find("red, blue"),
            std::string::npos);
  EXPECT_EQ(options::apply(kRows[5], t, nlohmann::json("blue")), "");
  EXPECT_EQ(t.colour, Colour::blue);
}

TEST(Options, CheckNamesTheFirstOptionOutOfItsLimits) {
  Toy t;
  EXPECT_EQ(options::check(rows, t), "");
  t.count = 0;
  const std::string problem = options::check(rows, t);
  EXPECT_EQ(problem.rfind("count: ", 0), 0u) << problem;
}

TEST(Options, JsonAndCommandTextRoundTrip) {
  Toy t;
  t.width_m = 0.25;
  t.loud = true;
  t.colour = Colour::blue;
  const nlohmann::json j = options::to_json(rows, t);
  EXPECT_EQ(j.at("colour"), "blue");
  Toy back;
  for (const Row& row : kRows) {
    const nlohmann::json text_value =
        options::from_text(row, options::command_text(j.at(std::string(row.info.name))));
    EXPECT_EQ(options::apply(row, back, text_value), "") << row.info.name;
  }
  EXPECT_EQ(options::to_json(rows, back), j);
  EXPECT_EQ(options::from_text(kRows[1], "abc"), nlohmann::json("abc"));  // rejected by apply
}

}  // namespace
}  // namespace multinav
