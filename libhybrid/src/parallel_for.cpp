#include "hybrid/parallel_for.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>

namespace hybrid {

int resolved_worker_count(int requested, std::size_t n) {
  const long w = requested <= 0 ? static_cast<long>(std::max(1u, std::thread::hardware_concurrency())) : requested;
  return static_cast<int>(std::clamp<long>(w, 1, static_cast<long>(std::max<std::size_t>(n, 1))));
}

std::vector<char> parallel_for(std::size_t n, int workers, const std::function<void(std::size_t)>& run,
                               const ParallelHooks& hooks) {
  // char, not vector<bool>: bits packed in one word would race.
  std::vector<char> started(n, 0);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  // Smallest failed index so far (see the header for why it is the one rethrown).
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
    // jthreads join on scope exit, also when starting one fails.
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<std::size_t>(std::max(workers - 1, 0)));
    try {
      for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    } catch (const std::system_error&) {
    }
    work();
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return started;
}

}  // namespace hybrid
