// multinav's benchmarks (Google Benchmark; built by default, never run by ctest): one planner
// decision, one interval of planning and one interval of Box2D physics for N robots at the
// paper's density, a whole 8-robot run with physics, 60 s simulated of N robots next to a bare
// Box2D run of the same N, one training fitness evaluation. After the
// runs it fits cost ~ N^k by least squares on log-log for the per-interval families and prints k.
// docs/performance.md records the results and the command that reproduces them.
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "coordination/interval_planner.hpp"
#include "coordination/run.hpp"
#include "coordination/studies/training.hpp"
#include "engine/critical.hpp"
#include "engine/world.hpp"
#include "planners/nn_file.hpp"
#include "planners/planner.hpp"
#include "scenes/foundation/cpu_time.hpp"
#include "scenes/foundation/rng.hpp"
#include "scenes/scene.hpp"

namespace multinav {
namespace {

Snapshot snapshot_of(const Scene& scene, const Params& params) {
  const std::vector<RobotModel> models = robot_models(scene, params, scene.name);
  Snapshot robots(scene.robots.size());
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& s = scene.robots[i];
    robots[i].id = s.id;
    robots[i].model = models[i];
    robots[i].state = {s.start, wrap_angle(deg_to_rad(s.heading_deg)), s.speed};
    robots[i].goal = s.goal;
  }
  return robots;
}

/// A random scene of N robots at the paper's density, robots already under way (half speed,
/// heading for their goals) so that planning sees the conflicts of a running scene, not a start.
struct Crowd {
  Scene scene;
  Params params;
  Snapshot robots;
  std::vector<RobotMemory> memory;
};

const Crowd& crowd(int n) {
  // Benchmarks run one at a time on the main thread; the cache only avoids regenerating scenes.
  static std::map<int, Crowd> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Crowd c;
  c.params = preset_params(Preset::safe);
  RandomSceneDef def;
  def.robots = n;
  def.seed = 42;
  def.arena_w = def.arena_h = 0.0;
  def.speed = 0.5 * default_robot_model(c.params).v_max;
  c.scene = random_scene(def, c.params);
  c.robots = snapshot_of(c.scene, c.params);
  for (RobotView& r : c.robots) r.state.heading = r.goal_heading();
  c.memory.resize(c.robots.size());
  return cache.emplace(n, std::move(c)).first->second;
}

void BM_PlannerDecision(benchmark::State& state, const char* planner_name) {
  const Crowd& c = crowd(1000);
  const std::unique_ptr<Planner> planner = make_planner(planner_name);
  SpatialGrid grid;
  NeighborLists neighbors;
  find_neighbors(c.robots, c.params, grid, neighbors);
  // Every robot of the crowd that has a critical robot: one request each, cycled through.
  std::vector<PlanRequest> requests;
  for (int i = 0; i < static_cast<int>(c.robots.size()); ++i) {
    const CriticalInfo info = most_critical(c.robots, i, neighbors.of(i), c.params);
    if (info.critical < 0) continue;
    requests.push_back({c.params,
                        c.robots,
                        i,
                        info.critical,
                        info.distance_m,
                        info.angle_rad,
                        neighbors.of(i),
                        0,
                        {}});
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner->plan(requests[k]));
    if (++k == requests.size()) k = 0;
  }
  state.counters["requests"] = static_cast<double>(requests.size());
}
BENCHMARK_CAPTURE(BM_PlannerDecision, nn, "nn");
BENCHMARK_CAPTURE(BM_PlannerDecision, pfm, "pfm");

