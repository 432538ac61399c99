#pragma once
// What a simulation returns: the arc, how and why it ended, solver statistics
// accumulated over all flow segments, and an event log.
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "hybrid/hybrid_arc.hpp"

namespace hybrid {

// The HyEQ termination causes, plus the ones a careful simulator needs.
enum class TerminationCause {
  t_reached,         // t hit the end of TSPAN
  j_reached,         // a jump was due but j is at the end of JSPAN
  left_C_and_D,      // x can neither flow (not in C, or flow leaves C at once) nor jump
  state_not_finite,  // a non-finite (or escaping) state: finite-time blow-up
  solver_failure,    // the flow integrator failed; the message names its flag
  zeno_suspected,    // many jumps with (almost) no flow time between them
  cancelled,         // the progress callback asked to stop
  // User code (a flow or jump map, a set's atom, an initial-state check)
  // threw: the message is the exception's (model_error.hpp); the arc holds
  // every sample stored before the throw.
  model_error,
};

std::string_view to_string(TerminationCause cause);
// Inverse of to_string; throws InvalidArgument for an unknown name.
TerminationCause termination_cause_from_string(std::string_view name);

struct SolverStats {
  long steps = 0;  // accepted internal steps
  long rhs_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long segments = 0;        // flow segments (integrator restarts + 1)
  long located_events = 0;  // located changes whose membership the engine tested
  // The back end's own root finder (CVODE's rootfinding): evaluations of
  // the root functions and roots it reported. 0 for a back end without one.
  long guard_evaluations = 0;
  long integrator_roots = 0;
  // Changes the engine bracketed itself on the dense output (every change
  // with Odeint; with CVODE the ones its rootfinding cannot see), and of
  // those, the ones found by the grazing check (a guard that entered and
  // left its set between two checkpoints).
  long bracketed_events = 0;
  long grazing_events = 0;
};

// One jump, as the simulator decided it.
struct EventRecord {
  double t = 0.0;
  long j = 0;               // j before the jump
  int guard = -1;           // index in the model's guard list; -1: x was in D at a segment start
  int successor = 0;        // which element of G(x) was taken
  int successor_count = 1;  // how many G(x) had
  double bracket_lo = 0.0;  // time bracket of the located crossing (equal if none)
  double bracket_hi = 0.0;
  std::vector<double> x_before;
  std::vector<double> x_after;
};

struct SimulationResult {
  HybridArc arc;
  TerminationCause cause = TerminationCause::t_reached;
  std::string message;
  SolverStats stats;
  std::vector<EventRecord> events;
  // Names of the guard atoms (C's atoms first, then D's), for the event log.
  std::vector<std::string> guard_names;
  // cause == zeno_suspected: the limit of the jump times, extrapolated from
  // the last ones (NaN otherwise, or when the gaps do not shrink).
  double zeno_time_estimate = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace hybrid
