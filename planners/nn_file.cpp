#include "planners/nn_file.hpp"

#include <cmath>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "scenes/foundation/file_io.hpp"
#include "scenes/foundation/json_input.hpp"

namespace multinav {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Values listed for people are checked against the genome's decoding with this tolerance, so a
// hand-edited file with rounded numbers still loads while a real mismatch is caught.
constexpr double kListTolerance = 1e-6;

void check_matches(double listed, double decoded, const JsonReader& in, const std::string& field) {
  if (std::abs(listed - decoded) > kListTolerance) {
    in.fail(field, "listed value " + number_text(listed) + " does not match the genome's " +
                       number_text(decoded));
  }
}

int int_field(const JsonReader& in, const json& object, const char* key, std::int64_t lo,
              std::int64_t hi) {
  const std::string field = std::string("training.") + key;
  return static_cast<int>(in.integer_in(in.required(object, key, field), field, lo, hi));
}

}  // namespace

NetworkFile make_network_file(const BitString& genome, WeightRange range,
                              const TrainingRecord& training) {
  NetworkFile file;
  file.net = decode_genome(genome, range);
  file.genome = genome;
  file.training = training;
  return file;
}

std::string format_network_file(const NetworkFile& file) {
  ordered_json j;
  j["format"] = kNetworkFormat;
  j["about"] =
      "multinav Approach 1 network (SPEC 5): inputs closeness = 1 - distance/D (D = d_min + 2 "
      "v_max horizon) and frontness = 1 - |angle|/90deg. y = tanh(c1 x), h_j = tanh(c2 (v1j y1 + "
      "v2j y2)), o_k = tanh(c3 sum_j wjk h_j). deviation = -sign(angle) theta_max o1 (angle 0 "
      "turns clockwise), accel = a_max - (a_max - a_min) o2. The genome (850 bits, bit 0 first, "
      "10-bit fields most significant bit first) is authoritative. See docs/training.md.";
  j["weight_range"] = weight_range_name(file.net.weight_range);
  j["constants"] = {{"c1", file.net.c[0]}, {"c2", file.net.c[1]}, {"c3", file.net.c[2]}};
  ordered_json hidden = ordered_json::array();
  for (int k = 0; k < kMaxHiddenNeurons; ++k) {
    const HiddenNeuron& n = file.net.hidden[k];
    if (!n.present) continue;
    hidden.push_back({{"neuron", k}, {"v1", n.v1}, {"v2", n.v2}, {"w1", n.w1}, {"w2", n.w2}});
  }
  j["hidden"] = hidden;
  j["genome"] = bits_to_string(file.genome);
  const TrainingRecord& t = file.training;
  j["training"] = {{"fitness", t.fitness},
                   {"preset", t.preset},
                   {"seed", t.seed},
                   {"generations", t.generations},
                   {"population", t.population},
                   {"scenes", t.scenes},
                   {"robots", t.robots},
                   {"crossover", t.crossover},
                   {"mutation", t.mutation},
                   {"tournament", t.tournament},
                   {"elitism", t.elitism},
                   {"best_fitness", t.best_fitness},
                   {"command", t.command}};
  return j.dump(2) + "\n";
}

