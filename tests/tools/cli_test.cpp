// End-to-end: bad input everywhere it enters the `multinav` binary (command-line values, scene,
// network, checkpoint, report and CSV files, output locations, huge and deeply nested files). Each
// must give one clear message naming the file or option and what is allowed, exit status 2, and
// leave the working folder exactly as it was (no output created or changed).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process_util.hpp"
#include "render/report_csv.hpp"
#include "scenes/foundation/version.hpp"

namespace multinav::test {
namespace {

const std::string kExe = MULTINAV_EXE;
const std::string kSource = MULTINAV_SOURCE_DIR;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    in_ = tmp_.path() / "in";
    work_ = tmp_.path() / "work";
    cap_ = tmp_.path() / "capture";
    fs::create_directories(in_);
    fs::create_directories(work_ / "folder");
    fs::create_directories(cap_);
    // An existing output that a failed command must leave untouched.
    write_all(work_ / "keep.json", "previous content\n");
  }

  std::string in(const std::string& name) const { return (in_ / name).string(); }
  std::string work(const std::string& name) const { return (work_ / name).string(); }

  /// Writes `text` as input file `name`; returns its path.
  std::string input(const std::string& name, const std::string& text) const {
    write_all(in_ / name, text);
    return in(name);
  }

  ProcessResult run(std::vector<std::string> args, const ProcessOptions& extra = {}) {
    args.insert(args.begin(), kExe);
    ProcessOptions options = extra;
    options.cwd = work_.string();
    return run_process(args, cap_, options);
  }

