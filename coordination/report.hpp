// The run report (docs/report-format.md): the contract later tools and users build on.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "coordination/report_format.hpp"
#include "coordination/run.hpp"

namespace multinav {

/// What the report records about how the run was made.
struct ReportHeader {
  std::string planner;
  Strategy strategy = Strategy::two;
  Preset preset = Preset::safe;
  /// Write planning_cpu_s and physics_cpu_s (true) or null (false: byte-identical reports).
  bool timings = true;
};

nlohmann::json report_to_json(const Scene& scene, const Params& params, const ReportHeader& header,
                              const RunResult& result);

/// Serialises a report as it is written to files: 1-space indentation, paths one sample per line.
std::string report_text(const nlohmann::json& report);

}  // namespace multinav