NetworkFile parse_network_file(const std::string& text, const std::string& source) {
  const JsonReader in(source);
  const json j = in.parse(text);
  in.object(j, "top level");
  in.only_keys(j, {"format", "about", "weight_range", "constants", "hidden", "genome", "training"},
               "top level");
  in.format(j, kNetworkFormat);
  if (const json* about = in.optional(j, "about")) in.string(*about, "about");

  const std::string range_name =
      in.string(in.required(j, "weight_range", "weight_range"), "weight_range");
  const std::optional<WeightRange> range = parse_weight_range(range_name);
  if (!range) in.fail("weight_range", not_one_of_problem(range_name, "0..1, -1..1"));

  NetworkFile file;
  file.genome = read_bit_string(in, in.required(j, "genome", "genome"), kGenomeBits, "genome");
  file.net = decode_genome(file.genome, *range);

  const json& constants = in.object(in.required(j, "constants", "constants"), "constants");
  in.only_keys(constants, {"c1", "c2", "c3"}, "constants");
  const char* cnames[3] = {"c1", "c2", "c3"};
  for (int k = 0; k < 3; ++k) {
    const std::string field = std::string("constants.") + cnames[k];
    const double c = in.number_in(in.required(constants, cnames[k], field), field, kActivationMin,
                                  kActivationMax);
    check_matches(c, file.net.c[k], in, field);
  }

  const json& hidden = in.array(in.required(j, "hidden", "hidden"), "hidden");
  if (hidden.size() > static_cast<std::size_t>(kMaxHiddenNeurons)) {
    in.fail("hidden", "has " + std::to_string(hidden.size()) + " neurons, at most " +
                          std::to_string(kMaxHiddenNeurons) + " allowed");
  }
  std::set<int> listed;
  const double lo = weight_min(*range), hi = weight_max(*range);
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    const std::string where = "hidden[" + std::to_string(i) + "]";
    const json& h = in.object(hidden[i], where);
    in.only_keys(h, {"neuron", "v1", "v2", "w1", "w2"}, where);
    const std::string neuron = where + ".neuron";
    const int k = static_cast<int>(
        in.integer_in(in.required(h, "neuron", neuron), neuron, 0, kMaxHiddenNeurons - 1));
    if (!listed.insert(k).second) in.fail(neuron, "neuron listed twice");
    const HiddenNeuron& n = file.net.hidden[k];
    if (!n.present) {
      in.fail(neuron, "neuron " + std::to_string(k) + " is absent in the genome (presence bit " +
                          std::to_string(presence_bit(k)) + " is 0)");
    }
    const char* wnames[4] = {"v1", "v2", "w1", "w2"};
    const double decoded[4] = {n.v1, n.v2, n.w1, n.w2};
    for (int f = 0; f < 4; ++f) {
      const std::string field = where + "." + wnames[f];
      const double w = in.number_in(in.required(h, wnames[f], field), field, lo, hi);
      check_matches(w, decoded[f], in, field);
    }
  }
  for (int k = 0; k < kMaxHiddenNeurons; ++k) {
    if (file.net.hidden[k].present && !listed.count(k)) {
      in.fail("hidden", "neuron " + std::to_string(k) + " is present in the genome but not listed");
    }
  }

  const json& t = in.object(in.required(j, "training", "training"), "training");
  in.only_keys(t,
               {"fitness", "preset", "seed", "generations", "population", "scenes", "robots",
                "crossover", "mutation", "tournament", "elitism", "best_fitness", "command"},
               "training");
  TrainingRecord& r = file.training;
  r.fitness = in.string(in.required(t, "fitness", "training.fitness"), "training.fitness");
  if (r.fitness != "imitation" && r.fitness != "travel-time") {
    in.fail("training.fitness", not_one_of_problem(r.fitness, "imitation, travel-time"));
  }
  r.preset = in.string(in.required(t, "preset", "training.preset"), "training.preset");
  if (!parse_preset(r.preset)) {
    in.fail("training.preset", not_one_of_problem(r.preset, "safe, paper"));
  }
  r.seed = in.unsigned_integer(in.required(t, "seed", "training.seed"), "training.seed");
  r.generations = int_field(in, t, "generations", 0, 1000000);
  r.population = int_field(in, t, "population", 2, 100000);
  r.scenes = int_field(in, t, "scenes", 1, 1000000);
  r.robots = int_field(in, t, "robots", 1, 100000);
  r.crossover =
      in.number_in(in.required(t, "crossover", "training.crossover"), "training.crossover", 0, 1);
  r.mutation =
      in.number_in(in.required(t, "mutation", "training.mutation"), "training.mutation", 0, 1);
  r.tournament = int_field(in, t, "tournament", 1, 100000);
  r.elitism = int_field(in, t, "elitism", 0, 100000);
  r.best_fitness = in.number_in(in.required(t, "best_fitness", "training.best_fitness"),
                                "training.best_fitness", -1e300, 1e300);
  r.command = in.string(in.required(t, "command", "training.command"), "training.command");
  return file;
}

NetworkFile load_network_file(const std::string& path) {
  return parse_network_file(read_text_file(path, kMaxNetworkFileBytes), path);
}

}  // namespace multinav
