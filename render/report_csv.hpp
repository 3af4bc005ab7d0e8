// CSV tables of a saved report for pandas, R or a spreadsheet (`multinav export`): the robots'
// path samples, the decisions and the contacts. Each table's columns (name, unit, meaning, how the
// cell is made) are declared once, in report_csv.cpp: they make the header row, every row and the
// docs section (docs/report-format.md, kept equal by a test).
//
// Numbers are the shortest text that reads back as the same double (std::to_chars), so the same
// report gives the same bytes. Cells are never quoted: every cell is a number, an id, a role name
// or empty (an absent value).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "render/render.hpp"

namespace multinav::render {

/// One path sample of one robot, with the speed derived from the robot's positions.
struct PathRow {
  int robot = 0;
  PathSampleView sample;
  double speed_m_s = 0.0;
};

/// A column of a CSV table: its header name, its unit ("" for none), what it holds, and how a row
/// appends its cell.
template <class Row>
struct CsvColumn {
  std::string_view name;
  std::string_view unit;
  std::string_view meaning;
  void (*append)(const Row& row, std::string& out);
};

std::span<const CsvColumn<PathRow>> path_columns();
std::span<const CsvColumn<DecisionView>> decision_columns();
std::span<const CsvColumn<ContactView>> contact_columns();

/// A robot's speed at each path sample [m/s]: central differences of the positions,
/// |p[i+1] - p[i-1]| / (t[i+1] - t[i-1]), one-sided at the first and last sample, 0 for a path of
/// one sample.
std::vector<double> path_speeds_m_s(const RobotReportView& robot);

/// The tables as CSV text: a header row, then one row per path sample (robots in report order,
/// samples in time order), per decision or per contact, in the report's order; "\n" line ends.
std::string paths_csv(const ReportView& report);
std::string decisions_csv(const ReportView& report);
std::string contacts_csv(const ReportView& report);

/// Where the tables go; any may be empty, not all.
struct CsvOutputs {
  std::string paths, decisions, contacts;
};

/// Writes the requested tables together: all appear or none does (StagedOutputs). Throws
/// FileError naming the file asked for.
void write_report_csvs(const ReportView& report, const CsvOutputs& outputs);

/// The docs section: one markdown table of the columns of each CSV.
std::string markdown_csv_columns();

}  // namespace multinav::render
