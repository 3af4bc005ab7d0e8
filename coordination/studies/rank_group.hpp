// The processes of one command started K times by an MPI launcher (`mpirun -n K`, `srun`), as a
// group of ranks that share a list of jobs. The interface has no MPI in it: the core builds and
// runs without MPI (MULTINAV_MPI=OFF, or no MPI found), and a group is then one process.
//
// Every rank computes the same list of jobs (the work is deterministic), draws job indices from
// one shared counter (dynamic hand-out: one long job does not hold the others up), and the
// payloads are gathered by job index, so the result never depends on which rank ran a job, nor on
// K. Ranks that wait (for the others' last jobs, for a collective) sleep between polls instead of
// spinning, so that K ranks cost about one process's CPU in total.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace multinav {

/// One job's work: its result as bytes, or nullopt when a stop request ended it early.
using SharedJob = std::function<std::optional<std::string>(int index)>;
/// Polled before every job: 0 to go on, else the number of the signal that asked to stop.
using SharedStop = std::function<int()>;

/// The outcome of RankGroup::share.
struct SharedRun {
  /// One payload per job index, on rank 0 (and on every rank when asked); empty when stopped.
  std::vector<std::string> payloads;
  /// 0; else the signal number of a stop request seen by any rank (the largest), or -1 when a
  /// job ended early without one.
  int stop_signal = 0;
  bool stopped() const { return stop_signal != 0; }
};

/// Thrown on the ranks that did not fail when another rank's job threw; the failing rank rethrows
/// its own exception (and prints its message), the others end quietly with the same exit status.
class PeerRankFailed : public std::runtime_error {
 public:
  PeerRankFailed(int rank, int exit_status)
      : std::runtime_error("rank " + std::to_string(rank) + " failed"),
        rank_(rank),
        exit_status_(exit_status) {}
  int rank() const { return rank_; }
  int exit_status() const { return exit_status_; }

 private:
  int rank_, exit_status_;
};

/// The exit status the command gives for an exception a job threw: 2 for bad input
/// (std::invalid_argument and so InputError), 3 for anything else (an internal error).
int exit_status_of(const std::exception_ptr& error);

class RankGroup {
 public:
  virtual ~RankGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Rank 0 writes the outputs and shows progress.
  bool leader() const { return rank() == 0; }

  /// Runs job(i) once for every i in [0, n) somewhere in the group, with `threads` threads per
  /// rank (in [1, 256]), and gathers the payloads on rank 0 (on every rank when `everywhere`).
  /// Collective: every rank calls it with the same n. When a rank's job throws, no further job
  /// starts, and after the others finished the failing rank rethrows (the lowest failing index
  /// of that rank) and every other rank throws PeerRankFailed. A stop request (`stop`, or a job
  /// returning nullopt) anywhere ends the hand-out on every rank.
  virtual SharedRun share(int n, int threads, const SharedJob& job, bool everywhere,
                          const SharedStop& stop) = 0;

  /// Collective: the largest of the ranks' `status` values (e.g. an exit status after rank 0
  /// wrote the outputs), so that every rank ends with the same one.
  virtual int agree(int status) = 0;

  /// Collective: runs `write` on rank 0 only (the outputs) and lets every rank know how it went:
  /// when it threw, rank 0 rethrows and the other ranks throw PeerRankFailed.
  void leader_does(const std::function<void()>& write);
};

/// A group of one process: share runs the jobs on the thread pool.
std::unique_ptr<RankGroup> local_rank_group();

/// The group this process belongs to: the MPI world when multinav was built with MPI and started
/// by an MPI launcher (its environment says so), else local_rank_group(). MPI is initialised
/// here and finalised when the group is destroyed; call it once, after the command's input was
/// read and checked (bad input then ends every rank the same way before any MPI call).
std::unique_ptr<RankGroup> make_rank_group();

/// Whether this build has MPI (MULTINAV_MPI).
bool built_with_mpi();

}  // namespace multinav
