#include "planners/ga.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace multinav {

namespace {

using options::Integer;
using options::Real;

// Tournament and elitism are bounded by the population; the rows hold the widest value and
// check_ga_params tests the relation.
constexpr std::array<GaOption, 6> kGaOptions{{
    {{"population", "", "GA individuals per generation (paper 120)."},
     Integer<GaParams>{&GaParams::population, 2, 100000}},
    {{"generations", "", "GA generations after the initial population, generation 0 (paper 170)."},
     Integer<GaParams>{&GaParams::generations, 0, 1000000}},
    {{"crossover", "",
      "Probability that a selected pair is recombined by uniform crossover, each bit swapped with "
      "probability 1/2 (paper 0.5)."},
     Real<GaParams>{&GaParams::crossover, 0, 1}},
    {{"mutation", "", "Probability that each bit of a child flips (paper 0.003)."},
     Real<GaParams>{&GaParams::mutation, 0, 1}},
    {{"tournament", "", "Tournament size: individuals drawn with replacement, the fittest wins."},
     Integer<GaParams>{&GaParams::tournament, 1, 100000, "population"}},
    {{"elitism", "", "Best individuals copied unchanged into the next generation."},
     Integer<GaParams>{&GaParams::elitism, 0, 99999, "population - 1"}},
}};

}  // namespace

std::span<const GaOption> ga_option_table() {
  return kGaOptions;
}

std::string check_ga_params(const GaParams& p) {
  const std::string problem = options::check(ga_option_table(), p);
  if (!problem.empty()) return problem;
  if (p.tournament > p.population) {
    return "tournament: " + std::to_string(p.tournament) + " exceeds population (" +
           std::to_string(p.population) + ")";
  }
  if (p.elitism > p.population - 1) {
    return "elitism: " + std::to_string(p.elitism) + " is not below population (" +
           std::to_string(p.population) + ")";
  }
  return {};
}

GeneticAlgorithm::GeneticAlgorithm(const GaParams& params, int bits, FitnessFunction fitness,
                                   CanonicalFunction canonical, int threads)
    : params_(params),
      bits_(bits),
      fitness_(std::move(fitness)),
      canonical_(std::move(canonical)),
      threads_(resolve_threads(threads)) {
  const std::string problem = check_ga_params(params);
  if (!problem.empty()) throw std::invalid_argument("GA: " + problem);
  if (bits <= 0) throw std::invalid_argument("GA: genome length must be positive");
  if (!fitness_) throw std::invalid_argument("GA: no fitness function");
}

GaState GeneticAlgorithm::initial() {
  Rng rng(params_.seed);
  GaState state;
  state.generation = 0;
  state.population.assign(static_cast<std::size_t>(params_.population), BitString(bits_, 0));
  for (BitString& g : state.population) {
    std::uint64_t word = 0;
    for (int b = 0; b < bits_; ++b) {
      if (b % 64 == 0) word = rng.next_u64();
      g[b] = static_cast<std::uint8_t>((word >> (b % 64)) & 1u);
    }
  }
  state.rng_state = rng.state();
  cache_.clear();
  evaluate(state);
  return state;
}

int GeneticAlgorithm::tournament(const std::vector<double>& fitness, Rng& rng) const {
  int winner = static_cast<int>(rng.below(fitness.size()));
  for (int k = 1; k < params_.tournament; ++k) {
    const int c = static_cast<int>(rng.below(fitness.size()));
    if (fitness[c] < fitness[winner] || (fitness[c] == fitness[winner] && c < winner)) winner = c;
  }
  return winner;
}

void GeneticAlgorithm::step(GaState& state) {
  if (state.population.size() != static_cast<std::size_t>(params_.population)) {
    throw std::invalid_argument("GA: state population size does not match the parameters");
  }
  Rng rng(0);
  rng.set_state(state.rng_state);
  const int pop = params_.population;

  // Elites: the best by fitness, lower index first on ties.
  std::vector<int> rank(pop);
  for (int i = 0; i < pop; ++i) rank[i] = i;
  std::stable_sort(rank.begin(), rank.end(),
                   [&](int a, int b) { return state.fitness[a] < state.fitness[b]; });
  std::vector<BitString> next;
  next.reserve(pop);
  for (int e = 0; e < params_.elitism; ++e) next.push_back(state.population[rank[e]]);

  auto mutate = [&](BitString& g) {
    if (params_.mutation <= 0.0) return;
    for (int b = 0; b < bits_; ++b) {
      if (rng.bernoulli(params_.mutation)) g[b] ^= 1u;
    }
  };
  while (static_cast<int>(next.size()) < pop) {
    BitString a = state.population[tournament(state.fitness, rng)];
    BitString b = state.population[tournament(state.fitness, rng)];
    if (rng.bernoulli(params_.crossover)) {
      std::uint64_t word = 0;
      for (int k = 0; k < bits_; ++k) {
        if (k % 64 == 0) word = rng.next_u64();
        if ((word >> (k % 64)) & 1u) std::swap(a[k], b[k]);
      }
    }
    mutate(a);
    next.push_back(std::move(a));
    if (static_cast<int>(next.size()) < pop) {
      mutate(b);
      next.push_back(std::move(b));
    }
  }
  state.population = std::move(next);
  state.generation += 1;
  state.rng_state = rng.state();
  evaluate(state);
}

