#include "coordination/studies/experiment_format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <variant>

#include "coordination/result_fields.hpp"
#include "coordination/studies/experiment_summary.hpp"

namespace multinav {
namespace {

std::string num(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string strategy_label(Strategy s) {
  return std::to_string(static_cast<int>(s));
}

/// What each planner ran under each strategy entry: strategies_run(spec), made once per text.
using StrategiesRun = std::vector<std::vector<Strategy>>;

/// A strategy entry as a heading names it: "strategy 2", or for each planner's own default
/// "each planner's own strategy (nn 2, orca 1)".
std::string strategy_entry_label(const ExperimentSpec& spec, const StrategiesRun& ran, int g) {
  if (spec.strategies[g]) return "strategy " + strategy_label(*spec.strategies[g]);
  std::string each;
  for (std::size_t p = 0; p < spec.planners.size(); ++p) {
    each += (each.empty() ? "" : ", ") + spec.planners[p] + " " + strategy_label(ran[p][g]);
  }
  return "each planner's own strategy (" + each + ")";
}

std::string config_label(const ExperimentSpec& spec, const StrategiesRun& ran, int g, int r) {
  return strategy_entry_label(spec, ran, g) + ", preset " +
         std::string(preset_name(spec.presets[r]));
}

/// A strategy entry in json: the strategy, or "default" for each planner's own.
nlohmann::json strategy_entry_json(const std::optional<Strategy>& entry) {
  if (entry) return static_cast<int>(*entry);
  return "default";
}

/// A table as rows of cells; the first row is the header.
using Table = std::vector<std::vector<std::string>>;

/// The widest markdown line compare writes [characters]: a terminal or a review's width. Wider
/// tables are split into several, each repeating the first (label) column; csv and json have
/// every column in one table.
constexpr std::size_t kMarkdownWidth = 120;

/// The markdown table of columns `columns` of `t` (the first row is the header).
std::string markdown_columns(const Table& t, const std::vector<std::size_t>& columns) {
  std::string s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    s += "|";
    for (const std::size_t c : columns) s += " " + (c < t[i].size() ? t[i][c] : "") + " |";
    s += "\n";
    if (i == 0) {
      s += "|";
      for (const std::size_t c : columns) s += c == 0 ? " --- |" : " ---: |";
      s += "\n";
    }
  }
  return s;
}

std::string markdown(const Table& t) {
  if (t.empty()) return {};
  // A column's width in a line: its widest cell and the " | " around it.
  std::vector<std::size_t> width(t[0].size(), 0);
  for (const auto& row : t) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
      width[c] = std::max({width[c], row[c].size() + 3, std::size_t{7}});
    }
  }
  std::string s;
  std::vector<std::size_t> group = {0};
  std::size_t used = 1 + width[0];
  for (std::size_t c = 1; c < width.size(); ++c) {
    if (group.size() > 1 && used + width[c] > kMarkdownWidth) {
      s += markdown_columns(t, group) + "\n";
      group = {0};
      used = 1 + width[0];
    }
    group.push_back(c);
    used += width[c];
  }
  return s + markdown_columns(t, group);
}

std::string csv_cell(const std::string& cell) {
  if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
  std::string q = "\"";
  for (char c : cell) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv(const Table& t) {
  std::string s;
  for (const auto& row : t) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) s += ',';
      s += csv_cell(row[c]);
    }
    s += "\n";
  }
  return s;
}

// --- the many-scene summary: one declared table of its columns ---

/// How a summary number is shown in md and csv (json has the plain value).
enum class Shown : std::uint8_t {
  count,   ///< an integer
  number,  ///< `digits` decimals of the value times `scale`
  rate,    ///< md: a percentage with one decimal; csv: 4 decimals
};

/// One column of the summary. The names are those compare has always written: csv's
/// all_arrived_rate is json's all_reached_rate (kept so that scripts reading either still work).
struct SummaryColumn {
  /// The md and csv headers (empty: json only) and the json key (empty: md and csv only).
  std::string_view md_head, csv_head, json_key;
  std::variant<int SummaryRow::*, long long SummaryRow::*, double SummaryRow::*> value;
  Shown shown = Shown::number;
  int digits = 0;
  double scale = 1.0;
  /// kTiming: a CPU time (md and csv leave it out without timings, json writes null);
  /// kFiniteOrNull: json writes a non-finite value as null (coordination/result_fields.hpp).
  std::uint8_t flags = 0;
  /// Whether md shows it: md keeps to kMarkdownWidth with the main columns, csv has them all.
  bool in_md = true;
};

