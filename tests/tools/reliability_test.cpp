// Issue 14, reliability second round: every case the red-team pass found, through the built
// `multinav` binary. Each failed at b7a3b03: runs past any budget (memory, report size, physics
// steps) started and ran out of memory; outputs overwrote inputs or each other; failed commands
// left some outputs; stale temporary files stayed; a NUL byte ended the scene parse; seeds were
// clamped; an unused --net was never read; empty output names were ignored; checkpoint values
// were not range-checked; compare ignored signals during a run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "process_util.hpp"

namespace multinav::test {
namespace {

const std::string kExe = MULTINAV_EXE;
const std::string kSource = MULTINAV_SOURCE_DIR;

#ifdef MULTINAV_SANITIZED
constexpr std::size_t kAddressLimit = 0;  // AddressSanitizer's shadow needs terabytes
#else
// A run the estimate lets through by mistake dies here quickly (std::bad_alloc, exit 3) instead
// of eating the machine's memory.
constexpr std::size_t kAddressLimit = std::size_t{1} << 30;
#endif

class Reliability : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = tmp_.path() / "work";
    cap_ = tmp_.path() / "capture";
    fs::create_directories(work_);
    fs::create_directories(cap_);
  }

  std::string work(const std::string& name) const { return (work_ / name).string(); }
  std::string input(const std::string& name, const std::string& text) const {
    write_all(work_ / name, text);
    return work(name);
  }

  ProcessResult run(std::vector<std::string> args, ProcessOptions options = {}) {
    args.insert(args.begin(), kExe);
    options.cwd = work_.string();
    return run_process(args, cap_, options);
  }

  /// Exit 2, one "multinav: error:" line with every fragment, and the folder unchanged.
  void expect_rejected(const std::vector<std::string>& args,
                       const std::vector<std::string>& fragments, ProcessOptions options = {}) {
    std::string cmd;
    for (const std::string& a : args) cmd += " " + a;
    SCOPED_TRACE("multinav" + cmd);
    const auto before = snapshot(work_);
    const ProcessResult r = run(args, options);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.rfind("multinav: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& f : fragments) {
      EXPECT_NE(r.err.find(f), std::string::npos) << "missing \"" << f << "\" in: " << r.err;
    }
    EXPECT_EQ(snapshot(work_), before) << "the working folder changed";
  }

  /// Rejected by the argument parser (a validator): exit 2, the fragment, nothing written.
  void expect_usage_error(const std::vector<std::string>& args, const std::string& fragment) {
    std::string cmd;
    for (const std::string& a : args) cmd += " " + a;
    SCOPED_TRACE("multinav" + cmd);
    const auto before = snapshot(work_);
    const ProcessResult r = run(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(work_), before);
  }

  /// Robots (2, or a 10 x 10 grid of 100) that can barely move: every run lasts until the time
  /// limit.
  std::string slow_scene(const std::string& name, double time_limit_s, double physics_hz,
                         int robots = 2) const {
    nlohmann::json list = nlohmann::json::array();
    for (int k = 0; k < robots; ++k) {
      const double x = robots == 2 ? 3.0 : 1.0 + 1.8 * (k % 10);
      const double y = robots == 2 ? 5.0 + 10.0 * k : 1.0 + 1.8 * (k / 10);
      const double gx = robots == 2 ? 16.0 : x + 0.5;
      list.push_back({{"id", k + 1}, {"start", {x, y}}, {"goal", {gx, y}}});
    }
    nlohmann::json s = {{"name", "slow"},
                        {"arena", {19.95, 19.95}},
                        {"params",
                         {{"time_limit_s", time_limit_s},
                          {"physics_hz", physics_hz},
                          {"v_max", 1e-9},
                          {"approach_min_speed", 1e-9}}},
                        {"robots", list}};
    return input(name, s.dump());
  }

  /// `robots` parked robots of radius 0.01 m, 0.025 m apart, d_min 0.03 m (valid): every robot is
  /// in every other's neighbour list.
  std::string dense_scene(const std::string& name, int robots) const {
    nlohmann::json list = nlohmann::json::array();
    const int side = 448;
    for (int k = 0; k < robots; ++k) {
      const double x = 0.5 + 0.025 * (k % side), y = 0.5 + 0.025 * (k / side);
      list.push_back({{"id", k + 1}, {"start", {x, y}}, {"goal", {x, y}}});
    }
    nlohmann::json s = {{"name", "dense"},
                        {"arena", {12.5, 12.5}},
                        {"params", {{"radius_m", 0.01}, {"d_min_m", 0.03}, {"time_limit_s", 2}}},
                        {"robots", list}};
    return input(name, s.dump());
  }

