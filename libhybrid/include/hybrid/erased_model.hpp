#pragma once
// A hybrid model seen through function pointers: what the (non-template)
// simulation loop needs. `simulate_with` builds one from a model struct; the
// loop itself is compiled once, in simulate_engine.cpp, which keeps every
// model's instantiation down to two small thunks.
#include <string>
#include <vector>

#include "hybrid/state_set.hpp"

namespace hybrid {

struct ErasedModel {
  int dim = 0;
  std::vector<std::string> component_names;
  StateSet flow_set;  // C
  StateSet jump_set;  // D
  // C or D reads hybrid time: the engine evaluates them at the extended
  // point (x_0 … x_{dim−1}, t, j) of dim + 2 values (state_set.hpp); false:
  // at x itself, as always.
  bool sets_read_hybrid_time = false;
  const void* context = nullptr;
  // f(x, t, j) into dxdt[0..dim): t is the ordinary time, j the jump count
  // of the hybrid time (t, j) at which f is evaluated (HyEQ v3's f(x, t, j);
  // models whose maps do not read them ignore both).
  void (*flow)(const void* context, double t, long j, const double* x, double* dxdt) = nullptr;
  // All successors G(x, t, j), appended to `successors` (dim values each).
  void (*jump)(const void* context, double t, long j, const double* x, std::vector<double>& successors) = nullptr;
  // Optional: throws InvalidArgument for an initial state the model refuses
  // (outside its constraint set, e.g. Ξ̄ of the paper's automata).
  void (*check_initial)(const void* context, const double* x) = nullptr;
  // Optional: the model's rule on C ∩ D for Priority::model.
  bool (*prefers_jump)(const void* context, const double* x) = nullptr;
};

}  // namespace hybrid
