#pragma once
// The engine's view of a flow integrator: it advances x' = f(x) one accepted
// step at a time, offers dense output on the last step, and may report guard
// crossings it located itself (CVODE's rootfinding). The engine does the rest:
// it watches the sign of every guard at step ends (and at interior points),
// brackets crossings the integrator did not report, and decides flow/jump.
//
// Back ends live in solvers/ (CVODE, Boost.Odeint); the engine only knows this
// interface, so libhybrid depends on nothing but Eigen.
#include <string>

#include "hybrid/simulation_options.hpp"
#include "hybrid/simulation_result.hpp"

namespace hybrid {

// A type-erased flow problem: right-hand side and guards on raw arrays.
// Function pointers (not std::function) keep the per-call cost to one
// indirect call.
struct FlowProblem {
  int dim = 0;
  int guard_count = 0;
  const void* rhs_context = nullptr;
  void (*rhs)(const void* context, const double* x, double* dxdt) = nullptr;
  // Guard values, scaled as the integrator should see them.
  const void* guard_context = nullptr;
  void (*guards)(const void* context, const double* x, double* g) = nullptr;
  // Per guard: -1 report only falling crossings, +1 only rising, 0 both.
  const int* directions = nullptr;
};

struct StepReport {
  enum class Kind {
    step,         // an accepted step ended at t
    crossing,     // the integrator located a guard crossing at t (state just past it)
    stop_reached, // t equals the requested stop time
    failure,      // the integrator failed; `message` names the flag
  };
  Kind kind = Kind::step;
  double t = 0.0;
  // Start of the accepted internal step that contains t (dense output is
  // valid on [step_begin, t_step_end]).
  double step_begin = 0.0;
  // Left end of the integrator's bracket for a crossing (t is the right end).
  double bracket_lo = 0.0;
  const double* x = nullptr;  // valid until the next call
  // For a crossing: which guards, with direction +1 (rising) / -1 (falling).
  const int* crossed = nullptr;
  std::string message;
};

class FlowIntegrator {
 public:
  virtual ~FlowIntegrator() = default;
  // Begin a flow segment at (t0, x0) that must not pass t_stop.
  virtual void start(const FlowProblem& problem, const SimulationOptions& options, double t0,
                     const double* x0, double t_stop) = 0;
  // Advance to the next accepted step end, located crossing, or t_stop.
  virtual StepReport advance() = 0;
  // Dense output x(t) for t in the last accepted step.
  virtual void interpolate(double t, double* x) = 0;
  // Statistics of the current segment (the engine accumulates them).
  virtual SolverStats segment_stats() const = 0;
  // Human-readable name of the back end ("cvode-bdf", ...).
  virtual std::string name() const = 0;
};

}  // namespace hybrid
