// Admission: the one place where a request to run a scene or to write files is checked before
// any work starts, for every front end (each `multinav` command and the Python module): the run's
// cost against its budgets, and every output against the inputs and the other outputs, against
// special files, and for a name that still fits with its temporary suffix. A request that passes
// has its outputs' stale temporary files swept.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coordination/cost.hpp"
#include "scenes/foundation/file_io.hpp"
#include "tools/run_setup.hpp"

namespace multinav::cli {

/// The files a command reads and writes, each with the option that named it (for messages).
struct FileRequest {
  std::vector<NamedPath> outputs;
  std::vector<NamedPath> inputs;
  /// A frame folder (--frames), empty for none.
  std::string frames_dir;
};

struct AdmittedFiles {
  /// How to stage the frame folder (created when it does not exist yet; one sequence in it).
  StagedFolder frames;
};

/// Checks every output (check_outputs: a regular file or a new one in a writable folder, a name
/// that fits with its temporary suffix, no two the same, none an input) and the frame folder,
/// then sweeps the stale temporary files of each. Throws FileError.
AdmittedFiles admit_files(const FileRequest& request);

/// The budgets of a run: the same defaults for every front end.
struct RunLimits {
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  std::uint64_t max_physics_steps = kDefaultMaxPhysicsSteps;
};

/// What admit_run needs besides the scene and the parameters in force.
struct RunRequest {
  double path_every_s = 0.25;
  /// Whether a report document is built (it is then limited to what `render` reads).
  bool report = true;
  RunLimits limits;
  /// Where the report is written (its free space is checked), empty for nowhere.
  std::string report_path;
};

/// Estimates the run's cost (coordination/cost.hpp) and throws UsageError, naming the scene and
/// what to change, past a budget; FileError when the report could not fit on its disk.
RunCost admit_run(const LoadedScene& scene, const Params& params, const RunRequest& request);

}  // namespace multinav::cli
