// The CSV tables of a report: the column tables and the writer they drive.
#include "render/report_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "scenes/foundation/file_io.hpp"

namespace multinav::render {
namespace {

void append_number(double v, std::string& out) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc{}) throw std::logic_error("to_chars: buffer too small");
  out.append(buf, end);
}
void append_int(int v, std::string& out) {
  out += std::to_string(v);
}
void append_optional(const std::optional<double>& v, std::string& out) {
  if (v) append_number(*v, out);
}

constexpr std::array<CsvColumn<PathRow>, 6> kPathColumns{{
    {"robot", "", "robot id (as in the scene)",
     [](const PathRow& r, std::string& out) { append_int(r.robot, out); }},
    {"t_s", "s", "sample time",
     [](const PathRow& r, std::string& out) { append_number(r.sample.t_s, out); }},
    {"x_m", "m", "position x (Box2D's, rounded to 0.1 mm in the report)",
     [](const PathRow& r, std::string& out) { append_number(r.sample.pos.x(), out); }},
    {"y_m", "m", "position y",
     [](const PathRow& r, std::string& out) { append_number(r.sample.pos.y(), out); }},
    {"heading_deg", "deg", "the plan's heading (as in the report's path samples)",
     [](const PathRow& r, std::string& out) { append_number(r.sample.heading_deg, out); }},
    {"speed_m_s", "m/s",
     "central difference of the positions, one-sided at the first and last sample (0 for a "
     "single sample)",
     [](const PathRow& r, std::string& out) { append_number(r.speed_m_s, out); }},
}};

constexpr std::array<CsvColumn<DecisionView>, 9> kDecisionColumns{{
    {"interval", "", "k: the decision holds for t in [k dT, (k+1) dT)",
     [](const DecisionView& d, std::string& out) { append_int(d.interval, out); }},
    {"round", "", "0: the strategy's decision, k > 0: re-pick in decision round k",
     [](const DecisionView& d, std::string& out) { append_int(d.round, out); }},
    {"robot", "", "robot id",
     [](const DecisionView& d, std::string& out) { append_int(d.robot, out); }},
    {"critical", "", "id of its most critical robot; empty for none",
     [](const DecisionView& d, std::string& out) {
       if (d.critical) append_int(*d.critical, out);
     }},
    {"role", "", "free, zero (kept its plan) or partial (yielded)",
     [](const DecisionView& d, std::string& out) {
       out += kRoleNames[static_cast<std::size_t>(d.role)];
     }},
    {"distance_m", "m", "planner input: distance to the critical robot; empty when absent",
     [](const DecisionView& d, std::string& out) { append_optional(d.distance_m, out); }},
    {"angle_deg", "deg", "planner input: signed angle from the goal line to the critical robot",
     [](const DecisionView& d, std::string& out) { append_optional(d.angle_deg, out); }},
    {"deviation_deg", "deg", "final heading relative to the goal line",
     [](const DecisionView& d, std::string& out) { append_optional(d.deviation_deg, out); }},
    {"accel", "m/s^2", "the acceleration the robot took",
     [](const DecisionView& d, std::string& out) { append_optional(d.accel, out); }},
}};

constexpr std::array<CsvColumn<ContactView>, 5> kContactColumns{{
    {"t_s", "s", "when the contact began",
     [](const ContactView& c, std::string& out) { append_number(c.t_s, out); }},
    {"a", "", "robot id", [](const ContactView& c, std::string& out) { append_int(c.a, out); }},
    {"b", "", "the other robot's id, or `wall`",
     [](const ContactView& c, std::string& out) {
       if (c.b) {
         append_int(*c.b, out);
       } else {
         out += "wall";
       }
     }},
    {"x_m", "m", "contact point x",
     [](const ContactView& c, std::string& out) { append_number(c.point.x(), out); }},
    {"y_m", "m", "contact point y",
     [](const ContactView& c, std::string& out) { append_number(c.point.y(), out); }},
}};

template <class Row>
void append_header(std::span<const CsvColumn<Row>> columns, std::string& out) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) out += ',';
    out += columns[i].name;
  }
  out += '\n';
}

template <class Row>
void append_row(std::span<const CsvColumn<Row>> columns, const Row& row, std::string& out) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) out += ',';
    columns[i].append(row, out);
  }
  out += '\n';
}

template <class Row, class Rows>
std::string table_csv(std::span<const CsvColumn<Row>> columns, const Rows& rows) {
  std::string out;
  append_header(columns, out);
  for (const Row& row : rows) append_row(columns, row, out);
  return out;
}

template <class Row>
void append_markdown(std::string_view title, std::span<const CsvColumn<Row>> columns,
                     std::string& out) {
  out += title;
  out += "\n\n| column | unit | meaning |\n|---|---|---|\n";
  for (const CsvColumn<Row>& c : columns) {
    out += "| `" + std::string(c.name) + "` | " + (c.unit.empty() ? "-" : std::string(c.unit)) +
           " | " + std::string(c.meaning) + " |\n";
  }
}

}  // namespace

std::span<const CsvColumn<PathRow>> path_columns() {
  return kPathColumns;
}
std::span<const CsvColumn<DecisionView>> decision_columns() {
  return kDecisionColumns;
}
std::span<const CsvColumn<ContactView>> contact_columns() {
  return kContactColumns;
}

std::vector<double> path_speeds_m_s(const RobotReportView& robot) {
  const std::vector<PathSampleView>& path = robot.path;
  std::vector<double> speeds(path.size(), 0.0);
  if (path.size() < 2) return speeds;
  const auto difference = [&](std::size_t from, std::size_t to) {
    // parse_report guarantees strictly increasing times, so the divisor is positive.
    return (path[to].pos - path[from].pos).norm() / (path[to].t_s - path[from].t_s);
  };
  const std::size_t last = path.size() - 1;
  speeds[0] = difference(0, 1);
  for (std::size_t i = 1; i < last; ++i) speeds[i] = difference(i - 1, i + 1);
  speeds[last] = difference(last - 1, last);
  return speeds;
}

std::string paths_csv(const ReportView& report) {
  std::string out;
  append_header(path_columns(), out);
  for (const RobotReportView& robot : report.robots) {
    const std::vector<double> speeds = path_speeds_m_s(robot);
    for (std::size_t i = 0; i < robot.path.size(); ++i) {
      append_row(path_columns(), PathRow{robot.id, robot.path[i], speeds[i]}, out);
    }
  }
  return out;
}

std::string decisions_csv(const ReportView& report) {
  return table_csv(decision_columns(), report.decisions);
}

std::string contacts_csv(const ReportView& report) {
  return table_csv(contact_columns(), report.contacts);
}

void write_report_csvs(const ReportView& report, const CsvOutputs& outputs) {
  StagedOutputs staged;
  try {
    if (!outputs.paths.empty()) staged.write(outputs.paths, paths_csv(report));
    if (!outputs.decisions.empty()) staged.write(outputs.decisions, decisions_csv(report));
    if (!outputs.contacts.empty()) staged.write(outputs.contacts, contacts_csv(report));
    staged.commit();
  } catch (const FileError& e) {
    throw FileError(staged.translate(e.what()));  // name the file the user asked for
  }
}

std::string markdown_csv_columns() {
  std::string out;
  append_markdown("Paths (`--csv`), one row per robot per path sample:", path_columns(), out);
  out += '\n';
  append_markdown("Decisions (`--decisions-csv`), one row per decision:", decision_columns(), out);
  out += '\n';
  append_markdown("Contacts (`--contacts-csv`), one row per recorded contact:", contact_columns(),
                  out);
  return out;
}

}  // namespace multinav::render