constexpr std::array<SummaryColumn, 16> kSummaryColumns{{
    // md: the scene count is in the table's heading.
    {"scenes", "scenes", "scenes", &SummaryRow::scenes, Shown::count, 0, 1.0, 0, false},
    {"collision-free", "collision_free_rate", "collision_free_rate",
     &SummaryRow::collision_free_rate, Shown::rate},
    {"all arrived", "all_arrived_rate", "all_reached_rate", &SummaryRow::all_reached_rate,
     Shown::rate},
    {"contacts/scene", "robot_contacts_per_scene", "robot_contacts_per_scene",
     &SummaryRow::robot_contacts_per_scene, Shown::number, 3},
    {"wall contacts/scene", "wall_contacts_per_scene", "wall_contacts_per_scene",
     &SummaryRow::wall_contacts_per_scene, Shown::number, 3, 1.0, 0, false},
    {"mean T/T_line", "mean_T_over_straight", "mean_T_over_straight", &SummaryRow::mean_ratio,
     Shown::number, 4},
    {"median T/T_line", "median_T_over_straight", "median_T_over_straight",
     &SummaryRow::median_ratio, Shown::number, 4, 1.0, 0, false},
    {"max T/T_line", "max_T_over_straight", "max_T_over_straight", &SummaryRow::max_ratio,
     Shown::number, 4, 1.0, 0, false},
    {"min clearance [m]", "min_clearance_m", "min_clearance_m", &SummaryRow::min_clearance_m,
     Shown::number, 3, 1.0, kFiniteOrNull},
    {"mean travel time [s]", "mean_travel_time_s", "mean_travel_time_s",
     &SummaryRow::mean_travel_time_s, Shown::number, 2, 1.0, 0, false},
    {"violations", "violations", "violations", &SummaryRow::violations, Shown::count, 0, 1.0, 0,
     false},
    {"", "", "planner_calls", &SummaryRow::planner_calls, Shown::count},
    {"planning CPU/call [us]", "planning_cpu_per_call_us", "", &SummaryRow::planning_cpu_per_call_s,
     Shown::number, 2, 1e6, kTiming, false},
    {"", "", "planning_cpu_per_call_s", &SummaryRow::planning_cpu_per_call_s, Shown::number, 0, 1.0,
     kTiming},
    {"planning CPU [s]", "planning_cpu_s", "", &SummaryRow::planning_cpu_s, Shown::number, 4, 1.0,
     kTiming, false},
    {"physics CPU [s]", "physics_cpu_s", "", &SummaryRow::physics_cpu_s, Shown::number, 4, 1.0,
     kTiming, false},
}};

double column_number(const SummaryColumn& column, const SummaryRow& row) {
  return std::visit([&](auto member) { return static_cast<double>(row.*member); }, column.value);
}

std::string summary_cell(const SummaryColumn& column, const SummaryRow& row, bool for_scripts) {
  switch (column.shown) {
    case Shown::count:
      return std::visit([&](auto member) { return std::to_string(row.*member); }, column.value);
    case Shown::rate:
      return for_scripts ? num(column_number(column, row), 4)
                         : num(100.0 * column_number(column, row), 1) + " %";
    case Shown::number:
      break;
  }
  return num(column.scale * column_number(column, row), column.digits);
}

nlohmann::json summary_json(const SummaryColumn& column, const SummaryRow& row, bool timings) {
  if ((column.flags & kTiming) && !timings) return nullptr;
  if ((column.flags & kFiniteOrNull) && !std::isfinite(column_number(column, row))) return nullptr;
  return std::visit([&](auto member) { return nlohmann::json(row.*member); }, column.value);
}

/// The planner, strategy and preset a row or job is about, as the tables show them.
std::vector<std::string> config_cells(const ExperimentSpec& spec, const StrategiesRun& ran, int p,
                                      int g, int r) {
  return {spec.planners[p], strategy_label(ran[p][g]), std::string(preset_name(spec.presets[r]))};
}

Table summary_table(const ExperimentSpec& spec, const StrategiesRun& ran,
                    const ExperimentSummary& sum, const CompareOutput& output) {
  auto shown = [&](const SummaryColumn& c) {
    return !c.md_head.empty() && (output.timings || !(c.flags & kTiming)) &&
           (c.in_md || output.for_scripts());
  };
  std::vector<std::string> head = {"planner", "strategy", "preset"};
  for (const SummaryColumn& c : kSummaryColumns) {
    if (shown(c)) head.emplace_back(output.for_scripts() ? c.csv_head : c.md_head);
  }
  Table t = {head};
  for (const SummaryRow& row : sum.rows) {
    std::vector<std::string> cells = config_cells(spec, ran, row.planner, row.strategy, row.preset);
    for (const SummaryColumn& c : kSummaryColumns) {
      if (shown(c)) cells.push_back(summary_cell(c, row, output.for_scripts()));
    }
    t.push_back(cells);
  }
  return t;
}

