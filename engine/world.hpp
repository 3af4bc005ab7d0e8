// Executors carry out one interval of planned motion. The Box2D world is the ground truth: it owns
// the arena's walls and one dynamic disk per robot, drives each body along its plan with velocities
// set every sub-step (never teleporting), and records every contact through a contact listener.
// The analytic executor moves robots exactly along their plans (planner-level simulation for
// training and quick studies); it detects overlaps geometrically at sample times.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "engine/sample_hand_over.hpp"
#include "engine/trajectory.hpp"
#include "scenes/arena.hpp"
#include "scenes/params.hpp"

class b2World;

namespace multinav {

class ThreadPool;

/// One contact that began between two robots or a robot and a wall.
struct ContactEvent {
  /// Simulated time [s].
  double t = 0.0;
  /// Robot index (into the scene's robots).
  int a = -1;
  /// Robot index, or kWall.
  int b = -1;
  /// A world point of the contact [m].
  Vec2 point = Vec2::Zero();
  static constexpr int kWall = -1;
};

/// A run records its first kMaxRecordedContacts contact events in full and only counts the later
/// ones [ours]: robots that keep touching could otherwise grow the list (and the report) without
/// bound, and the run's cost estimate (coordination/cost.hpp) counts it. The verdict and the
/// contact counts stay exact.
inline constexpr std::size_t kMaxRecordedContacts = 10000;

/// Every contact of a run, recorded or not, by kind.
struct ContactCounts {
  long long robot = 0, wall = 0;
};

/// The contact events of a run: the first kMaxRecordedContacts, and the counts of all.
class ContactLog {
 public:
  void add(const ContactEvent& e) {
    (e.b == ContactEvent::kWall ? counts_.wall : counts_.robot) += 1;
    if (events_.size() < kMaxRecordedContacts) events_.push_back(e);
  }
  const std::vector<ContactEvent>& events() const { return events_; }
  const ContactCounts& counts() const { return counts_; }

 private:
  std::vector<ContactEvent> events_;
  ContactCounts counts_;
};

/// Where and when two robots came closest.
struct ClosestPair {
  /// Simulated time [s].
  double t = 0.0;
  /// Robot indices, a < b (-1 when no pair was ever within range).
  int a = -1, b = -1;
  /// Centre distance [m].
  double distance = std::numeric_limits<double>::infinity();
  /// Midpoint between the two centres [m].
  Vec2 point = Vec2::Zero();
};

class Executor {
 public:
  virtual ~Executor() = default;
  /// Moves every robot along plans[i] (local time 0 .. duration_s) starting at absolute time
  /// `t0`. Calls `on_sample` at the first step at or after every multiple of `sample_every_s` in
  /// (t0, t0 + duration_s], and at t0 + duration_s (it must not call the executor).
  virtual void execute(std::span<const Trajectory> plans, double t0, double duration_s,
                       double sample_every_s, const SampleCallback& on_sample) = 0;
  /// The most sample callbacks one execute() of `duration_s` makes with this spacing.
  virtual int max_samples(double duration_s, double sample_every_s) const = 0;
  /// Current centre of robot i [m].
  virtual Vec2 position(int i) const = 0;
  virtual const ContactLog& contact_log() const = 0;
  /// The recorded contact events (the first kMaxRecordedContacts).
  const std::vector<ContactEvent>& contacts() const { return contact_log().events(); }
  /// The closest two robots have come so far (checked every sub-step): exact whenever it is
  /// below d_min; distance +inf if no two robots ever came within the probe's range (>= d_min).
  virtual const ClosestPair& closest_pair() const = 0;
  /// CPU time spent in execute() so far [s].
  virtual double cpu_seconds() const = 0;
  /// Largest distance of a robot from its plan at the end of a sub-step so far [m]: Box2D's
  /// tracking error (pushes in contacts included); 0 for the analytic executor.
  virtual double max_tracking_error_m() const = 0;
};

/// The settings of the Box2D world that verifies motion of these robots with these parameters
/// (sleeping, force clearing, continuous collision); the benchmarks' bare-Box2D floor uses them
/// too.
void configure_box2d_world(b2World& world, std::span<const RobotModel> models,
                           const Params& params);

/// A robot's Box2D speed limit [m/s]: its plan's top speed plus room to correct a push-off.
double tracking_speed_cap_mps(const RobotModel& model);

/// Box2D verification (SPEC 2, 8): 60 Hz sub-steps, 8 velocity / 3 position iterations by default.
/// Robot i is a disk of models[i].radius_m starting at starts[i] (the two spans have one entry per
/// robot), so two robots touch at r_i + r_j.
/// With a pool of two or more threads (optional; it must outlive the executor and be idle during
/// execute()), a second thread computes the plans' targets for the next sub-steps while Box2D
/// steps, then runs the sample callback on the positions Box2D hands over (SampleHandOver); the
/// results are the same as without one. Box2D steps on whichever of the pool's threads takes
/// that role (the caller's thread waits).
std::unique_ptr<Executor> make_box2d_executor(const Arena& arena, std::span<const Vec2> starts,
                                              std::span<const RobotModel> models,
                                              const Params& params, ThreadPool* pool = nullptr);

/// Planner-level executor: robots land exactly on their plans; "contacts" are overlaps
/// (centre distance < r_i + r_j) beginning at a check step (params.check_step_s).
std::unique_ptr<Executor> make_analytic_executor(const Arena& arena, std::span<const Vec2> starts,
                                                 std::span<const RobotModel> models,
                                                 const Params& params);

}  // namespace multinav
