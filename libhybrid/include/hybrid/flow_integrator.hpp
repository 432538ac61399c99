#pragma once
// The engine's view of a flow integrator: it advances x' = f(x) one accepted
// step at a time and offers dense output (and its derivative) on the last
// step. A back end that can locate events itself (CVODE's rootfinding) is
// handed the event functions r_k(x) of the problem with their directions and
// stops at every sign change it finds (StepReport::Kind::root); the engine
// decides what a change means (flow on, jump, leave C). What a back end
// cannot see, the engine finds on the dense output: a change between step
// ends that was not reported (a function exactly zero at the start, which
// CVODE marks inactive), and a guard that enters and leaves its set inside
// one step (an interior extremum, found from the derivative at the step's
// ends). A back end without event location (Odeint) reports only steps; the
// engine then compares the atoms' truths at step ends and brackets a change
// itself (engine/event_locator.hpp).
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
  // Event functions for a back end that locates events (locates_events()):
  // events(event_context, t, x, r) writes r_0 … r_{event_count−1}; direction k
  // is +1 (report only rising crossings of r_k), −1 (only falling) or 0
  // (both). The values must be continuous in x along the flow. The engine
  // keeps the functions and directions fixed for a whole simulation (one
  // per set, guard_bank.hpp), so a back end may register them once and keep
  // them across restarts; it re-registers when the count, the directions or
  // the context change.
  int event_count = 0;
  const void* event_context = nullptr;
  void (*events)(const void* context, double t, const double* x, double* r) = nullptr;
  const int* event_directions = nullptr;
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
    root,          // an event function changed sign at t (inside the last step); `roots` says which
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
  // Kind::root: roots[k] is +1 (r_k rose through 0), −1 (fell) or 0, for each
  // event function; t is the after-crossing end of the back end's bracket.
  const int* roots = nullptr;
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
  // Its derivative x'(t) on the last accepted step (the engine's grazing
  // check reads the guards' rates at checkpoints from it).
  virtual void interpolate_derivative(double t, double* dxdt) = 0;
  // True when the back end locates sign changes of the problem's event
  // functions itself (and reports Kind::root); false: it ignores them.
  virtual bool locates_events() const = 0;
  // Statistics of the current segment (the engine accumulates them).
  virtual SolverStats segment_stats() const = 0;
  // Human-readable name of the back end ("cvode-bdf", ...).
  virtual std::string name() const = 0;
};

}  // namespace hybrid
