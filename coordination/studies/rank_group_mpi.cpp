// The MPI world as a RankGroup (built when MULTINAV_MPI finds MPI). Jobs are drawn from a counter
// in a one-sided window on rank 0 (MPI_Fetch_and_op: no rank has to serve the others, so rank 0
// works like every other rank); a second word of the window is the group's stop/failure flag.
// Every wait is a nonblocking call tested between short sleeps: Open MPI's blocking calls spin,
// and K spinning ranks on a shared machine would cost K processes' CPU for one's work.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

#include "coordination/studies/rank_group.hpp"
#include "scenes/foundation/parallel.hpp"

namespace multinav {
namespace {

/// Between two tests of a pending request: short enough to add little latency to a collective,
/// long enough that a waiting rank uses almost no CPU.
constexpr auto kPollSleep = std::chrono::microseconds(500);

void wait_sleeping(MPI_Request& request) {
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(kPollSleep);
  }
}

/// What a rank says about its part of a share: its state, stop signal and payload bytes.
enum RankState : std::int64_t { kRankOk = 0, kRankStopped = 1, kRankFailed = 2 };
struct RankReport {
  std::int64_t state = kRankOk, stop_signal = 0, exit_status = 0, bytes = 0;
};

void append_bytes(std::string& out, const void* data, std::size_t size) {
  out.append(static_cast<const char*>(data), size);
}

class MpiRankGroup final : public RankGroup {
 public:
  MpiRankGroup() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    if (provided < MPI_THREAD_SERIALIZED) {
      MPI_Abort(MPI_COMM_WORLD, 3);  // threads inside each rank need serialized MPI calls
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiRankGroup() override {
    // Unwinding from an exception the other ranks did not agree on (a rank-local failure between
    // two collectives): they would wait for this rank forever, so the job ends here.
    if (std::uncaught_exceptions() > 0 && !failure_agreed_) MPI_Abort(MPI_COMM_WORLD, 3);
    MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  SharedRun share(int n, int threads, const SharedJob& job, bool everywhere,
                  const SharedStop& stop) override {
    MPI_Win win;
    std::int64_t* words = nullptr;
    const MPI_Aint window_bytes = rank_ == 0 ? 2 * sizeof(std::int64_t) : 0;
    MPI_Win_allocate(window_bytes, sizeof(std::int64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &words,
                     &win);
    if (rank_ == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
      words[0] = 0;  // the next job index
      words[1] = 0;  // the group's flag: 0, kRankStopped or kRankFailed
      MPI_Win_unlock(0, win);
    }
    barrier();
    MPI_Win_lock_all(MPI_MODE_NOCHECK, win);

    std::mutex mutex;  // MPI_THREAD_SERIALIZED: one thread at a time calls MPI; guards the below
    std::string mine;  // [int32 index][int64 size][bytes] per job this rank ran
    RankReport report;
    int error_index = n;
    std::exception_ptr error;
    auto raise_flag = [&](std::int64_t flag) {
      std::int64_t old = 0;
      MPI_Fetch_and_op(&flag, &old, MPI_INT64_T, 0, 1, MPI_MAX, win);
      MPI_Win_flush(0, win);
    };
    // The next index for this rank, or -1 when the jobs are all handed out or the group stops.
    auto draw = [&]() -> int {
      std::lock_guard<std::mutex> lock(mutex);
      if (report.state == kRankOk && stop) {
        if (const int sig = stop()) {
          report.state = kRankStopped;
          report.stop_signal = sig;
          raise_flag(kRankStopped);
        }
      }
      if (report.state != kRankOk) return -1;
      std::int64_t flag = 0, one = 1, index = 0;
      MPI_Fetch_and_op(nullptr, &flag, MPI_INT64_T, 0, 1, MPI_NO_OP, win);
      MPI_Win_flush(0, win);
      if (flag != 0) return -1;
      MPI_Fetch_and_op(&one, &index, MPI_INT64_T, 0, 0, MPI_SUM, win);
      MPI_Win_flush(0, win);
      return index < n ? static_cast<int>(index) : -1;
    };
    parallel_for(threads, threads, [&](int) {
      for (int i = draw(); i >= 0; i = draw()) {
        std::optional<std::string> payload;
        try {
          payload = job(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (i < error_index) {
            error_index = i;
            error = std::current_exception();
          }
          if (report.state != kRankFailed) {
            report.state = kRankFailed;
            raise_flag(kRankFailed);
          }
          return;
        }
        std::lock_guard<std::mutex> lock(mutex);
        if (!payload) {
          if (report.state == kRankOk) {
            report.state = kRankStopped;
            report.stop_signal = stop ? stop() : 0;
            raise_flag(kRankStopped);
          }
          return;
        }
        const std::int32_t index = i;
        const std::int64_t size = static_cast<std::int64_t>(payload->size());
        append_bytes(mine, &index, sizeof index);
        append_bytes(mine, &size, sizeof size);
        mine += *payload;
      }
    });
    MPI_Win_unlock_all(win);
    if (error) report.exit_status = exit_status_of(error);
    report.bytes = static_cast<std::int64_t>(mine.size());

    // Every rank learns every rank's state and payload size.
    std::vector<RankReport> reports(static_cast<std::size_t>(size_));
    MPI_Request request;
    MPI_Iallgather(&report, 4, MPI_INT64_T, reports.data(), 4, MPI_INT64_T, MPI_COMM_WORLD,
                   &request);
    wait_sleeping(request);
    SharedRun out;
    int failed_rank = -1, failed_status = 0;
    bool any_stopped = false;
    for (int r = 0; r < size_; ++r) {
      const RankReport& rr = reports[static_cast<std::size_t>(r)];
      if (rr.state == kRankFailed && failed_rank < 0) {
        failed_rank = r;
        failed_status = static_cast<int>(rr.exit_status);
      }
      if (rr.state == kRankStopped) {
        any_stopped = true;
        out.stop_signal = std::max(out.stop_signal, static_cast<int>(rr.stop_signal));
      }
    }
    if (failed_rank >= 0 || any_stopped) {
      MPI_Win_free(&win);
      if (failed_rank >= 0) {
        failure_agreed_ = true;
        if (error) std::rethrow_exception(error);
        throw PeerRankFailed(failed_rank, failed_status);
      }
      if (out.stop_signal == 0) out.stop_signal = -1;
      return out;
    }

    // The payloads, to rank 0 (or to everyone); int counts: a share is far below 2 GiB.
    std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(counts.size());
    long long total = 0;
    for (int r = 0; r < size_; ++r) {
      counts[static_cast<std::size_t>(r)] = static_cast<int>(reports[r].bytes);
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += reports[r].bytes;
    }
    std::string all;
    if (everywhere || rank_ == 0) all.resize(static_cast<std::size_t>(total));
    if (everywhere) {
      MPI_Iallgatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(),
                      counts.data(), offsets.data(), MPI_BYTE, MPI_COMM_WORLD, &request);
    } else {
      MPI_Igatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(), counts.data(),
                   offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD, &request);
    }
    wait_sleeping(request);
    MPI_Win_free(&win);
    if (!everywhere && rank_ != 0) return out;
    out.payloads.assign(static_cast<std::size_t>(n), std::string());
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    for (std::size_t at = 0; at < all.size();) {
      std::int32_t index = 0;
      std::int64_t size = 0;
      std::memcpy(&index, all.data() + at, sizeof index);
      std::memcpy(&size, all.data() + at + sizeof index, sizeof size);
      at += sizeof index + sizeof size;
      out.payloads[static_cast<std::size_t>(index)] =
          all.substr(at, static_cast<std::size_t>(size));
      seen[static_cast<std::size_t>(index)] = 1;
      at += static_cast<std::size_t>(size);
    }
    for (char s : seen) {
      if (!s) throw std::logic_error("rank group: a job's payload is missing after the gather");
    }
    return out;
  }

  int agree(int status) override {
    int out = status;
    MPI_Request request;
    MPI_Iallreduce(&status, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &request);
    wait_sleeping(request);
    failure_agreed_ = failure_agreed_ || out != 0;
    return out;
  }

 private:
  void barrier() {
    MPI_Request request;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    wait_sleeping(request);
  }

  int rank_ = 0, size_ = 1;
  bool failure_agreed_ = false;
};

/// Whether an MPI launcher started this process (Open MPI's mpirun, PMI or PMIx under Slurm's
/// srun): a program started by hand stays one process and never initialises MPI.
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

}  // namespace

std::unique_ptr<RankGroup> make_rank_group() {
  if (!launched_by_mpi()) return local_rank_group();
  return std::make_unique<MpiRankGroup>();
}

bool built_with_mpi() {
  return true;
}

}  // namespace multinav
