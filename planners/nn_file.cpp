#include "planners/nn_file.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "scenes/foundation/file_io.hpp"

namespace multinav {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Values listed for people are checked against the genome's decoding with this tolerance, so a
// hand-edited file with rounded numbers still loads while a real mismatch is caught.
constexpr double kListTolerance = 1e-6;

[[noreturn]] void fail(const std::string& source, const std::string& field,
                       const std::string& problem) {
  throw std::invalid_argument(source + ": " + field + ": " + problem);
}

const json& member(const json& obj, const char* key, const std::string& source,
                   const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end()) fail(source, where.empty() ? key : where + "." + key, "missing");
  return *it;
}

void check_keys(const json& obj, std::initializer_list<const char*> allowed,
                const std::string& source, const std::string& where) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* k : allowed) ok = ok || it.key() == k;
    if (!ok) {
      fail(source, where.empty() ? it.key() : where + "." + it.key(), "unknown key");
    }
  }
}

double get_number(const json& v, const std::string& source, const std::string& field, double lo,
                  double hi) {
  if (!v.is_number()) fail(source, field, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(source, field, "not finite");
  if (x < lo || x > hi) {
    fail(
        source, field,
        std::to_string(x) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return x;
}

long long get_int(const json& v, const std::string& source, const std::string& field, long long lo,
                  long long hi) {
  if (!v.is_number_integer()) fail(source, field, "expected an integer");
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
    fail(source, field, "too large");
  }
  const long long x = v.get<long long>();
  if (x < lo || x > hi) {
    fail(
        source, field,
        std::to_string(x) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return x;
}

std::string get_string(const json& v, const std::string& source, const std::string& field) {
  if (!v.is_string()) fail(source, field, "expected a string");
  return v.get<std::string>();
}

void check_matches(double listed, double decoded, const std::string& source,
                   const std::string& field) {
  if (std::abs(listed - decoded) > kListTolerance) {
    fail(source, field,
         "listed value " + std::to_string(listed) + " does not match the genome's " +
             std::to_string(decoded));
  }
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
  json j;
  // A NUL byte would end nlohmann's parse early and silently accept what follows it.
  if (text.find('\0') != std::string::npos) {
    throw std::invalid_argument(source + ": not valid JSON: NUL byte at offset " +
                                std::to_string(text.find('\0')));
  }
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) fail(source, "(top level)", "expected a JSON object");
  check_keys(j, {"format", "about", "weight_range", "constants", "hidden", "genome", "training"},
             source, "");
  const std::string format = get_string(member(j, "format", source, ""), source, "format");
  if (format != kNetworkFormat) {
    fail(source, "format",
         "\"" + format + "\" is not supported (expected \"" + std::string(kNetworkFormat) + "\")");
  }
  if (j.contains("about")) get_string(j["about"], source, "about");

  const std::string range_name =
      get_string(member(j, "weight_range", source, ""), source, "weight_range");
  WeightRange range;
  if (range_name == weight_range_name(WeightRange::unit)) {
    range = WeightRange::unit;
  } else if (range_name == weight_range_name(WeightRange::symmetric)) {
    range = WeightRange::symmetric;
  } else {
    fail(source, "weight_range", "\"" + range_name + "\" is not \"0..1\" or \"-1..1\"");
  }

  const std::string genome_text = get_string(member(j, "genome", source, ""), source, "genome");
  if (genome_text.size() != static_cast<std::size_t>(kGenomeBits)) {
    fail(source, "genome",
         "has " + std::to_string(genome_text.size()) + " bits, expected " +
             std::to_string(kGenomeBits));
  }
  NetworkFile file;
  file.genome = bits_from_string(genome_text, source + ": genome");
  file.net = decode_genome(file.genome, range);

  const json& constants = member(j, "constants", source, "");
  if (!constants.is_object()) fail(source, "constants", "expected an object");
  check_keys(constants, {"c1", "c2", "c3"}, source, "constants");
  const char* cnames[3] = {"c1", "c2", "c3"};
  for (int k = 0; k < 3; ++k) {
    const std::string field = std::string("constants.") + cnames[k];
    const double c = get_number(member(constants, cnames[k], source, "constants"), source, field,
                                kActivationMin, kActivationMax);
    check_matches(c, file.net.c[k], source, field);
  }

  const json& hidden = member(j, "hidden", source, "");
  if (!hidden.is_array()) fail(source, "hidden", "expected an array");
  if (hidden.size() > static_cast<std::size_t>(kMaxHiddenNeurons)) {
    fail(source, "hidden",
         "has " + std::to_string(hidden.size()) + " neurons, at most " +
             std::to_string(kMaxHiddenNeurons) + " allowed");
  }
  std::set<int> listed;
  const double lo = weight_min(range), hi = weight_max(range);
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    const std::string where = "hidden[" + std::to_string(i) + "]";
    const json& h = hidden[i];
    if (!h.is_object()) fail(source, where, "expected an object");
    check_keys(h, {"neuron", "v1", "v2", "w1", "w2"}, source, where);
    const int k = static_cast<int>(get_int(member(h, "neuron", source, where), source,
                                           where + ".neuron", 0, kMaxHiddenNeurons - 1));
    if (!listed.insert(k).second) fail(source, where + ".neuron", "neuron listed twice");
    const HiddenNeuron& n = file.net.hidden[k];
    if (!n.present) {
      fail(source, where + ".neuron",
           "neuron " + std::to_string(k) + " is absent in the genome (presence bit " +
               std::to_string(presence_bit(k)) + " is 0)");
    }
    const char* wnames[4] = {"v1", "v2", "w1", "w2"};
    const double decoded[4] = {n.v1, n.v2, n.w1, n.w2};
    for (int f = 0; f < 4; ++f) {
      const std::string field = where + "." + wnames[f];
      const double w = get_number(member(h, wnames[f], source, where), source, field, lo, hi);
      check_matches(w, decoded[f], source, field);
    }
  }
  for (int k = 0; k < kMaxHiddenNeurons; ++k) {
    if (file.net.hidden[k].present && !listed.count(k)) {
      fail(source, "hidden",
           "neuron " + std::to_string(k) + " is present in the genome but not listed");
    }
  }

  const json& t = member(j, "training", source, "");
  if (!t.is_object()) fail(source, "training", "expected an object");
  check_keys(t,
             {"fitness", "preset", "seed", "generations", "population", "scenes", "robots",
              "crossover", "mutation", "tournament", "elitism", "best_fitness", "command"},
             source, "training");
  TrainingRecord& r = file.training;
  r.fitness = get_string(member(t, "fitness", source, "training"), source, "training.fitness");
  if (r.fitness != "imitation" && r.fitness != "travel-time") {
    fail(source, "training.fitness", "\"" + r.fitness + "\" is not imitation or travel-time");
  }
  r.preset = get_string(member(t, "preset", source, "training"), source, "training.preset");
  if (r.preset != "safe" && r.preset != "paper") {
    fail(source, "training.preset", "\"" + r.preset + "\" is not safe or paper");
  }
  const json& seed = member(t, "seed", source, "training");
  if (!seed.is_number_unsigned()) fail(source, "training.seed", "expected an unsigned integer");
  r.seed = seed.get<std::uint64_t>();
  r.generations = static_cast<int>(get_int(member(t, "generations", source, "training"), source,
                                           "training.generations", 0, 1000000));
  r.population = static_cast<int>(get_int(member(t, "population", source, "training"), source,
                                          "training.population", 2, 100000));
  r.scenes = static_cast<int>(
      get_int(member(t, "scenes", source, "training"), source, "training.scenes", 1, 1000000));
  r.robots = static_cast<int>(
      get_int(member(t, "robots", source, "training"), source, "training.robots", 1, 100000));
  r.crossover =
      get_number(member(t, "crossover", source, "training"), source, "training.crossover", 0, 1);
  r.mutation =
      get_number(member(t, "mutation", source, "training"), source, "training.mutation", 0, 1);
  r.tournament = static_cast<int>(get_int(member(t, "tournament", source, "training"), source,
                                          "training.tournament", 1, 100000));
  r.elitism = static_cast<int>(
      get_int(member(t, "elitism", source, "training"), source, "training.elitism", 0, 100000));
  r.best_fitness = get_number(member(t, "best_fitness", source, "training"), source,
                              "training.best_fitness", -1e300, 1e300);
  r.command = get_string(member(t, "command", source, "training"), source, "training.command");
  return file;
}

NetworkFile load_network_file(const std::string& path) {
  std::string text;
  try {
    text = read_text_file(path, kMaxNetworkFileBytes);
  } catch (const FileError& e) {
    throw std::invalid_argument(e.what());
  }
  return parse_network_file(text, path);
}

}  // namespace multinav
