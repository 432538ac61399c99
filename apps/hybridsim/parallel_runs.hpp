#pragma once
// Independent runs 0..n-1 over worker threads, with results that do not
// depend on the thread count: run(i) must write only its own slot i.
//
// Why not hybrid::simulate_moreau_ensemble (solvers/ensemble.hpp): it is for
// Moreau runs only and reports nothing until all runs are done; hybridsim
// needs cvode and odeint too, a "k/N solutions done" line, and to stop
// handing out runs after Ctrl-C. The scheduling is the same: an atomic
// counter hands out indices in increasing order, and when runs throw, the
// exception of the smallest index is rethrown after every worker has stopped.
#include <cstddef>
#include <functional>
#include <vector>

namespace hybridsim {

// 0 → std::thread::hardware_concurrency() (1 if unknown), capped at n.
int worker_threads(int requested, std::size_t n);

struct ParallelHooks {
  // Called after each finished run with the number finished so far, one
  // call at a time (under a lock), from whichever worker finished it.
  std::function<void(std::size_t done)> on_done;
  // Checked before each run is started; true: start no more runs.
  std::function<bool()> stop;
};

// Returns, per index, whether run(i) was started (all true unless stopped).
std::vector<bool> run_in_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& run,
                                  const ParallelHooks& hooks = {});

}  // namespace hybridsim