  /// The command must fail with status 2, print one "multinav: error:" line containing every
  /// fragment, and change nothing in the working folder.
  void expect_rejected(const std::vector<std::string>& args,
                       const std::vector<std::string>& fragments,
                       const ProcessOptions& extra = {}) {
    std::string cmd;
    for (const std::string& a : args) cmd += " " + a;
    SCOPED_TRACE("multinav" + cmd);
    const auto before = snapshot(work_);
    const ProcessResult r = run(args, extra);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.rfind("multinav: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line expected:\n" << r.err;
    for (const std::string& f : fragments) {
      EXPECT_NE(r.err.find(f), std::string::npos) << "missing \"" << f << "\" in: " << r.err;
    }
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(snapshot(work_), before) << "the working folder changed";
  }

  /// Command-line syntax errors reported by the argument parser: status 2, the option named,
  /// nothing written.
  void expect_usage_error(const std::vector<std::string>& args, const std::string& fragment) {
    const auto before = snapshot(work_);
    const ProcessResult r = run(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(work_), before);
  }

  std::string crossing() const { return read_all(kSource + "/scenes/library/crossing.json"); }
  std::string network() const { return read_all(kSource + "/planners/networks/default.json"); }

  ProcessTempDir tmp_;
  fs::path in_, work_, cap_;
};

// The harness itself: a valid command does write, so the "nothing changed" checks can fail.
TEST_F(Cli, ValidCommandWritesItsOutput) {
  const auto before = snapshot(work_);
  const ProcessResult r = run({"scene", "show", "crossing", "--out", work("crossing.json")});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(snapshot(work_), before);
  EXPECT_TRUE(fs::exists(work_ / "crossing.json"));
  // No temporary file left next to it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(work_)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 2);
}

TEST_F(Cli, CommandLineValues) {
  const std::string report = work("keep.json");
  expect_rejected({"run", "crossing", "--planner", "bogus", "--report", report},
                  {"unknown planner 'bogus'", "available: nn, pfm"});
  expect_rejected({"run", "crossing", "--param", "dt_s=0", "--report", report},
                  {"--param dt_s", "0.0 is out of range", "[0.1, 120]"});
  expect_rejected({"run", "crossing", "--param", "dt_s=-1"}, {"dt_s", "[0.1, 120]"});
  expect_rejected({"run", "crossing", "--param", "nosuch=1"}, {"unknown parameter \"nosuch\""});
  expect_rejected({"run", "crossing", "--param", "dt_s"}, {"expected NAME=VALUE"});
  expect_rejected({"run", "crossing", "--param", "d_min_m=0.5"},
                  {"d_min_m (0.5) must exceed 2 * radius_m"});
  expect_rejected({"run", "crossing", "--strategy", "3"}, {"--strategy 3", "1, 2"});
  expect_rejected({"run", "crossing", "--preset", "fast"}, {"--preset fast", "safe, paper"});
  expect_rejected({"run", "crossing", "--path-every", "-1"}, {"--path-every", "[0, 0.5]"});
  expect_rejected({"run", "no-such-scene"}, {"no-such-scene", "not a built-in scene", "crossing"});
  expect_rejected({"scene", "random", "--robots", "-5"}, {"--robots -5", "[1, 200000]"});
  expect_rejected({"scene", "random", "--robots", "0", "--out", work("s.json")}, {"[1, 200000]"});
  expect_rejected({"scene", "random", "--robots", "20000000"}, {"[1, 200000]"});
  expect_rejected({"scene", "random", "--arena", "0", "10"}, {"--arena", "(0, 1e6]"});
  expect_rejected({"scene", "random", "--spacing", "0.9", "--out", work("s.json")},
                  {"--spacing: 0.9 m is less than 2 * radius_m = 1.0 m"});
  expect_rejected({"scene", "random", "--density", "-0.1"}, {"--density", "positive"});
  expect_rejected({"scene", "random", "--robots", "200", "--density", "0.3", "--spacing", "1.6"},
                  {"200 starts at least 1.6 m apart", "too dense"});
  expect_usage_error({"scene", "random", "--density", "0.1", "--arena", "20", "20"}, "--arena");
  expect_rejected({"scene", "random", "--radius-range", "0.8", "0.3"},
                  {"--radius-range: the range [0.8, 0.3] is empty"});
  expect_rejected({"scene", "random", "--speed-range", "0.05", "0.3"},
                  {"--speed-range: 0.05", "approach_min_speed"});
  expect_rejected({"scene", "random", "--accel-range", "0.01", "11"}, {"--accel-range: 11"});
  expect_rejected({"scene", "swap", "--robots", "1"}, {"--robots 1", "[2, 200000]"});
  expect_rejected({"scene", "flows", "--spacing", "0.5", "--out", work("s.json")},
                  {"--spacing: 0.5 m is less than 2 * radius_m"});
  expect_rejected({"scene", "antipodal", "--spacing", "6e5"}, {"arena", "(0, 1e6]"});
  expect_rejected({"scene", "circle", "--robots", "1"}, {"--robots 1", "[2, 200000]"});
  expect_rejected({"scene", "show", "nosuch"}, {"nosuch"});
  expect_rejected({"train", "--population", "-1"}, {"population", "[2, 100000]"});
  expect_rejected({"train", "--threads", "-3"}, {"--threads", "[0, 256]"});
  expect_rejected({"train", "--fitness", "speed"},
                  {"--fitness: \"speed\" is not one of imitation, travel-time"});
  expect_rejected({"train", "--seed", "-2"}, {"--seed", "unsigned integer"});
  expect_rejected({"train", "--weights", "0..1", "--signed-weights"}, {"--signed-weights"});
  expect_rejected({"train", "--mutation", "2"}, {"mutation", "[0, 1]"});
  expect_rejected({"render", in("r.json"), "--size", "10", "--plot", work("p.png")},
                  {"10", "[64, 8192]"});
  expect_rejected({"render", in("r.json"), "--fps", "0", "--frames", work("folder")},
                  {"fps 0", "(0, 240]"});
  expect_rejected({"render", in("r.json")}, {"nothing to do"});

  expect_usage_error({"run", "crossing", "--strategy", "abc"}, "--strategy");
  expect_usage_error({"run", "crossing", "--no-such-option"}, "--no-such-option");
  expect_usage_error({"scene", "random", "--robots", "1e99"}, "--robots");
  expect_usage_error({}, "subcommand");
}

// Issue 28: --version prints the one version definition; a mistyped command or option is named
// with the closest known one, exit 2, nothing written.
TEST_F(Cli, VersionAndSuggestions) {
  const ProcessResult version = run({"--version"});
  EXPECT_EQ(version.status, 0) << version.err;
  EXPECT_EQ(version.out, "multinav " + std::string(multinav::version_text()) + "\n");
  EXPECT_EQ(version.out.rfind("multinav " + std::string(multinav::version()), 0), 0u);
  EXPECT_FALSE(multinav::version().empty());

  expect_rejected({"rn", "crossing"},
                  {"unknown command \"rn\"", "did you mean \"run\"?", "commands: run, scene"});
  expect_rejected({"scene", "rnadom", "--robots", "4"},
                  {"scene: unknown command \"rnadom\"", "did you mean \"random\"?"});
  expect_rejected({"xyzzy"}, {"unknown command \"xyzzy\" (commands: run"});
  expect_rejected({"run", "crossing", "--planer", "pfm", "--report", work("r.json")},
                  {"run: unknown option --planer", "did you mean \"--planner\"?"});
  expect_rejected({"render", in("r.json"), "--plto=p.png"},
                  {"render: unknown option --plto", "did you mean \"--plot\"?"});
  expect_rejected({"compare", "--planers", "pfm"}, {"did you mean \"--planners\"?"});
  // Nothing close: no suggestion, still the option named.
  const ProcessResult far = run({"run", "crossing", "--completely-different"});
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.err.find("unknown option --completely-different"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

// Issue 28: an image's format follows its file's extension (any case); another extension is
// refused, naming the file and the supported ones, before the report is read or the scene run.
TEST_F(Cli, ImageFormatsFollowTheExtension) {
  const std::string report = in("r.json");
  ASSERT_EQ(run({"run", "crossing", "--analytic", "--quiet", "--report", report}).status, 0);
  expect_rejected(
      {"render", report, "--plot", work("x.jpg")},
      {"--plot", "x.jpg", "unsupported format \".jpg\"", "supported: .png, .svg, .pdf"});
  expect_rejected({"render", report, "--plot", work("x")}, {"x: no file extension", ".png"});
  expect_rejected({"render", report, "--svg", work("x.png")},
                  {"--svg", "x.png", "supported: .svg"});
  expect_rejected({"render", report, "--pdf", work("x.svg")},
                  {"--pdf", "x.svg", "supported: .pdf"});
  expect_rejected({"render", report, "--video", work("x.png")},
                  {"--video", "x.png", "supported: .mp4"});
  expect_rejected({"run", "crossing", "--report", work("r.json"), "--plot", work("p.gif")},
                  {"--plot", "p.gif", "unsupported format"});
  expect_rejected({"run", "crossing", "--report", work("r.json"), "--svg", work("p.pdf")},
                  {"--svg", "p.pdf", "supported: .svg"});
  const std::string curve = input("c.csv", "generation,best_fitness,mean_fitness\n0,1,0.5\n");
  expect_rejected({"render-training", curve, "--plot", work("c.svg")},
                  {"--plot", "c.svg", "supported: .png"});
  // Known extensions in any case give that format.
  ASSERT_EQ(run({"render", report, "--plot", work("a.PNG"), "--width-px", "200"}).status, 0);
  EXPECT_EQ(read_all(work_ / "a.PNG").substr(0, 4), "\x89PNG");
  ASSERT_EQ(run({"render", report, "--plot", work("a.Svg")}).status, 0);
  EXPECT_NE(read_all(work_ / "a.Svg").find("<svg"), std::string::npos);
  ASSERT_EQ(run({"render", report, "--plot", work("a.pdf")}).status, 0);
  EXPECT_EQ(read_all(work_ / "a.pdf").substr(0, 5), "%PDF-");
}

// Issue 28: `multinav export` writes a report's paths, decisions and contacts as CSV: one row per
// path sample, decision and contact of the report, the header of the column table, speeds that
// follow from the positions, and the same bytes for the same report.
TEST_F(Cli, ExportWritesTheReportAsCsv) {
  const std::string report = in("r.json");
  // Straight driving head-on without coordination (Strategy 1) ends in a contact, so the run has
  // contacts to export as well as paths and decisions.
  ASSERT_EQ(run({"run", "head-on", "--planner", "straight", "--strategy", "1", "--quiet",
                 "--no-timings", "--report", report})
                .status,
            1);
  const nlohmann::json doc = nlohmann::json::parse(read_all(report));
  const ProcessResult r = run({"export", report, "--csv", work("p.csv"), "--decisions-csv",
                               work("d.csv"), "--contacts-csv", work("c.csv")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + work("c.csv")), std::string::npos) << r.out;

  const auto rows = [](const std::string& text) {
    std::vector<std::vector<std::string>> table;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      std::vector<std::string> cells;
      std::size_t from = 0;
      for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos;) {
        cells.push_back(line.substr(from, comma - from));
        from = comma + 1;
      }
      cells.push_back(line.substr(from));
      table.push_back(cells);
    }
    return table;
  };
  const auto header = [](auto columns) {
    std::vector<std::string> names;
    for (const auto& c : columns) names.emplace_back(c.name);
    return names;
  };
  const auto paths = rows(read_all(work_ / "p.csv"));
  const auto decisions = rows(read_all(work_ / "d.csv"));
  const auto contacts = rows(read_all(work_ / "c.csv"));
  ASSERT_FALSE(paths.empty());
  ASSERT_FALSE(decisions.empty());
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(paths[0], header(render::path_columns()));
  EXPECT_EQ(decisions[0], header(render::decision_columns()));
  EXPECT_EQ(contacts[0], header(render::contact_columns()));
  EXPECT_EQ(paths[0],
            (std::vector<std::string>{"robot", "t_s", "x_m", "y_m", "heading_deg", "speed_m_s"}));

  std::size_t samples = 0;
  for (const auto& robot : doc["robots"]) samples += robot["path"].size();
  EXPECT_EQ(paths.size() - 1, samples);
  EXPECT_EQ(decisions.size() - 1, doc["decisions"].size());
  ASSERT_GT(doc["contacts"].size(), 0u);
  EXPECT_EQ(contacts.size() - 1, doc["contacts"].size());
  for (std::size_t i = 1; i < contacts.size(); ++i) {
    const auto& c = doc["contacts"][i - 1];
    EXPECT_EQ(std::stoi(contacts[i][1]), c["a"].get<int>());
    EXPECT_EQ(contacts[i][2], c["b"].is_string() ? "wall" : std::to_string(c["b"].get<int>()));
  }

  // Rows follow the report's samples; each speed is the central difference of the CSV's own
  // positions (one-sided at the ends), and before the first contact no robot beats v_max by more
  // than Box2D's tracking.
  const double first_contact_s = doc["contacts"][0]["t"].get<double>();
  const double v_max = doc["params"]["v_max"].get<double>();
  std::size_t row = 1;
  for (const auto& robot : doc["robots"]) {
    const auto& path = robot["path"];
    const std::size_t n = path.size(), first = row;
    const auto at = [&](std::size_t i, int column) { return std::stod(paths[first + i][column]); };
    for (std::size_t i = 0; i < n; ++i, ++row) {
      ASSERT_EQ(paths[row].size(), 6u);
      EXPECT_EQ(std::stoi(paths[row][0]), robot["id"].get<int>());
      for (int k = 0; k < 4; ++k) EXPECT_EQ(at(i, k + 1), path[i][k].get<double>());
      const std::size_t lo = i == 0 ? 0 : i - 1, hi = i + 1 == n ? i : i + 1;
      const double speed = n < 2 ? 0.0
                                 : std::hypot(at(hi, 2) - at(lo, 2), at(hi, 3) - at(lo, 3)) /
                                       (at(hi, 1) - at(lo, 1));
      EXPECT_NEAR(at(i, 5), speed, 1e-12 * (1.0 + speed));
      if (at(hi, 1) < first_contact_s) {
        EXPECT_LE(at(i, 5), v_max * 1.05) << "row " << row;
      }
    }
  }

  // The same report gives the same bytes.
  ASSERT_EQ(run({"export", report, "--csv", work("p2.csv")}).status, 0);
  EXPECT_EQ(read_all(work_ / "p2.csv"), read_all(work_ / "p.csv"));
}

TEST_F(Cli, ExportRefusesBadRequestsWithoutWriting) {
  expect_rejected(
      {"export", in("missing.json"), "--csv", work("p.csv"), "--contacts-csv", work("c.csv")},
      {"missing.json"});
  expect_rejected({"export", input("empty.json", "{}"), "--csv", work("p.csv")},
                  {"empty.json: format: missing"});
  expect_rejected({"export", input("junk.json", "{\"format\""), "--decisions-csv", work("d.csv")},
                  {"junk.json", "invalid JSON"});
  expect_rejected({"export", in("empty.json")}, {"export: nothing to do", "--csv"});
  expect_rejected(
      {"export", in("empty.json"), "--csv", work("p.csv"), "--contacts-csv", work("p.csv")},
      {"every output needs its own file"});
  expect_rejected({"export", in("empty.json"), "--csv", in("empty.json")}, {"empty.json"});
  expect_rejected({"export", in("empty.json"), "--csv", work("nofolder/p.csv")},
                  {"nofolder", "does not exist"});
}

// Issue 28: `cmake --install` installs the program; it runs from the prefix, outside the build
// tree, and is the program built here.
TEST_F(Cli, InstalledProgramRunsFromThePrefix) {
  const fs::path prefix = tmp_.path() / "prefix";
  const ProcessResult install =
      run_process({MULTINAV_CMAKE_COMMAND, "--install", MULTINAV_BINARY_DIR, "--prefix",
                   prefix.string(), "--component", "program"},
                  cap_);
  ASSERT_EQ(install.status, 0) << install.out << install.err;
  const std::string exe = (prefix / "bin" / "multinav").string();
  ASSERT_TRUE(fs::exists(exe)) << install.out;
  ProcessOptions in_prefix;
  in_prefix.cwd = prefix.string();
  const ProcessResult version = run_process({exe, "--version"}, cap_, in_prefix);
  EXPECT_EQ(version.status, 0) << version.err;
  EXPECT_EQ(version.out, "multinav " + std::string(multinav::version_text()) + "\n");
  const ProcessResult r =
      run_process({exe, "run", "crossing", "--quiet", "--report", "r.json", "--plot", "p.svg"},
                  cap_, in_prefix);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(read_all(prefix / "r.json").find("\"format\": \"multinav-report/1\""),
            std::string::npos);
  EXPECT_NE(read_all(prefix / "p.svg").find("<svg"), std::string::npos);
}

// Issues 23 and 25: what `scene` generates, `scene check` accepts as it is written.
TEST_F(Cli, GeneratedScenesPassTheCheck) {
  const std::vector<std::vector<std::string>> commands{
      {"random", "--robots", "32", "--arena", "19.95", "19.95", "--spacing", "2.0"},
      {"random", "--robots", "64", "--density", "0.16", "--spacing", "1.6", "--seed", "3"},
      {"random", "--robots", "10", "--radius-range", "0.3", "0.8", "--speed-range", "0.2", "0.5",
       "--accel-range", "0.03", "0.08"},
      {"swap", "--robots", "12"},
      {"flows", "--robots", "10", "--spacing", "1.6"},
      {"antipodal", "--robots", "8"},
      {"circle", "--robots", "48", "--spacing", "2"}};
  for (const std::vector<std::string>& command : commands) {
    std::vector<std::string> args{"scene"};
    args.insert(args.end(), command.begin(), command.end());
    const std::string file = work(command[0] + ".json");
    args.insert(args.end(), {"--out", file});
    const ProcessResult made = run(args);
    ASSERT_EQ(made.status, 0) << made.err;
    const ProcessResult check = run({"scene", "check", file});
    EXPECT_EQ(check.status, 0) << command[0] << ": " << check.err;
    EXPECT_NE(check.out.find(": ok ("), std::string::npos) << check.out;
  }
}

// Issue 28: run's per-robot table is bounded (the report has every robot), --quiet keeps the
// summary line, and --progress shows progress on stderr that is not a terminal.
TEST_F(Cli, RunOutputIsBounded) {
  const std::string scene = in("thirty.json");
  ASSERT_EQ(run({"scene", "random", "--robots", "30", "--seed", "7", "--out", scene}).status, 0);
  const std::string report = work("r.json");
  const ProcessResult r = run({"run", scene, "--analytic", "--report", report, "--progress"});
  ASSERT_LE(r.status, 1) << r.err;
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  const std::vector<std::string> out = lines(r.out);
  int rows = 0;
  for (const std::string& line : out) {
    rows +=
        line.size() > 6 && line[0] == ' ' && std::isdigit(static_cast<unsigned char>(line[5])) != 0;
  }
  EXPECT_EQ(rows, 20) << r.out;
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(out[out.size() - 2].rfind("... 10 more robots (", 0), 0u) << r.out;
  EXPECT_NE(out[out.size() - 2].find("every robot is in " + report), std::string::npos) << r.out;
  EXPECT_EQ(out.back().rfind("collision-free: ", 0), 0u) << r.out;
  EXPECT_EQ(nlohmann::json::parse(read_all(report))["robots"].size(), 30u);
  // Progress on a file, because asked: plain lines, the last one complete.
  EXPECT_EQ(r.err.rfind("run: t = ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("robots arrived"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.back(), '\n') << r.err;

  const ProcessResult quiet = run({"run", scene, "--analytic", "--quiet", "--progress"});
  ASSERT_LE(quiet.status, 1) << quiet.err;
  EXPECT_EQ(lines(quiet.out).size(), 1u) << quiet.out;
  EXPECT_EQ(quiet.out.rfind("collision-free: ", 0), 0u) << quiet.out;
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
  // Not asked and not a terminal: no progress.
  EXPECT_TRUE(run({"run", "crossing", "--analytic"}).err.empty());
}

// Issue 25: a run that ends with stuck robots names them on the summary line, briefly however
// many there are; a complete run's line says nothing of it.
TEST_F(Cli, SummaryLineNamesTheStuckRobots) {
  // Six robots in a corridor two diameters wide, three from each end to the other: none can
  // pass, so all of them end stuck.
  std::string robots;
  for (int k = 0; k < 3; ++k) {
    const std::string right = std::to_string(1.5 + 3 * k), left = std::to_string(38.5 - 3 * k);
    robots += (k ? ", " : "") + std::string("{\"id\": ") + std::to_string(k + 1) +
              ", \"start\": [" + right + ", 1], \"goal\": [" + std::to_string(31.5 + 3 * k) +
              ", 1]}, {\"id\": " + std::to_string(k + 4) + ", \"start\": [" + left +
              ", 1], \"goal\": [" + std::to_string(8.5 - 3 * k) + ", 1], \"heading_deg\": 180}";
  }
  const std::string scene =
      input("corridor.json", "{\"name\": \"corridor-6\", \"arena\": [40, 2], " +
                                 std::string("\"params\": {\"time_limit_s\": 120}, ") +
                                 "\"robots\": [" + robots + "]}");
  const ProcessResult r = run({"run", scene, "--quiet", "--report", work("r.json")});
  ASSERT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("all reached: NO"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  stuck: 6 (1 behind 2 since "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("; 2 more in the report)"), std::string::npos) << r.out;
  EXPECT_LT(r.out.size(), 400u) << "four robots described at most: " << r.out;
  EXPECT_EQ(nlohmann::json::parse(read_all(work("r.json")))["stuck"].size(), 6u);

  const ProcessResult complete = run({"run", "crossing", "--quiet"});
  ASSERT_EQ(complete.status, 0) << complete.err;
  EXPECT_EQ(complete.out.find("stuck"), std::string::npos) << complete.out;
}

// Issue 28: compare --out says where it wrote; its markdown fits 120 characters and names the
// scenes that did not complete.
TEST_F(Cli, CompareSaysWhereItWroteAndWhatFailed) {
  const std::string out = work("c.md");
  const ProcessResult r = run({"compare", "head-on", "crossing", "--planners", "straight,pfm",
                               "--strategies", "1", "--threads", "1", "--quiet", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "wrote " + out + " (4 runs)\n");
  const std::string md = read_all(out);
  std::istringstream lines(md);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("|", 0) == 0) {
      EXPECT_LE(line.size(), 120u) << line;
    }
  }
  EXPECT_NE(md.find("- straight: 2 of 2: head-on (contact, not all arrived), crossing (contact"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("- pfm:"), std::string::npos) << md;
}

// Issue 25: a planner's own strategy runs unless one is asked for (orca: Strategy 1, every other
// planner Strategy 2), and the summary line, the report and compare's tables say which ran.
TEST_F(Cli, EachPlannerRunsItsOwnStrategyUnlessAsked) {
  auto run_report = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {"run",          "head-on",  "--quiet",
                                     "--no-timings", "--report", work(name)};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult r = run(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return std::make_pair(r.out, read_all(work(name)));
  };
  const auto [orca_out, orca_default] = run_report("orca.json", {"--planner", "orca"});
  EXPECT_NE(orca_out.find("planner: orca, strategy 1\n"), std::string::npos) << orca_out;
  EXPECT_EQ(nlohmann::json::parse(orca_default)["strategy"], 1);
  // Not only labelled: the run is Strategy 1's, byte for byte, and differs from Strategy 2's.
  EXPECT_EQ(run_report("orca1.json", {"--planner", "orca", "--strategy", "1"}).second,
            orca_default);
  const auto [two_out, orca_two] =
      run_report("orca2.json", {"--planner", "orca", "--strategy", "2"});
  EXPECT_NE(two_out.find("planner: orca, strategy 2\n"), std::string::npos) << two_out;
  EXPECT_EQ(nlohmann::json::parse(orca_two)["strategy"], 2);
  EXPECT_NE(nlohmann::json::parse(orca_two)["total_travel_time_s"],
            nlohmann::json::parse(orca_default)["total_travel_time_s"]);
  for (const char* planner : {"nn", "pfm", "straight"}) {
    EXPECT_EQ(
        nlohmann::json::parse(run_report("p.json", {"--planner", planner}).second)["strategy"], 2)
        << planner;
  }

  // compare: each planner its own strategy by default, in the jobs, the summary and the headings.
  const std::string out = work("c.json");
  ASSERT_EQ(run({"compare", "head-on", "--planners", "nn,orca", "--threads", "1", "--quiet",
                 "--no-timings", "--format", "json", "--out", out})
                .status,
            0);
  const nlohmann::json j = nlohmann::json::parse(read_all(out));
  EXPECT_EQ(j["strategies"], nlohmann::json::array({"default"}));
  ASSERT_EQ(j["jobs"].size(), 2u);
  EXPECT_EQ(j["jobs"][0]["planner"], "nn");
  EXPECT_EQ(j["jobs"][0]["strategy"], 2);
  EXPECT_EQ(j["jobs"][1]["planner"], "orca");
  EXPECT_EQ(j["jobs"][1]["strategy"], 1);
  EXPECT_EQ(j["jobs"][1]["total_travel_time_s"],
            nlohmann::json::parse(orca_default)["total_travel_time_s"]);
  EXPECT_EQ(j["summary"][1]["strategy"], 1);
  const ProcessResult md = run({"compare", "head-on", "--planners", "nn,orca", "--threads", "1",
                                "--quiet", "--table", "summary"});
  ASSERT_EQ(md.status, 0) << md.err;
  EXPECT_NE(md.out.find("| orca | 1 | safe |"), std::string::npos) << md.out;
  EXPECT_NE(md.out.find("| nn | 2 | safe |"), std::string::npos) << md.out;
  EXPECT_NE(md.out.find("Wins on T, each planner's own strategy (nn 2, orca 1), preset safe"),
            std::string::npos)
      << md.out;
  // An explicit strategy still wins.
  const ProcessResult csv =
      run({"compare", "head-on", "--planners", "orca", "--strategies", "2", "--threads", "1",
           "--quiet", "--format", "csv", "--table", "summary"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_NE(csv.out.find("\norca,2,safe,"), std::string::npos) << csv.out;
  expect_rejected({"compare", "head-on", "--strategies", "3"}, {"--strategies 3", "default"});
}

TEST_F(Cli, MissingFilesAndFolders) {
  expect_rejected({"scene", "check", in("missing.json")}, {"missing.json", "cannot open"});
  expect_rejected({"run", "crossing", "--planner", "nn", "--net", in("missing.json")},
                  {"missing.json", "No such file"});
  expect_rejected({"render", in("missing.json"), "--plot", work("p.png")}, {"missing.json"});
  expect_rejected({"render-training", in("missing.csv"), "--plot", work("p.png")}, {"missing.csv"});
  expect_rejected({"train", "--resume", in("missing.json")}, {"missing.json"});
  // A directory where a file is expected, on every reader.
  const std::string dir = in_.string();
  expect_rejected({"scene", "check", dir}, {dir, "is a directory"});
  expect_rejected({"run", "crossing", "--planner", "nn", "--net", dir}, {"is a directory"});
  expect_rejected({"render", dir, "--plot", work("p.png")}, {"is a directory"});
  expect_rejected({"render-training", dir, "--plot", work("p.png")}, {"is a directory"});
  expect_rejected({"train", "--resume", dir}, {"is a directory"});
}

TEST_F(Cli, UnusableOutputLocations) {
  const std::string scene = input("crossing.json", crossing());
  expect_rejected({"run", scene, "--report", work("no/such/folder/r.json")},
                  {"r.json", "does not exist"});
  expect_rejected({"run", scene, "--report", work("folder")}, {"folder", "is a directory"});
  expect_rejected({"scene", "show", "crossing", "--out", work("folder")}, {"is a directory"});
  expect_rejected({"train", "--scenes", "1", "--population", "4", "--generations", "1", "--out",
                   work("nofolder/net.json")},
                  {"nofolder", "does not exist"});
  expect_rejected({"train", "--out", work("a.json"), "--checkpoint", work("a.json")},
                  {"every output needs its own file"});
  // A missing frame folder is created (issue 15), but not a missing parent.
  expect_rejected({"render", in("r.json"), "--frames", work("nofolder/frames")},
                  {"nofolder", "does not exist"});
  // A folder without write permission (meaningless for root, who may write anywhere).
  fs::create_directories(work_ / "locked");
  fs::permissions(work_ / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  if (::access((work_ / "locked").c_str(), W_OK) != 0) {
    expect_rejected({"run", scene, "--report", work("locked/r.json")}, {"is not writable"});
    expect_rejected({"scene", "show", "crossing", "--out", work("locked/s.json")},
                    {"is not writable"});
  }
  fs::permissions(work_ / "locked", fs::perms::owner_all);
}

TEST_F(Cli, BadSceneFiles) {
  const std::string robot = R"({"id": 1, "start": [5, 5], "goal": [8, 8]})";
  auto scene = [&](const std::string& name, const std::string& body) { return input(name, body); };
  const std::string report = work("keep.json");
  expect_rejected({"run", scene("outside.json", R"({"arena": [20, 20], "robots": [
                     {"id": 7, "start": [30, 1], "goal": [5, 5]}]})"),
                   "--report", report},
                  {"outside.json", "robot 7", "start", "outside the 20.0 x 20.0 m arena"});
  expect_rejected({"scene", "check", scene("nan.json", R"({"arena": [20, 20], "robots": [
                     {"id": 1, "start": [NaN, 1], "goal": [5, 5]}]})")},
                  {"nan.json", "invalid JSON at byte"});
  expect_rejected({"scene", "check", scene("inf.json", R"({"arena": [20, 20], "robots": [
                     {"id": 1, "start": [1e999, 1], "goal": [5, 5]}]})")},
                  {"inf.json", "number overflow"});
  expect_rejected({"scene", "check", scene("dupkey.json", R"({"arena": [20, 20], "arena": [9, 9],
                     "robots": [)" + robot + "]}")},
                  {"duplicate key \"arena\""});
  expect_rejected(
      {"scene", "check",
       scene("dupid.json", R"({"arena": [20, 20], "robots": [)" + robot +
                               R"(, {"id": 1, "start": [12, 12], "goal": [15, 15]}]})")},
      {"robot 1 (index 1)", "duplicate id"});
  expect_rejected(
      {"scene", "check",
       scene("overlap.json", R"({"arena": [20, 20], "robots": [)" + robot +
                                 R"(, {"id": 2, "start": [5.5, 5], "goal": [15, 15]}]})")},
      {"robot 2", "overlaps the start of robot 1"});
  expect_rejected({"run", scene("dt.json", R"({"arena": [20, 20], "params": {"dt_s": 0},
                     "robots": [)" + robot + "]}")},
                  {"dt.json", "params.dt_s", "[0.1, 120]"});
  expect_rejected(
      {"scene", "check", scene("arena.json", R"({"arena": [-20, 20], "robots": [)" + robot + "]}")},
      {"arena[0]", "(0, 1e6]"});
  expect_rejected({"scene", "check", scene("id.json", R"({"arena": [20, 20], "robots": [
                     {"id": -1, "start": [5, 5], "goal": [8, 8]}]})")},
                  {"robot at index 0", "[0, 2^31)"});
  expect_rejected({"scene", "check", scene("empty.json", R"({"arena": [20, 20], "robots": []})")},
                  {"robots", "at least one robot"});
  expect_rejected({"scene", "check", scene("key.json", R"({"arena": [20, 20], "colour": 1,
                     "robots": [)" + robot + "]}")},
                  {"unknown key \"colour\"", "allowed keys"});
  expect_rejected({"scene", "check", scene("type.json", R"({"arena": [20, 20], "robots": [
                     {"id": 1, "start": "here", "goal": [8, 8]}]})")},
                  {"robot 1: start", "expected an array [x, y]"});
  expect_rejected({"scene", "check", scene("binary.json", "\xff\xfe{\x01")},
                  {"binary.json", "invalid JSON"});
  expect_rejected({"scene", "check", scene("blank.json", "")}, {"blank.json", "invalid JSON"});
  expect_rejected({"scene", "check", scene("truncated.json", crossing().substr(0, 120))},
                  {"truncated.json", "invalid JSON"});
}

TEST_F(Cli, BadNetworkFiles) {
  const std::string good = network();
  auto variant = [&](const std::string& name, auto edit) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(good);
    edit(j);
    return input(name, j.dump(2));
  };
  auto net_run = [&](const std::string& path) {
    return std::vector<std::string>{"run",   "crossing", "--planner", "nn",
                                    "--net", path,       "--report",  work("keep.json")};
  };
  expect_rejected(net_run(variant("format.json", [](auto& j) { j["format"] = "multinav-net/9"; })),
                  {"format.json", "format", "multinav-net/9", "expected \"multinav-net/1\""});
  expect_rejected(net_run(variant("genome.json",
                                  [](auto& j) {
                                    j["genome"] = j["genome"].template get<std::string>().substr(1);
                                  })),
                  {"genome", "849 bits, expected 850"});
  expect_rejected(net_run(variant("c1.json", [](auto& j) { j["constants"]["c1"] = 99.0; })),
                  {"constants.c1"});
  expect_rejected(net_run(variant("weight.json", [](auto& j) { j["hidden"][0]["v1"] = 0.123; })),
                  {"hidden[0].v1", "does not match the genome"});
  expect_rejected(net_run(variant("extra.json", [](auto& j) { j["extra"] = 1; })),
                  {"extra", "unknown key"});
  expect_rejected(net_run(input("array.json", "[1, 2, 3]")),
                  {"array.json: top level", "expected an object"});
  expect_rejected(net_run(input("junk.json", "{\"format\": ")), {"junk.json", "invalid JSON"});
  // Found by fuzz_network: a number beyond the double range is nlohmann's out_of_range, not a
  // parse_error, and escaped as an internal error (exit 3).
  expect_rejected(net_run(input("overflow.json", R"({"format": 1e999})")),
                  {"overflow.json", "invalid JSON", "number overflow"});
}

