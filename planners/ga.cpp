#include "planners/ga.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "scenes/foundation/json_input.hpp"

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
  if (batch_) {
    std::vector<BitString> genomes;
    genomes.reserve(todo.size());
    for (int i : todo) genomes.push_back(state.population[i]);
    const std::vector<double> values = batch_(genomes);
    if (values.size() != todo.size()) throw std::logic_error("GA: the batch fitness lost values");
    for (std::size_t t = 0; t < todo.size(); ++t) state.fitness[todo[t]] = values[t];
  } else {
    parallel_for(static_cast<int>(todo.size()), threads_, [&](int t) {
      const int i = todo[t];
      state.fitness[i] = fitness_(state.population[i]);
    });
  }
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

/// A fitness: finite and >= 0 (both fitness modes sum non-negative terms; lower is better).
double fitness_value(const JsonReader& in, const nlohmann::json& v, const std::string& field) {
  const double x = in.number(v, field);
  if (x < 0.0) in.fail(field, "a fitness is >= 0");
  return x;
}

}  // namespace

GaState ga_state_from_json(const nlohmann::json& j, int bits, int population,
                           const std::string& source) {
  const JsonReader in(source);
  const std::string p = "ga.";
  in.object(j, "ga");
  in.only_keys(
      j, {"generation", "rng_state", "best_fitness", "best", "curve", "fitness", "population"},
      "ga");
  GaState s;
  s.generation = static_cast<int>(
      in.integer_in(in.required(j, "generation", p + "generation"), p + "generation", 0, 1000000));
  const std::string rng = in.string(in.required(j, "rng_state", p + "rng_state"), p + "rng_state");
  if (rng.size() != 16 || rng.find_first_not_of("0123456789abcdef") != std::string::npos) {
    in.fail(p + "rng_state", "expected 16 lowercase hexadecimal digits");
  }
  s.rng_state = std::stoull(rng, nullptr, 16);
  s.best_fitness =
      fitness_value(in, in.required(j, "best_fitness", p + "best_fitness"), p + "best_fitness");
  s.best = read_bit_string(in, in.required(j, "best", p + "best"), bits, p + "best");

  const nlohmann::json& curve = in.array(in.required(j, "curve", p + "curve"), p + "curve");
  if (curve.size() != static_cast<std::size_t>(s.generation) + 1) {
    in.fail(p + "curve", "expected an array of generation + 1 rows");
  }
  for (std::size_t r = 0; r < curve.size(); ++r) {
    const std::string name = p + "curve[" + std::to_string(r) + "]";
    const auto& row = curve[r];
    if (!row.is_array() || row.size() != 3 || !row[0].is_number_integer() ||
        row[0].get<long long>() != static_cast<long long>(r)) {
      in.fail(name, "expected [generation, best, mean] with generation " + std::to_string(r));
    }
    s.curve.push_back({static_cast<int>(r), fitness_value(in, row[1], name + "[1]"),
                       fitness_value(in, row[2], name + "[2]")});
  }

  const nlohmann::json& fit = in.array(in.required(j, "fitness", p + "fitness"), p + "fitness");
  if (fit.size() != static_cast<std::size_t>(population)) {
    in.fail(p + "fitness", "expected an array of " + std::to_string(population) + " numbers");
  }
  for (std::size_t i = 0; i < fit.size(); ++i) {
    s.fitness.push_back(fitness_value(in, fit[i], p + "fitness[" + std::to_string(i) + "]"));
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
    in.fail(p + "curve[" + std::to_string(s.generation) + "][1]",
            "is not the lowest of ga.fitness");
  }
  const double mean = sum / static_cast<double>(s.fitness.size());
  if (std::abs(last.mean - mean) > 1e-9 * std::max(1.0, std::abs(mean))) {
    in.fail(p + "curve[" + std::to_string(s.generation) + "][2]", "is not the mean of ga.fitness");
  }
  double best_ever = s.curve[0].best;
  for (const GaCurvePoint& c : s.curve) best_ever = std::min(best_ever, c.best);
  if (s.best_fitness != best_ever) {
    in.fail(p + "best_fitness", "is not the lowest best fitness in ga.curve");
  }
  const nlohmann::json& pop =
      in.array(in.required(j, "population", p + "population"), p + "population");
  if (pop.size() != static_cast<std::size_t>(population)) {
    in.fail(p + "population",
            "expected an array of " + std::to_string(population) + " bit strings");
  }
  for (std::size_t i = 0; i < pop.size(); ++i) {
    s.population.push_back(
        read_bit_string(in, pop[i], bits, p + "population[" + std::to_string(i) + "]"));
  }
  return s;
}

}  // namespace multinav