Table win_table(const ExperimentSpec& spec, const WinMatrix& w) {
  Table t;
  std::vector<std::string> head = {"wins / comparable"};
  for (const std::string& p : spec.planners) head.push_back("vs " + p);
  t.push_back(head);
  for (std::size_t a = 0; a < spec.planners.size(); ++a) {
    std::vector<std::string> row = {spec.planners[a]};
    for (std::size_t b = 0; b < spec.planners.size(); ++b) {
      row.push_back(
          a == b ? "-" : std::to_string(w.wins[a][b]) + " / " + std::to_string(w.eligible[a][b]));
    }
    t.push_back(row);
  }
  return t;
}

// --- the paper's Table 1 ---

/// A paper-table cell of a result field: yes / no, a count, or a number at the field's scale and
/// decimals.
std::string result_cell(const ResultField& field, const RunResult& run) {
  const ResultValue value = result_value(field, run);
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "yes" : "no";
  if (const int* n = std::get_if<int>(&value)) return std::to_string(*n);
  return num(field.table.scale * std::get<double>(value), field.table.digits);
}

// The paper's Table 1 for one (strategy, preset): a row per robot (its travel time), then a row
// per paper-table field of result_fields(); a column per (scene, planner).
Table paper_table(const ExperimentSpec& spec, const std::vector<JobResult>& results, int g, int r,
                  const CompareOutput& output) {
  const int np = static_cast<int>(spec.planners.size());
  const int ns = static_cast<int>(spec.scenes.size());
  auto run_at = [&](int s, int p) -> const RunResult& {
    return results[job_index(spec, {s, p, g, r})].run;
  };
  std::size_t robots = 0;
  for (const ExperimentScene& s : spec.scenes) robots = std::max(robots, s.scene.robots.size());
  std::vector<std::string> head = {"robot"};
  for (int s = 0; s < ns; ++s) {
    for (int p = 0; p < np; ++p) head.push_back(spec.scenes[s].scene.name + " " + spec.planners[p]);
  }
  Table t = {head};
  // A robot that did not arrive shows the time limit, marked for people.
  const std::string not_arrived = output.for_scripts() ? "" : " (not arrived)";
  for (std::size_t k = 0; k < robots; ++k) {
    std::vector<std::string> row = {std::to_string(k + 1)};
    for (int s = 0; s < ns; ++s) {
      for (int p = 0; p < np; ++p) {
        const std::vector<RobotResult>& rr = run_at(s, p).robots;
        row.push_back(k >= rr.size() ? std::string()
                                     : num(rr[k].travel_time_s, 2) +
                                           (rr[k].reached ? std::string() : not_arrived));
      }
    }
    t.push_back(row);
  }
  for (const ResultField& field : result_fields()) {
    if (!field.has(kInPaperTable) || (field.has(kTiming) && !output.timings)) continue;
    std::vector<std::string> row = {
        std::string(output.for_scripts() ? field.table.csv_label : field.table.md_label)};
    for (int s = 0; s < ns; ++s) {
      for (int p = 0; p < np; ++p) row.push_back(result_cell(field, run_at(s, p)));
    }
    t.push_back(row);
  }
  return t;
}

// --- runs that did not complete ---

/// Scenes named per planner at most.
constexpr std::size_t kListedScenes = 10;

/// For one (strategy, preset): the scenes whose run had a contact or a robot that did not arrive,
/// per planner (the first kListedScenes, then a count); empty when every run completed.
std::string incomplete_note(const ExperimentSpec& spec, const StrategiesRun& ran,
                            const std::vector<JobResult>& results, int g, int r) {
  std::string note;
  for (int p = 0; p < static_cast<int>(spec.planners.size()); ++p) {
    std::string listed;
    std::size_t count = 0;
    for (int s = 0; s < static_cast<int>(spec.scenes.size()); ++s) {
      const RunResult& run = results[job_index(spec, {s, p, g, r})].run;
      if (run.collision_free && run.all_reached) continue;
      if (++count > kListedScenes) continue;
      const std::string why = !run.collision_free && !run.all_reached ? "contact, not all arrived"
                              : !run.collision_free                   ? "contact"
                                                                      : "not all arrived";
      listed += (listed.empty() ? "" : ", ") + spec.scenes[s].scene.name + " (" + why + ")";
    }
    if (count == 0) continue;
    if (count > kListedScenes) listed += " and " + std::to_string(count - kListedScenes) + " more";
    note += "- " + spec.planners[p] + ": " + std::to_string(count) + " of " +
            std::to_string(spec.scenes.size()) + ": " + listed + "\n";
  }
  if (note.empty()) return note;
  return "Did not complete (" + config_label(spec, ran, g, r) +
         "; a contact, or a robot that did not arrive):\n\n" + note + "\n";
}