TEST_F(Cli, BadReportsCsvsAndCheckpoints) {
  const std::string plot = work("plot.png");
  expect_rejected({"render", input("empty.json", "{}"), "--plot", plot},
                  {"empty.json: format: missing"});
  expect_rejected({"render", input("junk.json", "{\"format\""), "--plot", plot},
                  {"junk.json", "invalid JSON"});
  expect_rejected(
      {"render", input("other.json", R"({"format": "multinav-net/1"})"), "--svg", work("p.svg")},
      {"other.json", "format"});
  expect_rejected(
      {"render-training", input("bad.csv", "generation,best_fitness,mean_fitness\n0,1,x\n"),
       "--plot", plot},
      {"bad.csv: line 2: mean_fitness", "expected a number"});
  expect_rejected({"render-training", input("header.csv", "gen,best\n0,1\n"), "--plot", plot},
                  {"header.csv: line 1:", "expected the header"});
  expect_rejected(
      {"train", "--resume", input("cp.json", R"({"format": "multinav-train-checkpoint/1"})")},
      {"cp.json", "options"});
  expect_rejected({"train", "--resume", input("cp2.json", R"({"format": "something"})")},
                  {"cp2.json", "format"});
  // The same number overflow as in network files, in the report and checkpoint readers.
  expect_rejected({"render", input("overflow.json", R"({"format": 1e999})"), "--plot", plot},
                  {"overflow.json", "invalid JSON", "number overflow"});
  expect_rejected({"train", "--resume", input("overflow.json", R"({"format": 1e999})")},
                  {"overflow.json", "invalid JSON", "number overflow"});
}