// One ORCA decision against exactly 8 neighbours within orca_neighbor_dist_m (a ring 2-5 m away,
// moving in assorted directions) near a wall: the issue-10 target is < 5 us.
void BM_OrcaDecision8(benchmark::State& state) {
  const std::unique_ptr<Planner> planner = make_planner("orca");
  const Params params = planner_preset_params(Preset::safe, *planner);
  Snapshot robots(9);
  robots[0].id = 1;
  robots[0].state = {Vec2(3.0, 10.0), 0.2, 0.25};
  robots[0].goal = Vec2(17.0, 12.0);
  Rng rng(5);
  for (int k = 1; k <= 8; ++k) {
    const double bearing = 2.0 * kPi * k / 8.0;
    const Vec2 p = robots[0].state.p + rng.uniform(2.0, 5.0) * unit_vector(bearing);
    robots[k].id = k + 1;
    robots[k].state = {p, rng.uniform(-kPi, kPi), rng.uniform(0.0, robots[k].model.v_max)};
    robots[k].goal = Vec2(10.0, 10.0);
  }
  const std::vector<int> neighbors{1, 2, 3, 4, 5, 6, 7, 8};
  PlanRequest request{params, robots, 0, 1, 0.0, 0.0, neighbors, 0, Arena{19.95, 19.95}};
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner->plan(request));
    ++request.interval;  // a new seed each decision, as in a run
  }
}
BENCHMARK(BM_OrcaDecision8);

// One interval of ORCA (with its own defaults: every moving robot plans every 0.2 s), Strategy 1.
void BM_PlanIntervalOrca(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Crowd& c = crowd(n);
  const std::unique_ptr<Planner> planner = make_planner("orca");
  const Params params = planner_preset_params(Preset::safe, *planner);
  const IntervalContext context{params, *planner, Strategy::one, 0, c.scene.arena(), {}};
  std::vector<Decision> decisions;
  IntervalWorkspace workspace;  // kept across intervals, as the run keeps it
  for (auto _ : state) {
    decisions.clear();
    benchmark::DoNotOptimize(plan_interval(context, c.robots, c.memory, &decisions, workspace));
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["per_robot"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PlanIntervalOrca)->Arg(8)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_PlanInterval(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Crowd& c = crowd(n);
  const std::unique_ptr<Planner> planner = make_planner("nn");
  const IntervalContext context{c.params, *planner, Strategy::two, 0, c.scene.arena(), {}};
  std::vector<Decision> decisions;
  IntervalWorkspace workspace;  // kept across intervals, as the run keeps it
  for (auto _ : state) {
    decisions.clear();
    benchmark::DoNotOptimize(plan_interval(context, c.robots, c.memory, &decisions, workspace));
  }
  state.SetItemsProcessed(state.iterations() * n);  // items/s = robot decisions per second
  // Seconds per robot (shown with a unit prefix, e.g. "8.2us").
  state.counters["per_robot"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PlanInterval)->Arg(8)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// One interval (dT = 2 s, 120 sub-steps at 60 Hz) of Box2D for N robots along their planned paths.
void BM_Box2DInterval(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Crowd& c = crowd(n);
  const std::unique_ptr<Planner> planner = make_planner("nn");
  const IntervalContext context{c.params, *planner, Strategy::two, 0, c.scene.arena(), {}};
  const std::vector<RobotPlan> plans = plan_interval(context, c.robots, c.memory, nullptr);
  std::vector<Trajectory> paths;
  std::vector<Vec2> starts;
  std::vector<RobotModel> models;
  for (const RobotPlan& p : plans) paths.push_back(p.path);
  for (const RobotView& r : c.robots) {
    starts.push_back(r.state.p);
    models.push_back(r.model);
  }
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Executor> executor =
        make_box2d_executor(c.scene.arena(), starts, models, c.params);
    state.ResumeTiming();
    executor->execute(paths, 0.0, c.params.dt_s, 0.0, {});
    state.PauseTiming();
    executor.reset();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * n);
  // Seconds per robot (shown with a unit prefix, e.g. "8.2us").
  state.counters["per_robot"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Box2DInterval)->Arg(8)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// A whole run of paper-3 (8 robots) with Box2D verification at 60 Hz, as `multinav run` does it.
void BM_WholeRun8(benchmark::State& state, const char* planner_name) {
  const Scene scene = builtin_scene("paper-3");
  const Params params = resolve_params(scene, Preset::safe, "paper-3");
  const std::unique_ptr<Planner> planner = make_planner(planner_name);
  RunOptions options;
  double planning = 0.0;
  for (auto _ : state) {
    const RunResult r = run_scene(scene, params, *planner, options);
    planning += r.planning_cpu_s;
    benchmark::DoNotOptimize(r.total_travel_time_s);
  }
  state.counters["planning_cpu_us"] =
      benchmark::Counter(1e6 * planning / static_cast<double>(state.iterations()));
}
BENCHMARK_CAPTURE(BM_WholeRun8, nn, "nn")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WholeRun8, pfm, "pfm")->Unit(benchmark::kMillisecond);

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The physics floor: N awake disks in the same walls at 60 Hz for `duration_s`, each driven
/// towards its goal at up to v_max by a velocity set every step, as the Box2D executor does, but
/// with no plans, no clearance probe and no bookkeeping. Returns the wall and thread CPU time [s].
std::pair<double, double> bare_box2d_seconds(const Scene& scene, const Params& params,
                                             double duration_s) {
  const double t0 = wall_seconds();
  const double cpu0 = thread_cpu_seconds();
  b2World world(b2Vec2(0.0f, 0.0f));
  const std::vector<RobotModel> models = robot_models(scene, params, scene.name);
  configure_box2d_world(world, models, params);
  world.SetAllowSleeping(false);  // every disk stays awake
  b2BodyDef wall_def;
  b2Body* walls = world.CreateBody(&wall_def);
  const float w = static_cast<float>(scene.arena_w), h = static_cast<float>(scene.arena_h);
  const b2Vec2 corners[4] = {{0.0f, 0.0f}, {w, 0.0f}, {w, h}, {0.0f, h}};
  for (int k = 0; k < 4; ++k) {
    b2EdgeShape edge;
    edge.SetTwoSided(corners[k], corners[(k + 1) % 4]);
    walls->CreateFixture(&edge, 0.0f);
  }
  std::vector<b2Body*> bodies;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& r = scene.robots[i];
    b2CircleShape disk;
    disk.m_radius = static_cast<float>(models[i].radius_m);
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.fixedRotation = true;
    def.position.Set(static_cast<float>(r.start.x()), static_cast<float>(r.start.y()));
    b2Body* body = world.CreateBody(&def);
    b2FixtureDef fd;
    fd.shape = &disk;
    fd.density = 1.0f;
    fd.friction = 0.0f;
    body->CreateFixture(&fd);
    bodies.push_back(body);
  }
  const int steps = static_cast<int>(std::ceil(duration_s * params.physics_hz - 1e-9));
  const double step = 1.0 / params.physics_hz;
  for (int k = 0; k < steps; ++k) {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const b2Vec2 p = bodies[i]->GetPosition();
      Vec2 v = (scene.robots[i].goal - Vec2(p.x, p.y)) / step;
      const double v_max = models[i].v_max;
      if (v.norm() > v_max) v *= v_max / v.norm();
      bodies[i]->SetLinearVelocity(b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())));
    }
    world.Step(static_cast<float>(step), params.velocity_iterations, params.position_iterations);
  }
  return {wall_seconds() - t0, thread_cpu_seconds() - cpu0};
}

