#include "coordination/studies/experiment_ranks.hpp"

#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <type_traits>

namespace multinav {
namespace {

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_arithmetic_v<T>);
    out_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put(const Vec2& v) {
    put(v.x());
    put(v.y());
  }
  void count(std::size_t n) { put(static_cast<std::uint64_t>(n)); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  template <class T>
  void get(T& value) {
    static_assert(std::is_arithmetic_v<T>);
    if (in_.size() - at_ < sizeof value) fail();
    std::memcpy(&value, in_.data() + at_, sizeof value);
    at_ += sizeof value;
  }
  void get(Vec2& v) {
    double x = 0.0, y = 0.0;
    get(x);
    get(y);
    v = Vec2(x, y);
  }
  std::size_t count(std::size_t item_bytes) {
    std::uint64_t n = 0;
    get(n);
    if (n > (in_.size() - at_) / item_bytes) fail();
    return static_cast<std::size_t>(n);
  }
  void finish() const {
    if (at_ != in_.size()) fail();
  }

 private:
  [[noreturn]] static void fail() {
    throw std::logic_error("decode_job_result: the bytes are not an encoded job result");
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

// `io` (a ByteWriter's put or a ByteReader's get) applied to each value in turn: one list of a
// record's members serves both directions.
template <class Io, class... Member>
void each(Io&& io, Member&... member) {
  (io(member), ...);
}

// Every scalar member of JobResult, in one order for both directions.
template <class Io, class Result>
void each_scalar(Io&& io, Result& r) {
  each(io, r.job.scene, r.job.planner, r.job.strategy, r.job.preset);
  auto& run = r.run;
  each(io, run.robot_contacts, run.wall_contacts, run.collision_free, run.all_reached,
       run.total_travel_time_s, run.straight_line_time_sum_s, run.min_clearance_m,
       run.max_tracking_error_m, run.closest.t, run.closest.a, run.closest.b, run.closest.distance,
       run.closest.point, run.end_time_s, run.intervals_run, run.planner_calls, run.planning_cpu_s,
       run.physics_cpu_s, run.threads, run.stopped);
}

template <class Io, class Robot>
void each_robot_scalar(Io&& io, Robot& robot) {
  each(io, robot.id, robot.reached, robot.travel_time_s, robot.straight_line_time_s,
       robot.intervals, robot.t_rem_s, robot.violations, robot.model.radius_m, robot.model.v_max,
       robot.model.a_min, robot.model.a_max, robot.model.b_max);
}

template <class Io, class Contact>
void each_contact_scalar(Io&& io, Contact& c) {
  each(io, c.t, c.a, c.b, c.point);
}

template <class Io, class Sample>
void each_sample_scalar(Io&& io, Sample& p) {
  each(io, p.t, p.x, p.y, p.heading_deg);
}

/// Bytes of one robot, path sample and contact as encoded: the bound a count is checked against.
constexpr std::size_t kMinItemBytes = 4;

}  // namespace

std::string encode_job_result(const JobResult& result) {
  if (!result.run.decisions.empty()) {
    throw std::logic_error("encode_job_result: a job result carries no decisions");
  }
  ByteWriter w;
  auto put = [&](const auto& v) { w.put(v); };
  each_scalar(put, result);
  w.count(result.run.robots.size());
  for (const RobotResult& robot : result.run.robots) {
    each_robot_scalar(put, robot);
    w.count(robot.path.size());
    for (const PathSample& p : robot.path) each_sample_scalar(put, p);
  }
  w.count(result.run.contacts.size());
  for (const ContactEvent& c : result.run.contacts) each_contact_scalar(put, c);
  return w.take();
}

JobResult decode_job_result(std::string_view bytes) {
  ByteReader r(bytes);
  JobResult out;
  auto get = [&](auto& v) { r.get(v); };
  each_scalar(get, out);
  out.run.robots.resize(r.count(kMinItemBytes));
  for (RobotResult& robot : out.run.robots) {
    each_robot_scalar(get, robot);
    robot.path.resize(r.count(kMinItemBytes));
    for (PathSample& p : robot.path) each_sample_scalar(get, p);
  }
  out.run.contacts.resize(r.count(kMinItemBytes));
  for (ContactEvent& c : out.run.contacts) each_contact_scalar(get, c);
  r.finish();
  return out;
}

}  // namespace multinav

namespace multinav {

ExperimentRun run_experiment_shared(const ExperimentSpec& spec, int threads, RankGroup& group,
                                    const ExperimentProgress& progress,
                                    const ExperimentStop& stop) {
  if (group.size() == 1) return run_experiment(spec, threads, progress, stop);
  if (threads < 1 || threads > 256) throw std::invalid_argument("threads must be in [1, 256]");
  check_experiment(spec);
  const std::vector<std::unique_ptr<Planner>> planners = make_experiment_planners(spec);
  const std::vector<ExperimentJob> jobs = experiment_jobs(spec);
  const int total = static_cast<int>(jobs.size());
  std::mutex mutex;  // guards the progress count and calls
  int handed_out = 0;
  const SharedRun shared = group.share(
      total, threads,
      [&](int i) -> std::optional<std::string> {
        if (progress && group.leader()) {
          std::lock_guard<std::mutex> lock(mutex);
          // Indices are drawn in increasing order: i + 1 jobs have been handed out.
          handed_out = std::max(handed_out, i + 1);
          progress(handed_out, total);
        }
        // A stop request also ends the runs in progress, at their next interval.
        const JobResult result =
            run_experiment_job(spec, planners, jobs[i], [&] { return stop && stop(); });
        if (result.run.stopped) return std::nullopt;
        return encode_job_result(result);
      },
      false, [&] { return stop && stop() ? 1 : 0; });
  // The last index may have gone to another rank: the hand-out is complete here.
  if (progress && group.leader() && !shared.stopped() && handed_out < total) {
    progress(total, total);
  }
  ExperimentRun run;
  if (shared.stopped()) {
    run.done = handed_out;  // on rank 0: the runs handed out when the stop came
    return run;
  }
  run.complete = true;
  run.done = total;
  run.results.reserve(shared.payloads.size());
  for (const std::string& bytes : shared.payloads) run.results.push_back(decode_job_result(bytes));
  return run;
}

}  // namespace multinav