namespace {

// Packs a bit string 8 bits per byte: the cache key.
std::string pack(const BitString& bits) {
  std::string key((bits.size() + 7) / 8, '\0');
  for (std::size_t i = 0; i < bits.size(); ++i) {
    if (bits[i]) key[i / 8] = static_cast<char>(key[i / 8] | (1 << (i % 8)));
  }
  return key;
}

}  // namespace

void GeneticAlgorithm::evaluate(GaState& state) {
  const int pop = static_cast<int>(state.population.size());
  state.fitness.assign(pop, 0.0);
  std::vector<std::string> keys(pop);
  std::unordered_map<std::string, double> fresh;
  std::unordered_map<std::string, int>
      first_of;  // canonical form -> first individual needing evaluation
  std::vector<int> todo;
  std::vector<int> source(pop, -1);  // individual whose evaluation this one reuses
  for (int i = 0; i < pop; ++i) {
    keys[i] = pack(canonical_ ? canonical_(state.population[i]) : state.population[i]);
    auto hit = cache_.find(keys[i]);
    if (hit != cache_.end()) {
      state.fitness[i] = hit->second;
      continue;
    }
    auto [it, inserted] = first_of.emplace(keys[i], i);
    if (inserted) {
      todo.push_back(i);
    } else {
      source[i] = it->second;
    }
  }
  parallel_for(static_cast<int>(todo.size()), threads_, [&](int t) {
    const int i = todo[t];
    state.fitness[i] = fitness_(state.population[i]);
  });
  evaluations_ += static_cast<long long>(todo.size());
  for (int i = 0; i < pop; ++i) {
    if (source[i] >= 0) state.fitness[i] = state.fitness[source[i]];
    if (!std::isfinite(state.fitness[i])) {
      throw std::logic_error("GA: the fitness function returned a non-finite value");
    }
    fresh.emplace(keys[i], state.fitness[i]);
  }
  cache_ = std::move(fresh);

  double sum = 0.0;
  int best = 0;
  for (int i = 0; i < pop; ++i) {
    sum += state.fitness[i];
    if (state.fitness[i] < state.fitness[best]) best = i;
  }
  if (state.best.empty() || state.fitness[best] < state.best_fitness) {
    state.best = state.population[best];
    state.best_fitness = state.fitness[best];
  }
  state.curve.push_back({state.generation, state.fitness[best], sum / pop});
}

nlohmann::json ga_state_to_json(const GaState& state) {
  nlohmann::json j;
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(state.rng_state));
  j["generation"] = state.generation;
  j["rng_state"] = hex;
  j["best_fitness"] = state.best_fitness;
  j["best"] = bits_to_string(state.best);
  nlohmann::json curve = nlohmann::json::array();
  for (const GaCurvePoint& c : state.curve) curve.push_back({c.generation, c.best, c.mean});
  j["curve"] = curve;
  j["fitness"] = state.fitness;
  nlohmann::json pop = nlohmann::json::array();
  for (const BitString& g : state.population) pop.push_back(bits_to_string(g));
  j["population"] = pop;
  return j;
}

namespace {

[[noreturn]] void bad(const std::string& source, const std::string& field,
                      const std::string& problem) {
  throw std::invalid_argument(source + ": " + field + ": " + problem);
}

/// Rejects keys `j` (an object) has beyond `known`, as the network reader does.
void only_keys(const nlohmann::json& j, std::initializer_list<const char*> known,
               const std::string& source, const std::string& prefix) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) bad(source, prefix + it.key(), "unknown key");
  }
}

const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& source,
                            const std::string& prefix) {
  auto it = j.find(key);
  if (it == j.end()) bad(source, prefix + key, "missing");
  return *it;
}

double finite_number(const nlohmann::json& v, const std::string& source, const std::string& name) {
  if (!v.is_number()) bad(source, name, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) bad(source, name, "not finite");
  return x;
}

