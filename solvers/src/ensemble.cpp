#include "hybrid/solvers/ensemble.hpp"

#include <cmath>
#include <string>

#include "hybrid/errors.hpp"
#include "hybrid/parallel_for.hpp"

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
        throw InvalidArgument("initial_states[" + std::to_string(i) + "] component " + model.component_names[k] +
                              " is not finite");
      }
    }
  }
}

int worker_count(int requested, std::size_t runs) {
  if (requested < 0) {
    throw InvalidArgument("threads = " + std::to_string(requested) +
                          " is invalid: must be >= 0 (0: std::thread::hardware_concurrency())");
  }
  return resolved_worker_count(requested, runs);
}

}  // namespace

std::vector<MoreauResult> simulate_moreau_ensemble(const ErasedRelayModel& model,
                                                   const std::vector<std::vector<double>>& initial_states,
                                                   const Horizon& horizon, const MoreauOptions& options, int threads) {
  const int workers = worker_count(threads, initial_states.size());
  // Refuse bad input on the calling thread, before any work starts.
  options.validate();
  horizon.validate();
  validate_states(model, initial_states);

  std::vector<MoreauResult> results(initial_states.size());
  // One scheduler for the project (parallel_for.hpp): indices in increasing
  // order, the smallest failing index's error rethrown.
  parallel_for(initial_states.size(), workers,
               [&](std::size_t i) { results[i] = simulate_moreau(model, initial_states[i], horizon, options); });
  return results;
}

}  // namespace hybrid