  ProcessTempDir tmp_;
  fs::path work_, cap_;
};

ProcessOptions limited() {
  ProcessOptions o;
  o.address_space_limit = kAddressLimit;
  return o;
}

// Item 2: 200000 robots 0.025 m apart: every robot is every other's neighbour (4e10 entries). The
// estimate refuses it before the run, naming the override; it used to grow to 17 GB.
TEST_F(Reliability, DenseSceneRefusedByTheMemoryEstimate) {
  const std::string scene = dense_scene("dense.json", 200000);
  const ProcessResult check = run({"scene", "check", scene});
  EXPECT_EQ(check.status, 0) << check.err;  // a valid scene
  expect_rejected({"run", scene, "--report", work("r.json")},
                  {"dense.json", "neighbour-list entries", "--max-memory"}, limited());
}

// Item 4: a valid 2-robot scene whose report would be 576 MB, and one of 1e9 physics steps.
TEST_F(Reliability, UnboundedRunsRefusedBeforeTheyStart) {
  const std::string issue = slow_scene("issue.json", 1e6, 10);
  expect_rejected({"run", issue, "--path-every", "0.01", "--report", work("r.json")},
                  {"issue.json", "--max-steps"}, limited());
  const std::string big = slow_scene("big.json", 5e5, 10);
  expect_rejected({"run", big, "--path-every", "0.01", "--report", work("r.json")},
                  {"big.json", "path samples", "--path-every"}, limited());
  // Without a report the paths still cost memory.
  expect_rejected({"run", big, "--path-every", "0.01"}, {"path samples", "--max-memory"},
                  limited());
  // (100 robots: a run let through fills the 1 GB limit in seconds.)
  const std::string fast = slow_scene("fast.json", 1e6, 1000, 100);
  expect_rejected({"run", fast, "--analytic", "--path-every", "0.01"},
                  {"physics steps", "--max-steps"}, limited());
  // The budgets are overrides, not walls: a tiny one refuses the default scene, and says so.
  expect_rejected({"run", "crossing", "--max-memory", "1M"}, {"--max-memory"});
  expect_rejected({"run", "crossing", "--max-steps", "100"}, {"--max-steps"});
  expect_usage_error({"run", "crossing", "--max-memory", "lots"}, "byte count");
  const ProcessResult ok = run({"run", "crossing", "--analytic", "--quiet", "--max-memory", "8G"});
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// Item 5: SIGTERM during one long run of compare ends it within a second or so (the stop flag is
// polled every interval), exit 143, nothing written. It used to run on for over 60 s.
TEST_F(Reliability, CompareStopsInTheMiddleOfALongRun) {
  const std::string scene = slow_scene("long.json", 150000, 60);
  const std::vector<std::string> args = {kExe,       "compare",     scene, "--planners",
                                         "straight", "--threads",   "1",   "--quiet",
                                         "--out",    work("out.md")};
  ProcessOptions options;
  options.cwd = work_.string();
  const pid_t pid = spawn(args, (cap_ / "out.txt").string(), (cap_ / "err.txt").string(), options);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int wstatus = 0;
  ASSERT_EQ(::waitpid(pid, &wstatus, WNOHANG), 0) << "compare ended before the signal";
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  const int status = wait_status(pid);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(status, 143) << read_all(cap_ / "err.txt");
  EXPECT_LT(waited, 5.0);
  EXPECT_FALSE(fs::exists(work_ / "out.md"));
}

// Item 6: an output that fails after the run (too many frames, a full disk) leaves none of the
// others behind.
TEST_F(Reliability, FailedOutputLeavesNoOtherOutput) {
  const std::string scene = slow_scene("s.json", 500, 60);
  fs::create_directories(work_ / "fr");
  const auto before = snapshot(work_);
  ProcessResult r = run({"run", scene, "--analytic", "--quiet", "--report", work("r.json"),
                         "--frames", work("fr"), "--fps", "240"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("100000 frames"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(work_), before);

  // A full disk (a file-size limit): the plot cannot be written, so the report is not either.
  ProcessOptions full;
  full.file_size_limit = 64 * 1024;
  r = run({"run", "crossing", "--analytic", "--quiet", "--report", work("r.json"), "--plot",
           work("p.png")},
          full);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("p.png"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(work_), before);
  // The same on `render`: no frame is left of a sequence that could not be finished.
  r = run({"run", "crossing", "--analytic", "--quiet", "--report", work("r.json")});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto with_report = snapshot(work_);
  full.file_size_limit = 1024;  // the first frame (1024 px) does not fit
  r = run(
      {"render", work("r.json"), "--frames", work("fr"), "--size", "256", "--plot", work("p.png")},
      full);
  EXPECT_EQ(r.status, 2) << r.err;
  // (The frame folder's own modification time changes: a temporary folder came and went in it.)
  EXPECT_TRUE(fs::is_empty(work_ / "fr"));
  EXPECT_FALSE(fs::exists(work_ / "p.png"));
  EXPECT_EQ(snapshot(work_).at("r.json"), with_report.at("r.json"));
  EXPECT_EQ(snapshot(work_).size(), with_report.size());
}

// Item 7: no output may replace an input or another output.
TEST_F(Reliability, OutputsNeverOverwriteInputsOrEachOther) {
  const std::string scene = input("s.json", read_all(kSource + "/scenes/library/crossing.json"));
  expect_rejected({"run", scene, "--report", scene}, {"s.json", "--report", "input scene"});
  expect_rejected({"run", scene, "--report", "./s.json"}, {"input scene"});
  expect_rejected({"run", "crossing", "--report", work("x"), "--plot", work("x")},
                  {"both --report and --plot"});
  expect_rejected({"compare", scene, "--planners", "straight", "--out", scene}, {"input scene"});
  const std::string net = input("net.json", read_all(kSource + "/planners/networks/default.json"));
  expect_rejected({"run", "crossing", "--net", net, "--report", net}, {"input --net"});
  ASSERT_EQ(run({"run", "crossing", "--analytic", "--quiet", "--report", work("r.json")}).status,
            0);
  expect_rejected({"render", work("r.json"), "--plot", work("r.json")}, {"input report"});
  expect_rejected({"render", work("r.json"), "--plot", work("a"), "--svg", work("a")},
                  {"both --plot and --svg"});
  expect_rejected({"train", "--out", work("n.json"), "--curve", work("n.json")},
                  {"both --out and --curve"});
}

// Item 8: stale temporary files of this program's outputs (PATH.tmp.PID.N of a process that is
// gone, e.g. after a SIGKILL) are removed on start-up and on resume; nothing else is touched.
TEST_F(Reliability, StaleTemporaryFilesAreSwept) {
  // PIDs above the kernel's limit (at most 4194304) belong to no process.
  write_all(work_ / "r.json.tmp.99999999.0", "stale");
  write_all(work_ / "r.json.tmp.99999999.17", "stale");
  write_all(work_ / "other.json.tmp.99999999.0", "not ours to remove");
  write_all(work_ / "r.json.tmp.99999999.x", "not our pattern");
  write_all(work_ / ("r.json.tmp." + std::to_string(::getpid()) + ".0"), "a live process's");
  ProcessResult r = run({"run", "crossing", "--analytic", "--quiet", "--report", work("r.json")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "r.json.tmp.99999999.0"));
  EXPECT_FALSE(fs::exists(work_ / "r.json.tmp.99999999.17"));
  EXPECT_TRUE(fs::exists(work_ / "other.json.tmp.99999999.0"));
  EXPECT_TRUE(fs::exists(work_ / "r.json.tmp.99999999.x"));
  EXPECT_TRUE(fs::exists(work_ / ("r.json.tmp." + std::to_string(::getpid()) + ".0")));

  // train --resume sweeps its checkpoint's, network's and curve's leftovers.
  r = run({"train", "--population", "4", "--generations", "2", "--scenes", "1", "--robots", "2",
           "--threads", "1", "--quiet", "--checkpoint", work("ck.json"), "--curve", work("c.csv"),
           "--out", work("n.json")});
  ASSERT_EQ(r.status, 0) << r.err;
  write_all(work_ / "ck.json.tmp.99999999.3", "stale");
  write_all(work_ / "n.json.tmp.99999999.4", "stale");
  write_all(work_ / "c.csv.tmp.99999999.5", "stale");
  r = run({"train", "--resume", work("ck.json"), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "ck.json.tmp.99999999.3"));
  EXPECT_FALSE(fs::exists(work_ / "n.json.tmp.99999999.4"));
  EXPECT_FALSE(fs::exists(work_ / "c.csv.tmp.99999999.5"));
}

// Item 9: a NUL byte does not end the file: what follows it is not silently ignored.
TEST_F(Reliability, NulByteIsRejected) {
  const std::string text = read_all(kSource + "/scenes/library/crossing.json");
  const std::string scene = input("nul.json", text + std::string(1, '\0') + "GARBAGE");
  expect_rejected({"scene", "check", scene}, {"nul.json", "NUL byte"});
  expect_rejected({"run", scene}, {"nul.json", "NUL byte"});
  const std::string net = read_all(kSource + "/planners/networks/default.json");
  const std::string bad_net = input("net.json", net + std::string(1, '\0') + "x");
  expect_rejected({"run", "crossing", "--planner", "nn", "--net", bad_net}, {"NUL byte"});
}

// Item 11: a seed outside [0, 2^64 - 1] or not an integer is an error, not 2^64 - 1.
TEST_F(Reliability, SeedsAreNotClamped) {
  for (const char* seed : {"-1", "18446744073709551616", "1e23", "1.5", "0x10", ""}) {
    expect_usage_error({"scene", "random", "--robots", "4", "--seed", seed}, "seed");
    expect_usage_error({"compare", "--random", "1", "--seed", seed}, "seed");
    expect_usage_error({"train", "--seed", seed}, "seed");
  }
  const ProcessResult r =
      run({"scene", "random", "--robots", "4", "--seed", "18446744073709551615"});
  EXPECT_EQ(r.status, 0) << r.err;
}

// Item 12: a corrupt --net is an error even when no nn planner would read it.
TEST_F(Reliability, UnusedNetworkIsStillChecked) {
  const std::string bad = input("bad.json", "{\"format\": \"nope\"}");
  expect_rejected({"run", "crossing", "--planner", "pfm", "--net", bad}, {"bad.json"});
  expect_rejected({"compare", "crossing", "--planners", "pfm", "--net", bad}, {"bad.json"});
}

// Item 13: an empty output name is a mistake, not "no output".
TEST_F(Reliability, EmptyOutputNamesAreRejected) {
  for (const char* opt : {"--report", "--plot", "--svg", "--frames", "--net"}) {
    expect_usage_error({"run", "crossing", opt, ""}, "empty file name");
  }
  expect_usage_error({"compare", "crossing", "--out", ""}, "empty file name");
  expect_usage_error({"train", "--out", ""}, "empty file name");
  expect_usage_error({"scene", "show", "crossing", "--out", ""}, "empty file name");
}

// Item 14: checkpoint values are range-checked and consistent, unknown keys are rejected.
// compare estimates each run too (without paths): the neighbour lists of 20000 robots packed
// 0.025 m apart need about 6 GiB.
TEST_F(Reliability, CompareRefusesAScenePastTheBudget) {
  const std::string dense = dense_scene("dense.json", 20000);
  expect_rejected({"compare", dense, "--planners", "straight", "--threads", "1"},
                  {"dense.json", "neighbour-list entries", "--max-memory"}, limited());
}

// Item 15: a lone robot with dt_s 120 moved only during the first horizon_s (8 s) of every
// interval, because its plan segment spanned horizon_s and the executor held the end position for
// the rest of dT (640 s, not arrived, for a 54 s line; 102 s at dt_s 16). Plans now run for
// max(horizon_s, dt_s), and the approach point is found before the arena check.
TEST_F(Reliability, LongIntervalDoesNotStallALoneRobot) {
  const std::string scene = input("lone.json",
                                  R"({"name": "lone", "arena": [19.95, 19.95],
                "robots": [{"id": 1, "start": [2, 10], "goal": [17, 10]}]})");
  for (const char* dt : {"2", "16", "120"}) {
    SCOPED_TRACE(std::string("dt_s ") + dt);
    const ProcessResult r = run({"run", scene, "--planner", "straight", "--quiet", "--param",
                                 std::string("dt_s=") + dt, "--report", work("r.json")});
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(read_all(work_ / "r.json"));
    const nlohmann::json& robot = report["robots"][0];
    EXPECT_LT(robot["travel_time_s"].get<double>(),
              1.5 * robot["straight_line_time_s"].get<double>());
  }
}

// Property: any report `run` writes renders (PNG, SVG, frames) or is refused with exit 2 and
// nothing written; never a crash or an internal error.
TEST_F(Reliability, EveryReportRunWritesRendersOrIsRefused) {
  const std::vector<std::vector<std::string>> runs = {
      {"crossing"},
      {"head-on", "--path-every", "0"},
      {"circle-8", "--param", "dt_s=16", "--path-every", "0.5"},
      {"paper-1", "--analytic", "--path-every", "0.01"},
      {"default", "--planner", "straight", "--param", "time_limit_s=5"}};
  fs::create_directories(work_ / "fr");
  for (const auto& extra : runs) {
    std::vector<std::string> args = {"run"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--quiet", "--report", work("r.json")});
    SCOPED_TRACE(extra.front());
    const ProcessResult r = run(args);
    ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
    fs::remove_all(work_ / "fr");
    fs::create_directories(work_ / "fr");
    const auto before = snapshot(work_);
    const ProcessResult d =
        run({"render", work("r.json"), "--plot", work("p.png"), "--svg", work("p.svg"), "--frames",
             work("fr"), "--fps", "0.5", "--size", "64"});
    if (d.status == 0) {
      EXPECT_TRUE(fs::exists(work_ / "p.png"));
      EXPECT_TRUE(fs::exists(work_ / "p.svg"));
      EXPECT_FALSE(fs::is_empty(work_ / "fr"));
    } else {
      EXPECT_EQ(d.status, 2) << d.err;
      EXPECT_EQ(snapshot(work_).size(), before.size()) << d.err;
    }
    fs::remove(work_ / "p.png");
    fs::remove(work_ / "p.svg");
  }
}

TEST_F(Reliability, CheckpointValuesAreChecked) {
  ProcessResult r =
      run({"train", "--population", "4", "--generations", "3", "--scenes", "1", "--robots", "8",
           "--threads", "1", "--quiet", "--checkpoint", work("ck.json"), "--out", work("n.json")});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json good = nlohmann::json::parse(read_all(work_ / "ck.json"));
  fs::remove(work_ / "n.json");
  auto resume_with = [&](const std::string& name, const nlohmann::json& ck,
                         const std::vector<std::string>& fragments) {
    const std::string path = input(name, ck.dump());
    expect_rejected(
        {"train", "--resume", path, "--out", work("out.json"), "--checkpoint", work("ck2.json")},
        fragments);
  };
  nlohmann::json ck = good;
  ck["ga"]["best_fitness"] = 0;
  resume_with("best0.json", ck, {"ga.best_fitness"});
  ck = good;
  ck["ga"]["fitness"][0] = -1e308;
  resume_with("neg.json", ck, {"ga.fitness[0]", ">= 0"});
  ck = good;
  ck["ga"]["fitness"][1] = ck["ga"]["fitness"][1].get<double>() + 1.0;
  resume_with("mean.json", ck, {"ga.curve"});
  ck = good;
  ck["extra"] = 1;
  resume_with("extra.json", ck, {"extra", "unknown key"});
  ck = good;
  ck["options"]["colour"] = "red";
  resume_with("opt.json", ck, {"options: unknown key \"colour\""});
  ck = good;
  ck["ga"]["note"] = "x";
  resume_with("ga.json", ck, {"ga: unknown key \"note\""});
  // The unmodified checkpoint still resumes.
  r = run(
      {"train", "--resume", input("ok.json", good.dump()), "--out", work("n2.json"), "--quiet"});
  EXPECT_EQ(r.status, 0) << r.err;
}

// Issue 29, the third round: every check is made for what a file is, before any work, by the one
// admission (tools/admission.hpp) that every command uses.
class Admission : public Reliability {
 protected:
  /// A report of head-on (analytic), written by `run`.
  std::string report(const std::string& name) {
    const ProcessResult r =
        run({"run", "head-on", "--analytic", "--quiet", "--report", work(name)});
    EXPECT_TRUE(r.status == 0 || r.status == 1) << r.err;
    EXPECT_TRUE(fs::exists(work_ / name)) << r.err;
    return work(name);
  }
  std::string edited_report(const std::string& name,
                            const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = nlohmann::json::parse(read_all(report("base.json")));
    fs::remove(work_ / "base.json");
    edit(j);
    return input(name, j.dump());
  }
};

// Fault 1: `view --out` onto its own report exited 0 and replaced the report with the page.
TEST_F(Admission, ViewRefusesToReplaceItsReport) {
  const std::string r = report("r.json");
  expect_rejected({"view", r, "--out", r}, {"r.json", "--out", "input report"});
  expect_rejected({"view", r, "--out", "./r.json"}, {"input report"});
}

// Fault 6: a heading of 1e17 deg or a time of 1e300 s was accepted; the viewer's integers
// overflowed (every later heading -1.8e17 deg). Readers refuse what their consumers cannot hold.
TEST_F(Admission, ReportReadersRefuseNumbersBeyondTheirRange) {
  const std::string heading =
      edited_report("h.json", [](nlohmann::json& j) { j["robots"][0]["path"][3][3] = 1e17; });
  expect_rejected({"view", heading, "--out", work("v.html")},
                  {"h.json", "robots[0].path[3][3]", "deg is out of range"});
  expect_rejected({"render", heading, "--plot", work("p.png")}, {"robots[0].path[3][3]"});
  const std::string time =
      edited_report("t.json", [](nlohmann::json& j) { j["robots"][0]["path"].back()[0] = 1e300; });
  expect_rejected({"view", time, "--out", work("v.html")},
                  {"t.json", "robots[0].path", "s is out of range"});
  const std::string contact = edited_report("c.json", [](nlohmann::json& j) {
    j["contacts"] = {{{"t", 1e300}, {"a", 1}, {"b", 2}, {"point", {1, 1}}}};
  });
  expect_rejected({"view", contact, "--out", work("v.html")}, {"contacts[0].t"});
}

// Fault 7: `--report` onto a FIFO (or a device) exited 0 and replaced it with a regular file.
TEST_F(Admission, SpecialFilesAreNotReplaced) {
  const std::string fifo = work("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  expect_rejected({"run", "head-on", "--analytic", "--quiet", "--report", fifo},
                  {"fifo", "a FIFO, not a regular file"});
  const std::string r = report("r.json");
  expect_rejected({"view", r, "--out", fifo}, {"a FIFO"});
  expect_rejected({"render", r, "--plot", fifo}, {"a FIFO"});
  expect_rejected({"scene", "show", "crossing", "--out", fifo}, {"a FIFO"});
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

// Fault 8: `render --frames DIR` never removed the stale DIR/frames.tmp.PID.N of a killed render.
TEST_F(Admission, RenderSweepsStaleFrameFolders) {
  const std::string r = report("r.json");
  fs::create_directories(work_ / "fr" / "frames.tmp.99999999.0");
  write_all(work_ / "fr" / "frames.tmp.99999999.0" / "frame_00000.png", "stale");
  fs::create_directories(work_ / "fr" / "keep.tmp.99999999.0");
  const ProcessResult res =
      run({"render", r, "--frames", work("fr"), "--fps", "1", "--size", "64"});
  ASSERT_EQ(res.status, 0) << res.err;
  EXPECT_FALSE(fs::exists(work_ / "fr" / "frames.tmp.99999999.0"));
  EXPECT_TRUE(fs::exists(work_ / "fr" / "keep.tmp.99999999.0"));  // not ours
  EXPECT_TRUE(fs::exists(work_ / "fr" / "frame_00000.png"));
}

// Fault 9: a name that fits only without its temporary suffix passed the checks; the run
// completed and only then failed "File name too long".
TEST_F(Admission, LongNamesAreRefusedBeforeTheRun) {
  for (const std::size_t length : {std::size_t{240}, std::size_t{255}}) {
    const std::string name = work(std::string(length - 5, 'r') + ".json");
    expect_rejected({"run", "head-on", "--analytic", "--quiet", "--report", name},
                    {"an output name may have at most", "temporary name"});
    const std::string r = report("r.json");
    expect_rejected({"view", r, "--out", name}, {"an output name may have at most"});
    fs::remove(r);
  }
  // The longest name admitted is written.
  const std::string longest = work(std::string(255 - 46 - 5, 'r') + ".json");
  const ProcessResult res = run({"run", "head-on", "--analytic", "--quiet", "--report", longest});
  EXPECT_TRUE(res.status == 0 || res.status == 1) << res.err;
  EXPECT_TRUE(fs::exists(longest));
}

// Fault 11: --max-steps -1, -2 or 2^64 were taken as "no budget" (wrapped into uint64).
TEST_F(Admission, MaxStepsIsACount) {
  for (const std::string bad : {"-1", "-2", "18446744073709551616", "1e9"}) {
    expect_usage_error({"run", "head-on", "--max-steps", bad}, "is not an integer in [0, ");
    expect_usage_error({"compare", "head-on", "--planners", "straight", "--max-steps", bad},
                       "is not an integer in [0, ");
  }
}

// Fault 13: `render --frames` into a new folder on a full disk exited 2 but left the folder.
TEST_F(Admission, FullDiskLeavesNoNewFrameFolder) {
  const std::string r = report("r.json");
  const auto before = snapshot(work_);
  ProcessOptions full;
  full.file_size_limit = 1024;  // the first frame does not fit
  const ProcessResult res =
      run({"render", r, "--frames", work("new-frames"), "--size", "256"}, full);
  EXPECT_EQ(res.status, 2) << res.err;
  EXPECT_FALSE(fs::exists(work_ / "new-frames"));
  EXPECT_EQ(snapshot(work_), before);
}

// The misleading messages of issue 29.
TEST_F(Admission, MessagesSayWhatIsWrong) {
  // A symlink loop is not "no such file".
  // (Outside the working folder, which the snapshot walks.)
  const std::string loop = (tmp_.path() / "loop.json").string();
  ASSERT_EQ(::symlink(loop.c_str(), loop.c_str()), 0);
  expect_rejected({"run", loop}, {"loop.json", "symbolic links"});
  // 1e999 is a number too large, not "a string".
  expect_rejected({"run", "head-on", "--param", "dt_s=1e999"},
                  {"dt_s=1e999", "not a finite number"});
  expect_rejected({"run", "head-on", "--param", "dt_s=nan"}, {"dt_s=nan", "not a finite number"});
  // An integer beyond 64 bits is out of range, not "non-integer".
  expect_rejected({"run", "head-on", "--param", "rounds=1000000000000000000000000000000"},
                  {"rounds", "out of range"});
  // A folder that cannot be written in, though access() says it can (/proc as root), is found
  // before the run, not after it.
  expect_rejected({"run", "head-on", "--analytic", "--quiet", "--report", "/proc/r.json"},
                  {"/proc/r.json", "not writable"});
  expect_rejected({"render", report("r.json"), "--plot", "/proc/p.png"}, {"not writable"});
}

// Frames written into a folder that holds a longer earlier sequence: the old tail frames go, so
// the folder holds one sequence.
TEST_F(Admission, FramesReplaceALongerEarlierSequence) {
  const std::string r = report("r.json");
  ASSERT_EQ(run({"render", r, "--frames", work("fr"), "--fps", "2", "--size", "64"}).status, 0);
  const auto count = [&] {
    return std::distance(fs::directory_iterator(work_ / "fr"), fs::directory_iterator());
  };
  const auto many = count();
  write_all(work_ / "fr" / "notes.txt", "the user's");
  ASSERT_EQ(run({"render", r, "--frames", work("fr"), "--fps", "1", "--size", "64"}).status, 0);
  EXPECT_LT(count(), many);
  EXPECT_TRUE(fs::exists(work_ / "fr" / "notes.txt"));
  const nlohmann::json j = nlohmann::json::parse(read_all(r));
  const auto frames = static_cast<long>(std::floor(j["end_time_s"].get<double>() * 1 + 1e-9)) + 1;
  EXPECT_EQ(count(), frames + 1);  // the new sequence and notes.txt
}

// Fault 12: the estimate left decisions out: ORCA on 400 dense robots for 100 s was estimated at
// 207 MiB, took 382 MB and wrote 240,195 decisions, and `--max-memory 250M` let it through.
TEST_F(Admission, EstimateCountsDecisions) {
  ProcessResult r = run({"scene", "random", "--robots", "400", "--seed", "1", "--arena", "90", "90",
                         "--out", work("dense.json")});
  ASSERT_EQ(r.status, 0) << r.err;
  expect_rejected({"run", work("dense.json"), "--planner", "orca", "--param", "time_limit_s=100",
                   "--max-memory", "250M", "--report", work("r.json")},
                  {"dense.json", "decisions", "--max-memory"}, limited());
}

}  // namespace
}  // namespace multinav::test
