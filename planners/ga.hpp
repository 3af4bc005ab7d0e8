// A binary genetic algorithm (SPEC 5): tournament selection, uniform crossover, bit-wise mutation,
// elitism. Deterministic: all randomness is drawn from one multinav::Rng on the calling thread in
// a fixed order, and fitness is a pure function of a genome evaluated in parallel, so the result
// is the same for any thread count and after a checkpoint/resume.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "planners/genome.hpp"
#include "scenes/foundation/options.hpp"
#include "scenes/foundation/parallel.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {

/// The GA's settings. Units, limits and meaning of each: ga_option_table() (planners/ga.cpp), the
/// one place they are written; the defaults are the paper's.
struct GaParams {
  int population = 120;
  int generations = 170;
  double crossover = 0.5;
  double mutation = 0.003;
  int tournament = 2;
  int elitism = 1;
  /// Seed of the GA's random stream: not an option of the table (training derives it).
  std::uint64_t seed = 1;
};

using GaOption = options::Option<GaParams>;
/// population, generations, crossover, mutation, tournament, elitism.
std::span<const GaOption> ga_option_table();

/// Empty when valid, else the first problem (naming the field).
std::string check_ga_params(const GaParams& params);

/// One row of the training curve.
struct GaCurvePoint {
  int generation = 0;
  double best = 0.0;
  double mean = 0.0;
};

/// Everything needed to continue a run exactly: a checkpoint is this state (plus the options).
struct GaState {
  /// Generation of `population` (0 = initial).
  int generation = 0;
  /// The Rng's state after producing `population`.
  std::uint64_t rng_state = 0;
  std::vector<BitString> population;
  std::vector<double> fitness;
  /// Best individual seen so far (earliest on ties) and its fitness.
  BitString best;
  double best_fitness = 0.0;
  std::vector<GaCurvePoint> curve;
};

/// Minimised; must be a pure, thread-safe function of the genome.
using FitnessFunction = std::function<double(const BitString&)>;
/// Optional: a canonical form such that equal forms have equal fitness (evaluations are reused).
using CanonicalFunction = std::function<BitString(const BitString&)>;
/// Optional: the fitness of several genomes at once, in their order (e.g. shared among the ranks
/// of an MPI job); must give what FitnessFunction gives for each.
using BatchFitnessFunction = std::function<std::vector<double>(const std::vector<BitString>&)>;

// parallel_for and resolve_threads: scenes/foundation/parallel.hpp.

class GeneticAlgorithm {
 public:
  /// `bits`: genome length (> 0). Throws std::invalid_argument for bad params.
  GeneticAlgorithm(const GaParams& params, int bits, FitnessFunction fitness,
                   CanonicalFunction canonical = {}, int threads = 0);

  /// Random initial population, evaluated: generation 0.
  GaState initial();
  /// Breeds and evaluates the next generation.
  void step(GaState& state);
  bool done(const GaState& state) const { return state.generation >= params_.generations; }
  const GaParams& params() const { return params_; }
  /// Fitness evaluations actually computed (not reused) so far.
  long long evaluations() const { return evaluations_; }
  /// Evaluates each generation's new genomes with `batch` instead of the thread pool.
  void set_batch_fitness(BatchFitnessFunction batch) { batch_ = std::move(batch); }

 private:
  void evaluate(GaState& state);
  int tournament(const std::vector<double>& fitness, Rng& rng) const;

  GaParams params_;
  int bits_;
  FitnessFunction fitness_;
  CanonicalFunction canonical_;
  BatchFitnessFunction batch_;
  int threads_;
  long long evaluations_ = 0;
  // Fitness of the canonical forms of the previous generation: a pure cache, it never changes a
  // result, only skips work (elites and unchanged children recur every generation).
  std::unordered_map<std::string, double> cache_;
};

/// GA state as JSON (checkpoints) and back. from_json validates every field against `bits` and
/// `population`, throwing InputError naming `source` and the field.
nlohmann::json ga_state_to_json(const GaState& state);
GaState ga_state_from_json(const nlohmann::json& j, int bits, int population,
                           const std::string& source);

}  // namespace multinav
