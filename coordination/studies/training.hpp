// Training of Approach 1's network (SPEC 5): training scenes, the two fitness functions, the GA
// driver and its checkpoints. It lives in coordination because both fitness modes run the
// coordination loop: `imitation` once, to collect the oracle's decisions (teacher forcing), and
// `travel-time` for every genome.
//
// Imitation (the default) precomputes what does not depend on the genome: every training scene is
// run once (analytic executor) with the oracle as the planner, and each planner call is recorded
// with the oracle's answer as the target. A genome's fitness is then forward passes over those
// fixed situations plus two cheap penalty checks: the situations are the oracle's, not the
// network's (teacher forcing), so errors do not accumulate. The paper's batch mode, in which the
// robots follow the network and errors accumulate, is what `travel-time` does.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "coordination/studies/rank_group.hpp"
#include "planners/ga.hpp"
#include "planners/nn_file.hpp"
#include "planners/nn_network.hpp"
#include "planners/training_options.hpp"
#include "scenes/foundation/options.hpp"
#include "scenes/params.hpp"
#include "scenes/scene.hpp"

namespace multinav {

/// The paper's fixed penalties (SPEC 5), added to the fitness once per occurrence.
struct FitnessPenalties {
  /// Per decision whose motion would hit the most critical robot (imitation), or per robot-robot
  /// contact (travel-time).
  double hit = 200.0;
  /// Per decision (imitation) or interval (travel-time) violating a constraint.
  double violation = 2000.0;
  /// Once, when the network has fewer than `min_neurons` hidden neurons.
  double few_neurons = 2000.0;
  int min_neurons = 3;
};

/// Seed of training scene k: derived from the training seed, with the top bit set so that it never
/// equals a small seed such as 1..5, which the test scenes paper-1..paper-5 use.
std::uint64_t training_scene_seed(std::uint64_t seed, int k);
/// Seed of the GA's random stream.
std::uint64_t training_ga_seed(std::uint64_t seed);
/// Training scene k (random_scene of the paper's setting).
Scene training_scene(const TrainingOptions& options, const Params& params, int k);

/// One recorded planning situation with the oracle's target (SPEC 5), and what the penalty checks
/// need: the robot's own state and goal line, the critical robot's constant-velocity motion.
struct ImitationDecision {
  /// Network inputs (encode_inputs) and the deviation's sign.
  double closeness = 0.0, frontness = 0.0, turn_sign = -1.0;
  /// The oracle's answer.
  double target_deviation = 0.0, target_accel = 0.0;
  RobotState self;
  /// The deciding robot's own body and limits, and the critical robot's radius [m].
  RobotModel self_model;
  double other_radius_m = 0.5;
  double goal_line = 0.0;
  Vec2 other_p = Vec2::Zero(), other_v = Vec2::Zero();
  double arena_w = 0.0, arena_h = 0.0;
  /// Genome-independent prefilters: whether any action could come within r_i + r_j of the
  /// critical robot, or take the disk out of the arena, during the interval (reach bound at the
  /// robot's a_max).
  bool may_hit = true, may_leave = true;
};

struct ImitationSet {
  Params params;
  std::vector<ImitationDecision> decisions;
  /// Scene s's decisions are decisions[scene_begin[s] .. scene_begin[s + 1]).
  std::vector<int> scene_begin;
};

/// A stop request (a signal) polled during training: before every genome's evaluation and every
/// interval of the training runs. When it returns true the work throws TrainingStopped.
using TrainingStop = std::function<bool()>;

/// Thrown when a TrainingStop asked training to end; the GaState being stepped is then
/// incomplete and must not be saved (the previous checkpoint stays the one to resume from).
class TrainingStopped : public std::runtime_error {
 public:
  TrainingStopped() : std::runtime_error("training stopped") {}
};

/// Runs every training scene once with the oracle (analytic executor, in parallel over scenes)
/// and records its decisions. Deterministic for any thread count.
ImitationSet build_imitation_set(const TrainingOptions& options, int threads,
                                 const TrainingStop& stop = {}, RankGroup* group = nullptr);

/// The penalty checks of one imitation decision for a command.
struct DecisionPenalty {
  bool hit = false;
  bool violation = false;
};
/// "Would hit": the robot's segment (make_segment over dT) and the critical robot's
/// constant-velocity motion come closer than 2 radius_m at a check step of the interval (the
/// sample times of coordination's leaves_arena). "Violates": at such a step the disk is further
/// outside the arena than at the start (coordination's rule), or, when on_violation is stop (the
/// paper preset; safe saturates the turn instead), the turn exceeds omega_max dT.
DecisionPenalty decision_penalty(const ImitationDecision& d, const PlanCommand& cmd,
                                 const Params& params);

struct FitnessBreakdown {
  /// Imitation: mean over scenes (with decisions) of the mean error; travel-time: mean over scenes
  /// of the sum of travel times [s].
  double base = 0.0;
  long long decisions = 0;
  long long hits = 0;
  long long violations = 0;
  bool few_neurons = false;
  /// base + penalties: the minimised value.
  double fitness = 0.0;
};

/// Paper eq. 2 against the oracle's targets, plus penalties (decision_penalty): the mean over
/// scenes with decisions of the mean over their decisions of
/// |theta_t - theta| / 90deg + |a_t - a| / (a_max - a_min), plus 200 per hit and 2000 per
/// violating decision (summed over all decisions, not averaged), plus 2000 once for fewer than 3
/// hidden neurons. Allocation-free.
FitnessBreakdown imitation_fitness(const Network& net, const ImitationSet& set,
                                   const FitnessPenalties& penalties = {});

/// Paper eq. 1 over the scenes with the network planning (analytic executor): mean over scenes of
/// the total travel time, plus 200 per robot-robot contact, 2000 per violation, 2000 for too few
/// neurons.
FitnessBreakdown travel_time_fitness(const Network& net, std::span<const Scene> scenes,
                                     const Params& params, const FitnessPenalties& penalties = {},
                                     const TrainingStop& stop = {});

/// The GA over genomes with the chosen fitness. Construction does the precomputation.
class Trainer {
 public:
  /// With a `group` of several ranks (mpirun), the imitation set's scenes and each generation's
  /// fitness evaluations are shared among them (RankGroup::share); every rank then holds the
  /// same state, so the genome, curve and checkpoints are those of one process, for any K. The
  /// group must outlive the Trainer; every rank calls the same steps.
  Trainer(const TrainingOptions& options, int threads, TrainingStop stop = {},
          RankGroup* group = nullptr);
  // The GA's fitness function refers to this object.
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  GaState initial() { return ga_.initial(); }
  void step(GaState& state) { ga_.step(state); }
  bool done(const GaState& state) const { return ga_.done(state); }
  /// The fitness of one genome (pure).
  FitnessBreakdown evaluate(const BitString& genome) const;
  const TrainingOptions& options() const { return options_; }
  const Params& params() const { return params_; }
  /// Decisions recorded for imitation (0 in travel-time mode).
  std::size_t decision_count() const { return set_.decisions.size(); }
  long long evaluations() const { return ga_.evaluations(); }

 private:
  TrainingOptions options_;
  TrainingStop stop_;
  Params params_;
  ImitationSet set_;
  std::vector<Scene> scenes_;
  GeneticAlgorithm ga_;
};

/// The network file of a training's best genome (with its training record).
NetworkFile trained_network_file(const TrainingOptions& options, const GaState& state);

/// CSV `generation,best_fitness,mean_fitness`, one row per generation.
std::string format_curve_csv(const GaState& state);

inline constexpr std::string_view kCheckpointFormat = "multinav-train-checkpoint/1";
inline constexpr std::size_t kMaxCheckpointBytes = 256u << 20;

struct Checkpoint {
  TrainingOptions options;
  GaState state;
  /// Output paths of the interrupted training (defaults when resuming); may be empty.
  std::string out_path, curve_path;
};

/// Checkpoint JSON text (format multinav-train-checkpoint/1).
std::string format_checkpoint(const Checkpoint& checkpoint);
/// Parses and validates a checkpoint; throws InputError naming `source` and the field.
Checkpoint parse_checkpoint(const std::string& text, const std::string& source);

}  // namespace multinav
