#include "planners/nn_file.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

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

// The training record's keys in file order; each is an option of the training or GA table.
constexpr std::array<std::string_view, 11> kRecordOptions{
    "fitness", "preset",    "seed",     "generations", "population", "scenes",
    "robots",  "crossover", "mutation", "tournament",  "elitism"};

}  // namespace

NetworkFile make_network_file(const BitString& genome, WeightRange range,
                              const TrainingRecord& training) {
  NetworkFile file;
  file.net = decode_genome(genome, range);
  file.genome = genome;
  file.training = training;
  file.training.options.weights = range;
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
  json values = options::to_json(training_option_table(), t.options);
  values.update(options::to_json(ga_option_table(), t.options.ga));
  ordered_json record;
  for (const std::string_view name : kRecordOptions)
    record[std::string(name)] = values.at(std::string(name));
  record["best_fitness"] = t.best_fitness;
  record["command"] = t.command;
  j["training"] = record;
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
  std::vector<std::string_view> known(kRecordOptions.begin(), kRecordOptions.end());
  known.insert(known.end(), {"best_fitness", "command"});
  in.only_keys(t, known, "training");
  TrainingRecord& r = file.training;
  // Through the rows of the option tables: the command line's limits and wording.
  for (const std::string_view name : kRecordOptions) {
    const std::string field = "training." + std::string(name);
    const json& value = in.required(t, name, field);
    std::string problem;
    if (const auto* row = options::find(training_option_table(), name)) {
      problem = options::apply(*row, r.options, value);
    } else if (const auto* ga_row = options::find(ga_option_table(), name)) {
      problem = options::apply(*ga_row, r.options.ga, value);
    }
    if (!problem.empty()) in.fail(field, problem);
  }
  if (const std::string relation = check_ga_params(r.options.ga); !relation.empty()) {
    in.fail("training", relation);
  }
  r.options.weights = file.net.weight_range;
  r.best_fitness = in.number_in(in.required(t, "best_fitness", "training.best_fitness"),
                                "training.best_fitness", -1e300, 1e300);
  r.command = in.string(in.required(t, "command", "training.command"), "training.command");
  return file;
}

NetworkFile load_network_file(const std::string& path) {
  return parse_network_file(read_text_file(path, kMaxNetworkFileBytes), path);
}

}  // namespace multinav