// 60 s simulated of `multinav scene random --robots N` (paper density, seed 1) with the default
// planner, safe preset and Box2D, as `multinav run --param time_limit_s=60` does it; each
// iteration also runs the bare-Box2D floor of the same N (untimed by the framework). Counters:
// real-time factor (60 s / wall), planning and physics CPU per robot over the run, the wall-time
// ratio to the floor, and the planning threads. The planner runs its own default strategy.
void run_60s(benchmark::State& state, const std::string& planner_name) {
  const int n = static_cast<int>(state.range(0));
  RandomSceneDef def;
  def.robots = n;
  def.arena_w = def.arena_h = 0.0;
  const Scene scene = random_scene(def, preset_params(Preset::safe));
  const std::unique_ptr<Planner> planner = make_planner(planner_name);
  // With the planner's declared defaults, as `multinav run` resolves them.
  Params params =
      resolve_params(scene, planner_preset_params(Preset::safe, *planner), "preset safe", "random");
  params.time_limit_s = 60.0;
  RunOptions options;
  options.threads = 0;  // all cores, as `multinav run` does
  options.strategy = planner->default_strategy();
  int threads = 1;
  double wall = 0.0, bare = 0.0, bare_cpu = 0.0, planning = 0.0, physics = 0.0;
  for (auto _ : state) {
    const double t0 = wall_seconds();
    const RunResult r = run_scene(scene, params, *planner, options);
    wall += wall_seconds() - t0;
    planning += r.planning_cpu_s;
    physics += r.physics_cpu_s;
    threads = r.threads;
    benchmark::DoNotOptimize(r.total_travel_time_s);
    state.PauseTiming();
    const auto [bare_wall_s, bare_cpu_s] = bare_box2d_seconds(scene, params, params.time_limit_s);
    bare += bare_wall_s;
    bare_cpu += bare_cpu_s;
    state.ResumeTiming();
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["rtf"] = params.time_limit_s * runs / wall;
  state.counters["plan_cpu_s"] = planning / runs;
  state.counters["phys_cpu_s"] = physics / runs;
  state.counters["plan_per_robot"] = benchmark::Counter(planning / runs / n);
  state.counters["phys_per_robot"] = benchmark::Counter(physics / runs / n);
  state.counters["wall_s"] = wall / runs;
  state.counters["bare_s"] = bare / runs;
  state.counters["x_bare"] = wall / bare;
  // CPU, robust on a loaded machine: the executor's physics against the floor's.
  state.counters["bare_cpu_s"] = bare_cpu / runs;
  state.counters["phys_x_bare_cpu"] = physics / bare_cpu;
  state.counters["threads"] = threads;
}
void BM_Run60s(benchmark::State& state) {
  run_60s(state, default_planner_name());
}
BENCHMARK(BM_Run60s)->Arg(100)->Arg(1000)->Arg(10000)->Iterations(1)->UseRealTime()->Unit(
    benchmark::kSecond);

// The same with multinav's orca planner alone (Strategy 1, its declared defaults: a decision for
// every robot every 0.2 s), next to the default coordination.
void BM_Run60sOrca(benchmark::State& state) {
  run_60s(state, "orca");
}
BENCHMARK(BM_Run60sOrca)
    ->Arg(100)
    ->Arg(1000)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// One imitation fitness evaluation of the shipped network over the default 200 training scenes.
void BM_TrainingFitness(benchmark::State& state) {
  static const ImitationSet set = build_imitation_set(TrainingOptions{}, 1);
  const NetworkFile file = parse_network_file(std::string(default_network_text()), "default");
  for (auto _ : state) benchmark::DoNotOptimize(imitation_fitness(file.net, set).fitness);
  state.counters["decisions"] = static_cast<double>(set.decisions.size());
}
BENCHMARK(BM_TrainingFitness)->Unit(benchmark::kMillisecond);

/// Console output as usual, plus the exponent k of cost ~ N^k per family with an N argument
/// (median of repetitions when there are any).
class FitReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name = run.run_name.function_name;
      const std::string& args = run.run_name.args;
      if (args.empty() || args.find_first_not_of("0123456789") != std::string::npos) continue;
      Series& s = series_[name];
      if (median && !s.from_median) s = Series{{}, true};
      if (!median && s.from_median) continue;
      s.points[std::stod(args)] = run.GetAdjustedCPUTime();  // last run of a size wins
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const auto& [name, all] : series_) {
      // Over every N, and from N = 100 on (8 robots rarely conflict: it is not the trend).
      fit(name, all.points);
      std::map<double, double> large;
      for (const auto& [n, t] : all.points) {
        if (n >= 100) large[n] = t;
      }
      if (large.size() != all.points.size()) fit(name, large);
    }
  }

 private:
  static void fit(const std::string& name, const std::map<double, double>& points) {
    if (points.size() < 2) return;
    {
      const auto& s = points;
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (const auto& [n, t] : s) {
        const double x = std::log(n), y = std::log(t);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
      }
      const double m = static_cast<double>(s.size());
      const double k = (m * sxy - sx * sy) / (m * sxx - sx * sx);
      std::printf("%s: CPU time ~ N^%.3f (least squares on log-log over N =", name.c_str(), k);
      for (const auto& [n, t] : s) std::printf(" %.0f", n);
      std::printf(")\n");
    }
  }
  struct Series {
    std::map<double, double> points;
    bool from_median = false;
  };
  std::map<std::string, Series> series_;
};

}  // namespace
}  // namespace multinav

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  multinav::FitReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