// A 2 GB file (sparse: no disk used) is refused by its size before anything is read.
TEST_F(Cli, HugeFilesAreRefusedBySize) {
  const std::string big = in("big.json");
  write_all(big, "");
  ASSERT_EQ(::truncate(big.c_str(), off_t{2} << 30), 0);
  const std::string net_run_report = work("keep.json");
  expect_rejected({"scene", "check", big}, {"big.json", "2147483648 bytes", "67108864-byte limit"});
  expect_rejected({"run", big, "--report", net_run_report}, {"67108864-byte limit"});
  expect_rejected({"run", "crossing", "--planner", "nn", "--net", big}, {"1048576-byte limit"});
  expect_rejected({"render", big, "--plot", work("p.png")}, {"536870912-byte limit"});
  expect_rejected({"render-training", big, "--plot", work("p.png")}, {"536870912-byte limit"});
  expect_rejected({"train", "--resume", big}, {"268435456-byte limit"});
}

// 100000 levels of nesting, as arrays and as objects, on every JSON reader: refused without a
// stack overflow (the parsers are iterative; the scene reader stops at 64 levels).
TEST_F(Cli, DeeplyNestedJson) {
  constexpr int kDepth = 100000;
  std::string arrays(kDepth, '[');
  arrays += std::string(kDepth, ']');
  std::string objects;
  for (int i = 0; i < kDepth; ++i) objects += "{\"a\":";
  objects += "1" + std::string(kDepth, '}');
  for (const auto& [name, text] : {std::pair{"arrays", arrays}, std::pair{"objects", objects}}) {
    const std::string file = input(std::string(name) + ".json", text);
    expect_rejected({"scene", "check", file}, {"nested deeper than 64 levels"});
    expect_rejected({"run", file}, {"nested deeper than 64 levels"});
    expect_rejected({"run", "crossing", "--planner", "nn", "--net", file}, {file});
    expect_rejected({"render", file, "--plot", work("p.png")}, {file});
    expect_rejected({"train", "--resume", file}, {file});
  }
}

