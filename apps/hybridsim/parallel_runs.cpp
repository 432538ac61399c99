#include "hybridsim/parallel_runs.hpp"

#include <string>

#include "hybrid/errors.hpp"

namespace hybridsim {

int worker_threads(int requested, std::size_t n) {
  if (requested < 0) {
    throw hybrid::InvalidArgument("--threads = " + std::to_string(requested) +
                                  " is invalid: must be >= 0 (0: one per core)");
  }
  return hybrid::resolved_worker_count(requested, n);
}

std::vector<bool> run_in_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& run,
                                  const ParallelHooks& hooks) {
  const std::vector<char> started = hybrid::parallel_for(n, worker_threads(threads, n), run, hooks);
  return std::vector<bool>(started.begin(), started.end());
}

}  // namespace hybridsim
