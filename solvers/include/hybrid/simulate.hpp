#pragma once
// hybrid::simulate(model, x0, horizon, options): the one-line entry point,
// event-driven with CVODE (BDF by default; options.method = adams for
// non-stiff flows). See hybrid/simulate_with.hpp for the semantics, and
// simulate_with() to choose another FlowIntegrator.
#include "hybrid/explore.hpp"
#include "hybrid/simulate_with.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"

namespace hybrid {

template <HybridModel M>
SimulationResult simulate(const M& model, const Vec<M::dim>& x0, const Horizon& horizon,
                          const SimulationOptions& options = {}) {
  CvodeIntegrator cvode;
  return simulate_with(model, x0, horizon, options, cvode);
}

// Every maximal solution of a set-valued jump map (see hybrid/explore.hpp).
template <HybridModel M>
ExploreResult explore(const M& model, const Vec<M::dim>& x0, const Horizon& horizon, const ExploreLimits& limits = {},
                      const SimulationOptions& options = {}) {
  CvodeIntegrator cvode;
  return explore_with(model, x0, horizon, options, cvode, limits);
}

}  // namespace hybrid
