#include "hybridsim/parallel_runs.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>

#include "hybrid/errors.hpp"

namespace hybridsim {

int worker_threads(int requested, std::size_t n) {
  if (requested < 0) {
    throw hybrid::InvalidArgument("--threads = " + std::to_string(requested) +
                                  " is invalid: must be >= 0 (0: one per core)");
  }
  long w = requested == 0 ? static_cast<long>(std::max(1u, std::thread::hardware_concurrency())) : requested;
  return static_cast<int>(std::clamp<long>(w, 1, static_cast<long>(std::max<std::size_t>(n, 1))));
}

std::vector<bool> run_in_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& run,
                                  const ParallelHooks& hooks) {
  const int workers = worker_threads(threads, n);
  // vector<bool> packs bits: concurrent writes to neighbours would race.
  std::vector<char> started(n, 0);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> first_failure{std::numeric_limits<std::size_t>::max()};
  std::mutex done_mutex;
  std::size_t done = 0;

  auto work = [&] {
    for (;;) {
      if (hooks.stop && hooks.stop()) return;
      const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
      // Past a failure nothing new starts (its error wins anyway).
      if (i >= n || i > first_failure.load(std::memory_order_relaxed)) return;
      started[i] = 1;
      try {
        run(i);
      } catch (...) {
        errors[i] = std::current_exception();
        std::size_t seen = first_failure.load(std::memory_order_relaxed);
        while (i < seen && !first_failure.compare_exchange_weak(seen, i, std::memory_order_relaxed)) {
        }
      }
      if (hooks.on_done) {
        const std::lock_guard<std::mutex> lock(done_mutex);
        hooks.on_done(++done);
      }
    }
  };

  {
    // The calling thread is one of the workers; jthreads join on scope exit,
    // also when starting one fails (fewer threads, the same results).
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<std::size_t>(workers - 1));
    try {
      for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    } catch (const std::system_error&) {
    }
    work();
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return std::vector<bool>(started.begin(), started.end());
}

}  // namespace hybridsim
