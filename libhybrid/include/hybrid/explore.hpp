#pragma once
// explore(): every maximal solution of a hybrid system whose jump map is
// set-valued, up to the horizon's J and a bound on the number of solutions.
//
// A solution is identified by the successor it takes at each jump where G(x)
// has several elements. explore() runs the first-successor solution, then
// re-runs from the start for every untried alternative at every branch point
// (depth first, so the order is the lexicographic order of the choices).
// Re-running shared prefixes costs time but keeps the engine stateless, and
// each solution is exactly what simulate() would return with those choices.
#include <string>
#include <vector>

#include "hybrid/simulate_with.hpp"

namespace hybrid {

struct ExploreLimits {
  long max_solutions = 1000;
  // Branch on C ∩ D as well (flow or jump), not only on G's successors: the
  // solutions of the hybrid inclusion regardless of the priority option.
  bool branch_on_priority = false;
  void validate() const;
};

struct ExploredSolution {
  SimulationResult result;
  std::vector<int> choices;  // successor index at each branching jump, in order
};

struct ExploreResult {
  std::vector<ExploredSolution> solutions;
  // True when max_solutions cut the enumeration (more solutions exist).
  bool truncated = false;
  std::string message;
};

ExploreResult explore_erased(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                             const SimulationOptions& options, FlowIntegrator& integrator, const ExploreLimits& limits);

template <HybridModel M>
ExploreResult explore_with(const M& model, const Vec<M::dim>& x0, const Horizon& horizon,
                           const SimulationOptions& options, FlowIntegrator& integrator,
                           const ExploreLimits& limits = {}) {
  return explore_erased(erase(model), std::span<const double>(x0.data(), M::dim), horizon, options, integrator, limits);
}

}  // namespace hybrid