/// A fitness: finite and >= 0 (both fitness modes sum non-negative terms; lower is better).
double fitness_value(const nlohmann::json& v, const std::string& source, const std::string& name) {
  const double x = finite_number(v, source, name);
  if (x < 0.0) bad(source, name, "a fitness is >= 0");
  return x;
}

BitString bit_field(const nlohmann::json& v, int bits, const std::string& source,
                    const std::string& name) {
  if (!v.is_string()) bad(source, name, "expected a bit string");
  const std::string s = v.get<std::string>();
  if (s.size() != static_cast<std::size_t>(bits)) {
    bad(source, name,
        "has " + std::to_string(s.size()) + " bits, expected " + std::to_string(bits));
  }
  return bits_from_string(s, source + ": " + name);
}

}  // namespace

GaState ga_state_from_json(const nlohmann::json& j, int bits, int population,
                           const std::string& source) {
  const std::string p = "ga.";
  if (!j.is_object()) bad(source, "ga", "expected an object");
  only_keys(j,
            {"generation", "rng_state", "best_fitness", "best", "curve", "fitness", "population"},
            source, p);
  GaState s;
  const auto& gen = field(j, "generation", source, p);
  if (!gen.is_number_integer() || gen.get<long long>() < 0 || gen.get<long long>() > 1000000) {
    bad(source, p + "generation", "expected an integer in [0, 1000000]");
  }
  s.generation = gen.get<int>();
  const auto& rs = field(j, "rng_state", source, p);
  if (!rs.is_string() || rs.get<std::string>().size() != 16 ||
      rs.get<std::string>().find_first_not_of("0123456789abcdef") != std::string::npos) {
    bad(source, p + "rng_state", "expected 16 lowercase hexadecimal digits");
  }
  s.rng_state = std::stoull(rs.get<std::string>(), nullptr, 16);
  s.best_fitness = fitness_value(field(j, "best_fitness", source, p), source, p + "best_fitness");
  s.best = bit_field(field(j, "best", source, p), bits, source, p + "best");

  const auto& curve = field(j, "curve", source, p);
  if (!curve.is_array() || curve.size() != static_cast<std::size_t>(s.generation) + 1) {
    bad(source, p + "curve", "expected an array of generation + 1 rows");
  }
  for (std::size_t r = 0; r < curve.size(); ++r) {
    const std::string name = p + "curve[" + std::to_string(r) + "]";
    const auto& row = curve[r];
    if (!row.is_array() || row.size() != 3 || !row[0].is_number_integer() ||
        row[0].get<long long>() != static_cast<long long>(r)) {
      bad(source, name, "expected [generation, best, mean] with generation " + std::to_string(r));
    }
    s.curve.push_back({static_cast<int>(r), fitness_value(row[1], source, name + "[1]"),
                       fitness_value(row[2], source, name + "[2]")});
  }

  const auto& fit = field(j, "fitness", source, p);
  if (!fit.is_array() || fit.size() != static_cast<std::size_t>(population)) {
    bad(source, p + "fitness", "expected an array of " + std::to_string(population) + " numbers");
  }
  for (std::size_t i = 0; i < fit.size(); ++i) {
    s.fitness.push_back(fitness_value(fit[i], source, p + "fitness[" + std::to_string(i) + "]"));
  }
  // What step() derives from the fitness values must agree with them: the last curve row is the
  // population's best and mean, and best_fitness is the best of every generation's best.
  double lowest = s.fitness[0], sum = 0.0;
  for (double f : s.fitness) {
    lowest = std::min(lowest, f);
    sum += f;
  }
  const GaCurvePoint& last = s.curve.back();
  if (last.best != lowest) {
    bad(source, p + "curve[" + std::to_string(s.generation) + "][1]",
        "is not the lowest of ga.fitness");
  }
  const double mean = sum / static_cast<double>(s.fitness.size());
  if (std::abs(last.mean - mean) > 1e-9 * std::max(1.0, std::abs(mean))) {
    bad(source, p + "curve[" + std::to_string(s.generation) + "][2]",
        "is not the mean of ga.fitness");
  }
  double best_ever = s.curve[0].best;
  for (const GaCurvePoint& c : s.curve) best_ever = std::min(best_ever, c.best);
  if (s.best_fitness != best_ever) {
    bad(source, p + "best_fitness", "is not the lowest best fitness in ga.curve");
  }
  const auto& pop = field(j, "population", source, p);
  if (!pop.is_array() || pop.size() != static_cast<std::size_t>(population)) {
    bad(source, p + "population",
        "expected an array of " + std::to_string(population) + " bit strings");
  }
  for (std::size_t i = 0; i < pop.size(); ++i) {
    s.population.push_back(
        bit_field(pop[i], bits, source, p + "population[" + std::to_string(i) + "]"));
  }
  return s;
}

}  // namespace multinav
