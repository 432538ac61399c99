#pragma once
// Independent runs 0..n-1 over worker threads, with results that do not
// depend on the thread count: run(i) must write only its own slot i.
//
// The one scheduler of the project (hybridsim's several x0 and
// hybrid::simulate_moreau_ensemble): an atomic counter hands out indices
// one by one in increasing order rather than a static partition, because
// run costs differ (resets, stiff phases) and this balances them. When runs
// throw, the exception of the smallest index is rethrown after every worker
// has stopped: indices below a failure are already taken and will finish,
// so the error, too, does not depend on the scheduling.
#include <cstddef>
#include <functional>
#include <vector>

namespace hybrid {

// 0 → std::thread::hardware_concurrency() (1 if unknown), capped at n (at
// least 1). A negative count is the caller's to refuse, with its own message.
int resolved_worker_count(int requested, std::size_t n);

struct ParallelHooks {
  // Called after each finished run with the number finished so far, one
  // call at a time (under a lock), from whichever worker finished it.
  std::function<void(std::size_t done)> on_done;
  // Checked before each run is started; true: start no more runs.
  std::function<bool()> stop;
};

// Runs run(0..n-1) on `workers` threads (the calling thread is one of
// them; threads that cannot be started leave the work to the others, with
// the same results). Returns, per index, whether run(i) was started (all
// nonzero unless stopped or past a failure).
std::vector<char> parallel_for(std::size_t n, int workers, const std::function<void(std::size_t)>& run,
                               const ParallelHooks& hooks = {});

}  // namespace hybrid
