// What a run will cost, estimated from the scene and options before any work starts (issue 14):
// peak memory, report size, physics steps and neighbour-list entries, counting every part that
// grows with the run (path samples, decisions, contacts; issue 29). `multinav run` refuses a run
// past its budget with exit 2 before anything is written; the budgets (and the per-item sizes
// behind the estimate) are defined here once and documented in docs/robustness.md.
#pragma once

#include <cstdint>
#include <string>

#include "scenes/scene.hpp"

namespace multinav {

/// Default peak-memory budget of one run [bytes] (4 GiB); `--max-memory` overrides it.
inline constexpr std::uint64_t kDefaultMaxMemoryBytes = std::uint64_t{4} << 30;
/// Default budget of physics steps of one run (time_limit_s * physics_hz, plus one step per
/// interval); `--max-steps` overrides it. 1e7 steps: 46 simulated hours at 60 Hz.
inline constexpr std::uint64_t kDefaultMaxPhysicsSteps = 10'000'000;

/// Sizes behind the memory estimate [bytes], rounded up from measurements of Release builds
/// (docs/robustness.md): one recorded path sample when a report is built and drawn (RunResult,
/// the report's JSON document and text, the renderer's copy; measured 330) and when none is built
/// (measured 175, vector growth included), one neighbour-list entry (index, sort, per-neighbour
/// planning state), one robot's fixed state (Box2D body, plans, memory, results), and the program.
/// The Box2D executor's copy of one interval's samples (16 bytes per robot and sample) is within
/// the per-sample sizes: those samples are counted in the run's.
inline constexpr std::uint64_t kBytesPerPathSample = 400;
inline constexpr std::uint64_t kBytesPerPathSampleNoReport = 200;
inline constexpr std::uint64_t kBytesPerNeighborEntry = 16;
inline constexpr std::uint64_t kBytesPerRobot = 8192;
inline constexpr std::uint64_t kBaseBytes = std::uint64_t{64} << 20;
/// Report text per path sample and per robot [bytes]: upper bounds of report_text's output (a
/// sample is 4 rounded numbers, at most about 50 characters; measured 25 in a 20 m arena).
inline constexpr std::uint64_t kReportBytesPerSample = 64;
inline constexpr std::uint64_t kReportBytesPerRobot = 512;
/// One recorded decision [bytes]: RunResult's record with vector growth, the report's JSON object
/// of nine keys and its text, the renderer's copy (with a report; 128 without one); its report
/// text is at most about 300 characters (nine keys, five doubles of up to 24 characters).
inline constexpr std::uint64_t kBytesPerDecision = 2048;
inline constexpr std::uint64_t kBytesPerDecisionNoReport = 128;
inline constexpr std::uint64_t kReportBytesPerDecision = 384;
/// Decisions one robot records in one interval at most: its Strategy decision, one re-pick per
/// further decision round (rounds - 1), and in the last line of defence one re-pick and one brake.
inline constexpr std::uint64_t kExtraDecisionsPerInterval = 2;
/// One recorded contact [bytes], with a report (64 without), and its report text.
inline constexpr std::uint64_t kBytesPerContact = 1024;
inline constexpr std::uint64_t kBytesPerContactNoReport = 64;
inline constexpr std::uint64_t kReportBytesPerContact = 192;

struct RunCostOptions {
  /// Path sample spacing [s] (0: no paths).
  double path_every_s = 0.25;
  /// Whether the report document is built (--report, --plot, --svg, --frames).
  bool report = true;
  /// Whether decisions are recorded (RunOptions::record_decisions).
  bool decisions = true;
};

struct RunCost {
  /// Upper bounds for the whole run (every robot recorded until time_limit_s).
  std::uint64_t path_samples = 0;
  /// Recorded decisions: robots * intervals * (rounds + kExtraDecisionsPerInterval), or one per
  /// interval for a robot alone, and 1 + kExtraDecisionsPerInterval for one starting on its goal.
  std::uint64_t decisions = 0;
  /// Recorded contacts: at most kMaxRecordedContacts (engine/world.hpp), later ones are counted.
  std::uint64_t contacts = 0;
  std::uint64_t physics_steps = 0;
  /// Neighbour-list entries of one planning interval, at the start or goal positions (the larger).
  std::uint64_t neighbor_entries = 0;
  std::uint64_t memory_bytes = 0;
  std::uint64_t report_bytes = 0;
};

/// Estimates the cost of run_scene on a validated scene with these parameters. O(robots).
RunCost estimate_run_cost(const Scene& scene, const Params& params, const RunCostOptions& options);

struct RunBudget {
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  std::uint64_t max_physics_steps = kDefaultMaxPhysicsSteps;
  /// Largest report (0: not limited); `multinav run` passes the renderer's input limit, so every
  /// report it writes can be rendered.
  std::uint64_t max_report_bytes = 0;
};

/// The first budget `cost` exceeds, as a message saying what to change; empty when within budget.
std::string check_run_cost(const RunCost& cost, const RunBudget& budget);

/// "1.5 GiB" style formatting of a byte count, for messages.
std::string format_bytes(std::uint64_t bytes);

}  // namespace multinav