// --- planner defaults ---

/// The parameter defaults each planner of the spec declares over the presets
/// (planners/planner.hpp), for the planners that declare any: the values that ran unless a scene or
/// --param set them.
std::vector<std::pair<std::string, std::vector<ParamDefault>>> planner_defaults(
    const ExperimentSpec& spec) {
  std::vector<std::pair<std::string, std::vector<ParamDefault>>> out;
  for (const std::string& name : spec.planners) {
    std::unique_ptr<Planner> planner;
    try {
      planner = make_planner(name, spec.planner_config);
    } catch (const std::invalid_argument&) {
      continue;  // results formatted without running (tests) may name no registered planner
    }
    const std::span<const ParamDefault> defaults = planner->param_defaults();
    if (!defaults.empty()) out.emplace_back(name, std::vector(defaults.begin(), defaults.end()));
  }
  return out;
}

std::string planner_defaults_note(const ExperimentSpec& spec) {
  std::string note;
  for (const auto& [name, defaults] : planner_defaults(spec)) {
    note += note.empty() ? "Planner defaults over the preset (a scene's params and --param "
                           "override them): "
                         : "; ";
    note += name + ":";
    for (const ParamDefault& d : defaults) {
      note += " " + std::string(d.name) + "=" + std::string(d.json_value);
    }
  }
  return note.empty() ? note : note + ".\n\n";
}

// --- json ---

/// What was compared: executor, planners, strategies, presets, scenes, overrides and the
/// planners' declared defaults.
void json_spec(const ExperimentSpec& spec, nlohmann::json& j) {
  using nlohmann::json;
  j["format"] = "multinav-compare/1";
  j["executor"] = spec.box2d ? "box2d" : "analytic";
  j["planners"] = spec.planners;
  json strategies = json::array(), presets = json::array(), scenes = json::array();
  for (const std::optional<Strategy>& s : spec.strategies) {
    strategies.push_back(strategy_entry_json(s));
  }
  for (Preset p : spec.presets) presets.push_back(std::string(preset_name(p)));
  for (const ExperimentScene& s : spec.scenes) {
    scenes.push_back(
        {{"name", s.scene.name}, {"source", s.source}, {"robots", s.scene.robots.size()}});
  }
  j["strategies"] = strategies;
  j["presets"] = presets;
  j["scenes"] = scenes;
  json params = json::object();
  for (const auto& [name, value] : spec.overrides) params[name] = value;
  j["param_overrides"] = params;
  // Only when a planner declares defaults, so that other comparisons stay byte-identical.
  json declared = json::object();
  for (const auto& [name, defaults] : planner_defaults(spec)) {
    for (const ParamDefault& d : defaults) {
      declared[name][std::string(d.name)] = json::parse(d.json_value);
    }
  }
  if (!declared.empty()) j["planner_param_defaults"] = declared;
}

nlohmann::json json_job(const ExperimentSpec& spec, const StrategiesRun& ran, const JobResult& r,
                        bool timings) {
  using nlohmann::json;
  json o;
  o["scene"] = r.job.scene;
  o["planner"] = spec.planners[r.job.planner];
  o["strategy"] = static_cast<int>(ran[r.job.planner][r.job.strategy]);
  o["preset"] = std::string(preset_name(spec.presets[r.job.preset]));
  for (const ResultField& field : result_fields()) {
    if (field.has(kInCompareJob))
      o[std::string(job_key(field))] = result_json(field, r.run, timings);
  }
  json travel = json::array(), reached = json::array();
  for (const RobotResult& robot : r.run.robots) {
    travel.push_back(robot.travel_time_s);
    reached.push_back(robot.reached);
  }
  o["travel_time_s"] = travel;
  o["reached"] = reached;
  return o;
}

