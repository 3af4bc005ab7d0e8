#include "tools/admission.hpp"

#include "render/render.hpp"
#include "tools/cli_common.hpp"

namespace multinav::cli {

AdmittedFiles admit_files(const FileRequest& request) {
  check_outputs(request.outputs, request.inputs);
  AdmittedFiles out;
  if (!request.frames_dir.empty()) {
    out.frames.dir = request.frames_dir;
    out.frames.create = render::check_frame_folder(request.frames_dir);
    out.frames.sequence_prefix = render::kFrameNamePrefix;
    out.frames.sequence_suffix = render::kFrameNameSuffix;
  }
  for (const NamedPath& output : request.outputs) sweep_temp_files(output.path);
  if (!request.frames_dir.empty() && !out.frames.create) {
    sweep_temp_files(staged_folder_prefix(request.frames_dir));
  }
  return out;
}

RunCost admit_run(const LoadedScene& scene, const Params& params, const RunRequest& request) {
  RunCostOptions cost_options;
  cost_options.path_every_s = request.path_every_s;
  cost_options.report = request.report;
  const RunCost cost = estimate_run_cost(scene.scene, params, cost_options);
  RunBudget budget;
  budget.max_memory_bytes = request.limits.max_memory_bytes;
  budget.max_physics_steps = request.limits.max_physics_steps;
  // Every report a front end builds can be read back by `render` and `view`.
  if (request.report) budget.max_report_bytes = render::kMaxInputBytes;
  const std::string over = check_run_cost(cost, budget);
  if (!over.empty()) throw UsageError(scene.source + ": " + over);
  if (!request.report_path.empty() && cost.report_bytes > free_bytes(request.report_path)) {
    throw FileError(request.report_path + ": the report could reach " +
                    format_bytes(cost.report_bytes) + " but only " +
                    format_bytes(free_bytes(request.report_path)) + " are free there");
  }
  return cost;
}

}  // namespace multinav::cli
