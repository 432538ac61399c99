#include "hybrid/solvers/ensemble.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <system_error>
#include <thread>

#include "hybrid/errors.hpp"

// Why sharing the model is safe: simulate_moreau reads `model` only through
// const members (dim, B, c, F, A, pid, the StateSets) and calls its function
// pointers and std::function atoms, which are const and, for the catalogue
// models, pure. All mutable state of a run (MoreauStepper's scratch vectors
// and first-step flag, the state buffers and the result; moreau_stepper.hpp,
// moreau_loop.hpp) is created inside that call, and moreau_solver.cpp has no static or global
// mutable state. So runs are independent, and results[i] depends only on
// initial_states[i]: any partition over threads gives the same bits.

namespace hybrid {

namespace {

void validate_states(const ErasedRelayModel& model, const std::vector<std::vector<double>>& states) {
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& x = states[i];
    if (static_cast<int>(x.size()) != model.dim) {
      throw InvalidArgument("initial_states[" + std::to_string(i) + "] has " + std::to_string(x.size()) +
                            " components but the model has dimension " + std::to_string(model.dim));
    }
    for (int k = 0; k < model.dim; ++k) {
      if (!std::isfinite(x[k])) {
        throw InvalidArgument("initial_states[" + std::to_string(i) + "] component " +
                              model.component_names[k] + " is not finite");
      }
    }
  }
}

int worker_count(int requested, std::size_t runs) {
  if (requested < 0) {
    throw InvalidArgument("threads = " + std::to_string(requested) +
                          " is invalid: must be >= 0 (0: std::thread::hardware_concurrency())");
  }
  long n = requested;
  if (n == 0) n = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<int>(std::clamp<long>(n, 1, static_cast<long>(std::max<std::size_t>(runs, 1))));
}

}  // namespace

std::vector<MoreauResult> simulate_moreau_ensemble(const ErasedRelayModel& model,
                                                   const std::vector<std::vector<double>>& initial_states,
                                                   const Horizon& horizon, const MoreauOptions& options,
                                                   int threads) {
  const int workers = worker_count(threads, initial_states.size());
  // Refuse bad input on the calling thread, before any work starts.
  options.validate();
  horizon.validate();
  validate_states(model, initial_states);

  const std::size_t n = initial_states.size();
  std::vector<MoreauResult> results(n);
  std::vector<std::exception_ptr> errors(n);
  // An atomic work counter rather than a static partition: run costs differ
  // (resets, stiff phases), and handing out indices one by one balances them.
  std::atomic<std::size_t> next{0};
  // Smallest failed index so far. Indices are handed out in increasing
  // order, so every index below it is already taken and will finish: the
  // error rethrown is the smallest failing index, whatever the scheduling.
  std::atomic<std::size_t> first_failure{std::numeric_limits<std::size_t>::max()};

  auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= n || i > first_failure.load(std::memory_order_relaxed)) return;
      try {
        results[i] = simulate_moreau(model, initial_states[i], horizon, options);
      } catch (...) {
        errors[i] = std::current_exception();
        std::size_t seen = first_failure.load(std::memory_order_relaxed);
        while (i < seen && !first_failure.compare_exchange_weak(seen, i, std::memory_order_relaxed)) {
        }
      }
    }
  };

  {
    // The calling thread is one of the workers; jthreads join on scope exit,
    // also when starting one fails (then fewer threads share the work, and
    // the results are the same).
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
  return results;
}

}  // namespace hybrid
