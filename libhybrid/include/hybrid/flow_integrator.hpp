#pragma once
// The engine's view of a flow integrator: it advances x' = f(x) one accepted
// step at a time and offers dense output on the last step. The engine does
// the rest: it watches the truth of every guard atom at step ends (and at
// interior points), brackets a change on the dense output, and decides
// flow/jump. (The integrator's own rootfinding is not used: every crossing
// was located twice with it. A later issue brings it back, designed as a
// part of this interface.)
//
// Back ends live in solvers/ (CVODE, Boost.Odeint); the engine only knows this
// interface, so libhybrid depends on nothing but Eigen.
#include <string>

#include "hybrid/simulation_options.hpp"
#include "hybrid/simulation_result.hpp"

namespace hybrid {

// A type-erased flow problem: the right-hand side on raw arrays. A function
// pointer (not std::function) keeps the per-call cost to one indirect call.
// The rhs is f(x, t, j): t is the integrator's (stage) time, j the jump
// count of the segment, constant while it flows.
struct FlowProblem {
  int dim = 0;
  long j = 0;
  const void* rhs_context = nullptr;
  void (*rhs)(const void* context, double t, long j, const double* x, double* dxdt) = nullptr;
};

// Why a back end failed, so the engine maps failures to termination causes
// without reading message text (the message is for people).
enum class FlowFailure {
  none,
  nonfinite_rhs,    // f(x) was not finite: the flow map, not the solver, is at fault
  nonfinite_state,  // the step produced a non-finite state from a finite f
  too_much_work,    // more than max_internal_steps in one segment
  error_test,       // the local error test failed repeatedly (step size control gave up)
  convergence,      // the nonlinear (corrector) iteration failed repeatedly
  step_too_small,   // the step size fell below the engine's time resolution
  other,
};

struct StepReport {
  enum class Kind {
    step,          // an accepted step ended at t
    stop_reached,  // t equals the requested stop time
    failure,       // the integrator failed: `failure` says why, `message` names the flag
  };
  Kind kind = Kind::step;
  FlowFailure failure = FlowFailure::none;
  double t = 0.0;
  // Start of the accepted internal step that contains t (dense output is
  // valid on [step_begin, t]).
  double step_begin = 0.0;
  const double* x = nullptr;  // valid until the next call
  std::string message;
};

class FlowIntegrator {
 public:
  virtual ~FlowIntegrator() = default;
  // Begin a flow segment at (t0, x0) that must not pass t_stop.
  virtual void start(const FlowProblem& problem, const SimulationOptions& options, double t0, const double* x0,
                     double t_stop) = 0;
  // Advance to the next accepted step end or t_stop.
  virtual StepReport advance() = 0;
  // Dense output x(t) for t in the last accepted step.
  virtual void interpolate(double t, double* x) = 0;
  // Statistics of the current segment (the engine accumulates them).
  virtual SolverStats segment_stats() const = 0;
  // Human-readable name of the back end ("cvode-bdf", ...).
  virtual std::string name() const = 0;
};

}  // namespace hybrid
