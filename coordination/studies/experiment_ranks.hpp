// `mpirun -n K multinav compare`: an experiment's jobs handed out among the ranks of a RankGroup
// (coordination/studies/rank_group.hpp) and gathered on rank 0 by job index, so the results,
// and so compare's output without timings, are those of one process whatever K.
#pragma once

#include <string>
#include <string_view>

#include "coordination/studies/experiment.hpp"
#include "coordination/studies/rank_group.hpp"

namespace multinav {

/// A job's result as bytes and back, every number bit for bit: what one rank sends rank 0.
/// Decisions are not carried (an experiment's runs record none: encoding a result with any
/// throws std::logic_error).
std::string encode_job_result(const JobResult& result);
/// Throws std::logic_error for bytes encode_job_result did not write.
JobResult decode_job_result(std::string_view bytes);

/// run_experiment over the ranks of `group`: each rank runs the jobs it draws with `threads`
/// threads, rank 0 gets every result (the others an empty, complete run). A group of one rank
/// is run_experiment itself. Collective: every rank calls it with the same spec. `progress`
/// runs on rank 0 only and counts the jobs handed out to the group; a stop request on any rank
/// ends every rank's runs at their next interval (no further job starts) and the run is
/// incomplete on every rank. A failing job: see RankGroup::share.
ExperimentRun run_experiment_shared(const ExperimentSpec& spec, int threads, RankGroup& group,
                                    const ExperimentProgress& progress = {},
                                    const ExperimentStop& stop = {});

}  // namespace multinav
