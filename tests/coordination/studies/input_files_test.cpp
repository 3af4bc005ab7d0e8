// One fault, one wording: scene, network and GA checkpoint files go through the same reader
// (scenes/foundation/json_input.hpp), so the same mistake gets the same problem text in each,
// and every one is an InputError naming the file and the field.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "coordination/studies/training.hpp"
#include "planners/genome.hpp"
#include "planners/nn_file.hpp"
#include "scenes/foundation/input_error.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

using nlohmann::json;

json scene_json() {
  return json::parse(R"({"name": "s", "arena": [20, 20],
    "robots": [{"id": 1, "start": [2, 2], "goal": [18, 18]}]})");
}

json network_json() {
  return json::parse(format_network_file(
      make_network_file(BitString(kGenomeBits, 1), WeightRange::unit, TrainingRecord{})));
}

json checkpoint_json() {
  Checkpoint c;
  c.options.ga.population = 2;
  c.options.ga.generations = 1;
  c.state.population.assign(2, BitString(kGenomeBits, 0));
  c.state.fitness = {1.0, 1.0};
  c.state.best = BitString(kGenomeBits, 0);
  c.state.best_fitness = 1.0;
  c.state.curve = {{0, 1.0, 1.0}};
  return json::parse(format_checkpoint(c));
}

struct FileKind {
  const char* source;
  json (*good)();
  std::function<void(const std::string&, const std::string&)> parse;
};

const FileKind kKinds[] = {
    {"scene.json", scene_json,
     [](const std::string& t, const std::string& s) { parse_scene(t, s); }},
    {"net.json", network_json,
     [](const std::string& t, const std::string& s) { parse_network_file(t, s); }},
    {"ck.json", checkpoint_json,
     [](const std::string& t, const std::string& s) { parse_checkpoint(t, s); }},
};

/// The InputError parsing `text` as `kind` throws.
InputError error_of(const FileKind& kind, const std::string& text) {
  try {
    kind.parse(text, kind.source);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), kind.source);
    EXPECT_EQ(std::string(e.what()).rfind(std::string(kind.source) + ": ", 0), 0u) << e.what();
    return e;
  }
  ADD_FAILURE() << kind.source << ": accepted";
  return InputError("", "", "");
}

TEST(InputFiles, GoodFilesParse) {
  for (const FileKind& kind : kKinds) {
    EXPECT_NO_THROW(kind.parse(kind.good().dump(), kind.source)) << kind.source;
  }
}

TEST(InputFiles, UnknownTopLevelKeyReadsTheSame) {
  for (const FileKind& kind : kKinds) {
    json j = kind.good();
    j["colour"] = "red";
    const InputError e = error_of(kind, j.dump());
    EXPECT_EQ(e.field(), "top level") << e.what();
    EXPECT_EQ(e.problem().rfind("unknown key \"colour\" (allowed keys: ", 0), 0u) << e.what();
  }
}

TEST(InputFiles, NulByteReadsTheSame) {
  for (const FileKind& kind : kKinds) {
    const InputError e = error_of(kind, std::string("{}\0x", 4));
    EXPECT_EQ(e.field(), "");
    EXPECT_EQ(e.problem(), "invalid JSON: NUL byte at offset 2");
  }
}

TEST(InputFiles, SameFaultSameProblemInEachFile) {
  struct Fault {
    const char* what;
    std::function<void(json&)> scene, network, checkpoint;
    const char* fields[3];
    /// The problem's text, or its start when `problem_end` is set (for limits that differ).
    std::string problem;
    std::string problem_end = {};
  };
  const Fault faults[] = {
      {"a missing value",
       [](json& j) { j.erase("arena"); },
       [](json& j) { j.erase("genome"); },
       [](json& j) { j["options"].erase("seed"); },
       {"arena", "genome", "options.seed"},
       "missing"},
      {"a string for a number",
       [](json& j) { j["robots"][0]["speed"] = "fast"; },
       [](json& j) { j["constants"]["c1"] = "fast"; },
       [](json& j) { j["options"]["crossover"] = "fast"; },
       {"robot 1: speed", "constants.c1", "options.crossover"},
       "expected a number, got a string"},
      {"an integer below its range",
       [](json& j) {
         j["params"] = {{"rounds", 0}};
       },
       [](json& j) { j["training"]["robots"] = 0; },
       [](json& j) { j["options"]["robots"] = 0; },
       {"params.rounds", "training.robots", "options.robots"},
       "0 is out of range [1, ",
       "]"},
      {"an array for an object",
       [](json& j) { j["params"] = json::array(); },
       [](json& j) { j["training"] = json::array(); },
       [](json& j) { j["options"] = json::array(); },
       {"params", "training", "options"},
       "expected an object, got an array"},
  };
  for (const Fault& fault : faults) {
    SCOPED_TRACE(fault.what);
    const std::function<void(json&)>* edits[3] = {&fault.scene, &fault.network, &fault.checkpoint};
    for (int k = 0; k < 3; ++k) {
      json j = kKinds[k].good();
      (*edits[k])(j);
      const InputError e = error_of(kKinds[k], j.dump());
      EXPECT_EQ(e.field(), fault.fields[k]) << e.what();
      if (fault.problem_end.empty()) {
        EXPECT_EQ(e.problem(), fault.problem) << e.what();
      } else {
        EXPECT_TRUE(e.problem().starts_with(fault.problem) &&
                    e.problem().ends_with(fault.problem_end) &&
                    e.problem().size() > fault.problem.size() + fault.problem_end.size())
            << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace multinav