std::string json_output(const ExperimentSpec& spec, const StrategiesRun& ran,
                        const std::vector<JobResult>& results, const ExperimentSummary& sum,
                        bool timings) {
  using nlohmann::json;
  json j;
  json_spec(spec, j);
  json jobs = json::array();
  for (const JobResult& r : results) jobs.push_back(json_job(spec, ran, r, timings));
  j["jobs"] = jobs;
  json rows = json::array();
  for (const SummaryRow& row : sum.rows) {
    json o = {{"planner", spec.planners[row.planner]},
              {"strategy", static_cast<int>(ran[row.planner][row.strategy])},
              {"preset", std::string(preset_name(spec.presets[row.preset]))}};
    for (const SummaryColumn& c : kSummaryColumns) {
      if (!c.json_key.empty()) o[std::string(c.json_key)] = summary_json(c, row, timings);
    }
    rows.push_back(std::move(o));
  }
  j["summary"] = rows;
  json wins = json::array();
  for (const WinMatrix& w : sum.wins) {
    wins.push_back({{"strategy", strategy_entry_json(spec.strategies[w.strategy])},
                    {"preset", std::string(preset_name(spec.presets[w.preset]))},
                    {"wins", w.wins},
                    {"comparable", w.eligible}});
  }
  j["wins"] = wins;
  j["wins_note"] =
      "wins[a][b]: scenes where planner a's total travel time is below planner b's, counted on "
      "the comparable scenes, where both runs were collision-free and all robots arrived";
  return j.dump(1) + "\n";
}

// --- md and csv ---

std::string paper_tables(const ExperimentSpec& spec, const StrategiesRun& ran,
                         const std::vector<JobResult>& results, const CompareOutput& output) {
  const char* executor = spec.box2d ? "Box2D" : "analytic model";
  std::string s;
  for (int g = 0; g < static_cast<int>(spec.strategies.size()); ++g) {
    for (int r = 0; r < static_cast<int>(spec.presets.size()); ++r) {
      const Table t = paper_table(spec, results, g, r, output);
      if (output.for_scripts()) {
        s += "# " + config_label(spec, ran, g, r) + "\n" + csv(t);
      } else {
        s += "### Travel times [s], " + config_label(spec, ran, g, r) + " (" + executor + ")\n\n";
        s += markdown(t) + "\n" + incomplete_note(spec, ran, results, g, r) +
             planner_defaults_note(spec);
      }
    }
  }
  return s;
}

std::string summary_tables(const ExperimentSpec& spec, const StrategiesRun& ran,
                           const std::vector<JobResult>& results, const ExperimentSummary& sum,
                           const CompareOutput& output) {
  const Table t = summary_table(spec, ran, sum, output);
  if (output.for_scripts()) return csv(t);
  const char* executor = spec.box2d ? "Box2D" : "analytic model";
  std::string s = "### " + std::to_string(spec.scenes.size()) + " scenes (" + executor + ")\n\n";
  s += markdown(t) + "\n";
  std::string more;
  for (const SummaryColumn& c : kSummaryColumns) {
    if (!c.in_md && !c.md_head.empty() && (output.timings || !(c.flags & kTiming))) {
      more += (more.empty() ? "" : ", ") + std::string(c.md_head);
    }
  }
  if (!more.empty()) s += "More columns in --format csv or json: " + more + ".\n\n";
  for (int g = 0; g < static_cast<int>(spec.strategies.size()); ++g) {
    for (int r = 0; r < static_cast<int>(spec.presets.size()); ++r) {
      s += incomplete_note(spec, ran, results, g, r);
    }
  }
  s += "T/T_line: a scene's total travel time over its sum of straight-line times. Wins count "
       "scenes where the row's planner has the smaller total travel time T than the column's, "
       "out of the comparable scenes: those where both runs were collision-free and all robots "
       "arrived.\n\n";
  s += planner_defaults_note(spec);
  for (const WinMatrix& w : sum.wins) {
    s += "#### Wins on T, " + config_label(spec, ran, w.strategy, w.preset) + "\n\n";
    s += markdown(win_table(spec, w)) + "\n";
  }
  return s;
}

}  // namespace

std::string format_experiment(const ExperimentSpec& spec, const std::vector<JobResult>& results,
                              const CompareOutput& output) {
  const ExperimentSummary sum = summarize_experiment(spec, results);
  const StrategiesRun ran = strategies_run(spec);
  if (output.format == CompareFormat::json) {
    return json_output(spec, ran, results, sum, output.timings);
  }
  if (output.layout == CompareLayout::paper_table) return paper_tables(spec, ran, results, output);
  return summary_tables(spec, ran, results, sum, output);
}

}  // namespace multinav
