#include "coordination/studies/rank_group.hpp"

#include <exception>
#include <mutex>

#include "scenes/foundation/parallel.hpp"

namespace multinav {

int exit_status_of(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::invalid_argument&) {
    return 2;
  } catch (...) {
    return 3;
  }
}

void RankGroup::leader_does(const std::function<void()>& write) {
  std::exception_ptr error;
  int status = 0;
  if (leader()) {
    try {
      write();
    } catch (...) {
      error = std::current_exception();
      status = exit_status_of(error);
    }
  }
  status = agree(status);
  if (error) std::rethrow_exception(error);
  if (status != 0) throw PeerRankFailed(0, status);
}

namespace {

class LocalRankGroup final : public RankGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }

  SharedRun share(int n, int threads, const SharedJob& job, bool, const SharedStop& stop) override {
    SharedRun out;
    std::vector<std::optional<std::string>> payloads(static_cast<std::size_t>(n));
    std::mutex mutex;  // guards the stop signal and the first error
    int stop_signal = 0, error_index = n;
    std::exception_ptr error;
    parallel_for(n, threads, [&](int i) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (stop && stop_signal == 0) stop_signal = stop();
        if (stop_signal != 0 || error) return;
      }
      try {
        payloads[i] = job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (i < error_index) {
          error_index = i;
          error = std::current_exception();
        }
        return;
      }
      if (!payloads[i]) {
        std::lock_guard<std::mutex> lock(mutex);
        if (stop_signal == 0) stop_signal = stop ? stop() : 0;
        // A job that ended early without a signal (its own stop rule) still ends the hand-out.
        if (stop_signal == 0) stop_signal = -1;
      }
    });
    if (error) std::rethrow_exception(error);
    out.stop_signal = stop_signal;
    if (out.stopped()) return out;
    out.payloads.reserve(payloads.size());
    for (auto& p : payloads) out.payloads.push_back(std::move(*p));
    return out;
  }

  int agree(int status) override { return status; }
};

}  // namespace

std::unique_ptr<RankGroup> local_rank_group() {
  return std::make_unique<LocalRankGroup>();
}

}  // namespace multinav
