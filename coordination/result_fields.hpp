// A run's summary numbers as one declared table of fields (in the style of the option tables of
// scenes/foundation/options.hpp): the report, compare's jobs (json) and paper-table rows (md,
// csv) and the Python module's Result attributes all walk its rows, so a summary field, its names
// and how it is shown are written in one place.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "coordination/run.hpp"

namespace multinav {

/// One summary value of a run: a flag, a count, a number, or a list (a JSON array of objects,
/// robots named by their ids, as the report writes it).
using ResultValue = std::variant<bool, int, double, nlohmann::json>;

/// Where a field is written and how (a bit set).
enum ResultFlag : std::uint8_t {
  /// The report (docs/report-format.md) and the Python Result's attributes.
  kInReport = 1u << 0,
  /// Each job of `multinav compare --format json`.
  kInCompareJob = 1u << 1,
  /// A row of compare's paper table (md and csv), in the table's order.
  kInPaperTable = 1u << 2,
  /// A CPU time: null without timings (report, compare's json), no paper-table row then.
  kTiming = 1u << 3,
  /// A non-finite value is null in the report and compare's json.
  kFiniteOrNull = 1u << 4,
  /// A list written only when it is not empty, so that a report without one reads as before
  /// (the Python Result has it always).
  kOmitWhenEmpty = 1u << 5,
};

/// How a field shows as a row of compare's paper table: its labels (md for people, csv for
/// scripts), decimals and the factor a number is shown at (1e3: milliseconds); booleans show as
/// yes / no.
struct PaperTableRow {
  std::string_view md_label, csv_label;
  int digits = 0;
  double scale = 1.0;
};

struct ResultField {
  /// The report's key and the Python attribute; compare's json key unless job_key says otherwise.
  std::string_view name;
  /// A RunResult member, or a value derived from the whole result.
  std::variant<bool RunResult::*, int RunResult::*, double RunResult::*,
               ResultValue (*)(const RunResult&)>
      value;
  std::uint8_t flags = kInReport;
  PaperTableRow table = {};
  /// compare's json key, when it differs from `name` (kept so compare's output stays as it was).
  std::string_view job_key = {};

  bool has(ResultFlag flag) const { return (flags & flag) != 0; }
};

/// Every field, in the paper table's row order.
std::span<const ResultField> result_fields();

ResultValue result_value(const ResultField& field, const RunResult& result);

/// The value as the report and compare's json write it (`timings` false: CPU times are null).
nlohmann::json result_json(const ResultField& field, const RunResult& result, bool timings);

/// Whether the report and compare's json write the field for this result (kOmitWhenEmpty).
bool result_written(const ResultField& field, const RunResult& result);

/// The key compare's json gives the field.
inline std::string_view job_key(const ResultField& field) {
  return field.job_key.empty() ? field.name : field.job_key;
}

/// Violations summed over the robots.
int total_violations(const RunResult& result);

/// T / sum of straight-line times (NaN when that sum is 0).
double travel_time_ratio(const RunResult& result);

/// RunResult::stuck as the report's `stuck` list: {id, position, since_s, behind: [ids]} per
/// robot (docs/report-format.md).
nlohmann::json stuck_json(const RunResult& result);

}  // namespace multinav
