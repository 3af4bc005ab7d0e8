// The shared input reader: message layout, parts of InputError, and the checks' edge cases.
#include "scenes/foundation/json_input.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

namespace multinav {
namespace {

using nlohmann::json;

/// The InputError `f` throws (ADD_FAILURE if none).
InputError error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "nothing thrown";
  return InputError("", "", "");
}

TEST(InputError, MessageIsFileFieldProblem) {
  const InputError e("a.json", "options.seed", "missing");
  EXPECT_STREQ(e.what(), "a.json: options.seed: missing");
  EXPECT_EQ(e.source(), "a.json");
  EXPECT_EQ(e.field(), "options.seed");
  EXPECT_EQ(e.problem(), "missing");
  EXPECT_STREQ(InputError("a.json", "", "invalid JSON").what(), "a.json: invalid JSON");
  // Caught as std::invalid_argument by callers that know no input error types.
  EXPECT_THROW(throw InputError("a", "b", "c"), std::invalid_argument);
}

TEST(JsonReader, RequiredAndOnlyKeys) {
  const JsonReader in("f.json");
  const json j = {{"a", 1}, {"b", 2}};
  EXPECT_EQ(in.required(j, "a", "a").get<int>(), 1);
  EXPECT_EQ(JsonReader::optional(j, "c"), nullptr);
  EXPECT_STREQ(error_of([&] { in.required(j, "c", "x.c"); }).what(), "f.json: x.c: missing");
  EXPECT_NO_THROW(in.only_keys(j, {"a", "b", "c"}, "x"));
  EXPECT_STREQ(error_of([&] { in.only_keys(j, {"a"}, "x"); }).what(),
               "f.json: x: unknown key \"b\" (allowed keys: a)");
}

TEST(JsonReader, TypesAreNamedInTheProblem) {
  const JsonReader in("f.json");
  EXPECT_EQ(error_of([&] { in.number("1", "n"); }).problem(), "expected a number, got a string");
  EXPECT_EQ(error_of([&] { in.string(1.5, "s"); }).problem(),
            "expected a string, got a non-integer number");
  EXPECT_EQ(error_of([&] { in.boolean(nullptr, "b"); }).problem(),
            "expected true or false, got null");
  EXPECT_EQ(error_of([&] { in.object(json::array(), "o"); }).problem(),
            "expected an object, got an array");
  EXPECT_EQ(error_of([&] { in.integer_in(2.0, "i", 0, 5); }).problem(),
            "expected an integer, got a non-integer number");
}

TEST(JsonReader, RangesNameTheLimits) {
  const JsonReader in("f.json");
  EXPECT_EQ(in.integer_in(5, "i", 0, 5), 5);
  EXPECT_EQ(in.integer_in(-3, "i", -3, 5), -3);
  EXPECT_EQ(error_of([&] { in.integer_in(6, "i", 0, 5); }).problem(), "6 is out of range [0, 5]");
  EXPECT_EQ(error_of([&] { in.integer_in(-1, "i", 0, 5); }).problem(), "-1 is out of range [0, 5]");
  // Above INT64_MAX: must not wrap to a negative value that passes a negative lower limit.
  const json huge = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(error_of([&] { in.integer_in(huge, "i", -10, 10); }).problem(),
            "18446744073709551615 is out of range [-10, 10]");
  EXPECT_EQ(error_of([&] { in.integer_in(7, "id", 0, 5, "[0, 2^31)"); }).problem(),
            "7 is out of range [0, 2^31)");
  EXPECT_DOUBLE_EQ(in.number_in(0.5, "p", 0, 1), 0.5);
  EXPECT_EQ(error_of([&] { in.number_in(1.5, "p", 0, 1); }).problem(),
            "1.5 is out of range [0.0, 1.0]");
  EXPECT_EQ(in.unsigned_integer(huge, "seed"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(error_of([&] { in.unsigned_integer(-1, "seed"); }).problem(),
            "expected an integer in [0, 2^64 - 1], got -1");
}

TEST(JsonReader, ParseIsStrict) {
  const JsonReader in("f.json");
  EXPECT_EQ(in.parse(R"({"a": 1})").at("a").get<int>(), 1);
  EXPECT_EQ(error_of([&] { in.parse(std::string("{}\0{", 3)); }).problem(),
            "invalid JSON: NUL byte at offset 2");
  EXPECT_EQ(error_of([&] { in.parse(R"({"a": 1e999})"); }).problem().rfind("invalid JSON: ", 0),
            0u);
  EXPECT_EQ(error_of([&] { in.parse("{"); }).field(), "");
}

TEST(JsonReader, FormatNamesTheExpectedOne) {
  const JsonReader in("f.json");
  EXPECT_NO_THROW(in.format(json{{"format", "x/1"}}, "x/1"));
  EXPECT_STREQ(error_of([&] {
                 in.format(json{{"format", "x/2"}}, "x/1");
               }).what(),
               "f.json: format: \"x/2\" is not a format this version reads (expected \"x/1\")");
  EXPECT_STREQ(error_of([&] { in.format(json::object(), "x/1"); }).what(),
               "f.json: format: missing");
}

TEST(InputText, NumbersAndChoices) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(2.0), "2.0");
  EXPECT_EQ(json_type_name(json(3)), "an integer");
  EXPECT_EQ(not_one_of_problem("x", "a, b"), "\"x\" is not one of a, b");
  EXPECT_EQ(out_of_range_problem("0", "(0, 1]"), "0 is out of range (0, 1]");
}

}  // namespace
}  // namespace multinav
