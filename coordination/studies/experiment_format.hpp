// Experiments, the third part: the text `multinav compare` writes, md for people, csv and json
// for scripts, in the paper's Table 1 layout or as the many-scene summary.
#pragma once

#include <string>
#include <vector>

#include "coordination/studies/experiment.hpp"

namespace multinav {

/// Output formats of `multinav compare`.
enum class CompareFormat { md, csv, json };
/// Layouts: the paper's Table 1 (robot rows, a column per (scene, planner), one table per
/// (strategy, preset)) or the many-scene summary.
enum class CompareLayout { paper_table, summary };

struct CompareOutput {
  CompareFormat format = CompareFormat::md;
  CompareLayout layout = CompareLayout::summary;
  /// Include CPU timings (false: identical runs give byte-identical output).
  bool timings = true;
  /// Whether the text is for scripts (csv, json: names like all_arrived, plain numbers) rather
  /// than for people (md: "all arrived", percentages, "(not arrived)" marks).
  bool for_scripts() const { return format != CompareFormat::md; }
};

/// The text `multinav compare` writes.
std::string format_experiment(const ExperimentSpec& spec, const std::vector<JobResult>& results,
                              const CompareOutput& output);

}  // namespace multinav