// 10^7 robots in 30 MB ("{}" each, under the 64 MB file limit): refused by the robot count during
// the first, streaming pass, before a document is built. Outside the sanitizers, the child runs
// with a 1 GB address-space limit, which building the 10^7-element document would exceed.
TEST_F(Cli, TenMillionRobotsAreRefusedByCount) {
  const std::string file = in("many.json");
  {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("{\"arena\": [20, 20], \"robots\": [{}", f);
    const std::string chunk = [] {
      std::string c;
      for (int i = 0; i < 1000; ++i) c += ",{}";
      return c;
    }();
    for (int i = 0; i < 10000 - 1; ++i) std::fwrite(chunk.data(), 1, chunk.size(), f);
    std::fputs(",{}]}", f);  // 10^7 robots in all
    ASSERT_EQ(std::fclose(f), 0);
  }
  ProcessOptions limited;
#ifndef MULTINAV_SANITIZED
  limited.address_space_limit = std::size_t{1} << 30;
#endif
  expect_rejected({"scene", "check", file}, {"many.json", "robots", "limit of 200000"}, limited);
  expect_rejected({"run", file, "--report", work("keep.json")}, {"limit of 200000"}, limited);
}

// Issue 12: commands that draw nothing do not load the renderer's libraries (OSMesa pulls in LLVM,
// cairo pulls in FreeType, fontconfig and pixman); a plot does load OSMesa (so the check can fail).
TEST_F(Cli, RendererLibrariesLoadOnlyWhenDrawing) {
  const auto loaded = [&](const std::vector<std::string>& args) {
    ::setenv("LD_DEBUG", "libs", 1);  // read by the child's dynamic loader, not by this process
    const ProcessResult r = run(args);
    ::unsetenv("LD_DEBUG");
    return r.err;
  };
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--help"},
        {"run", "crossing", "--quiet", "--report", "r.json"},
        {"scene", "check", kSource + "/scenes/library/crossing.json"},
        {"view", "r.json", "--out", "v.html"}}) {
    const std::string err = loaded(args);
    SCOPED_TRACE(args[0]);
    EXPECT_NE(err.find("libbox2d"), std::string::npos) << "LD_DEBUG output expected";
    for (const char* lib : {"libOSMesa", "libLLVM", "libcairo", "libfreetype", "libfontconfig"}) {
      EXPECT_EQ(err.find(lib), std::string::npos) << lib << " loaded by " << args[0];
    }
  }
  const std::string plot = loaded({"render", "r.json", "--plot", "p.png", "--width-px", "400"});
  EXPECT_NE(plot.find("libOSMesa"), std::string::npos);
  EXPECT_EQ(plot.find("libcairo"), std::string::npos);
  const std::string pdf = loaded({"render", "r.json", "--plot", "p.pdf"});
  EXPECT_NE(pdf.find("libcairo"), std::string::npos);
}

}  // namespace
}  // namespace multinav::test
