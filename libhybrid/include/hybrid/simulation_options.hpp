#pragma once
// Options of the event-driven simulator: a plain aggregate with defaults,
// usable with designated initializers, and a validate() that throws
// hybrid::InvalidArgument naming the field and the bad value.
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "hybrid/arc_recording.hpp"

namespace hybrid {

// Rule on C ∩ D. `jump`: jump whenever x ∈ D (HyEQ rule = 1).
// `flow`: flow while x ∈ C and flow is possible; jump only from D \ C or when
// no flow is possible (HyEQ rule = 2).
// `random`: on each visit of C ∩ D draw once (probability jump_probability)
// whether to jump or to flow; a flow so chosen continues until the solution
// leaves D or must jump (HyEQ rule = 3, but drawn per visit, not per step, so
// the arc does not depend on the step size).
// `model`: the model's own rule, `bool prefers_jump(x)` (detected; jump
// priority for a model without one) — for hybrid inclusions such as the
// paper's automata, whose complete solutions flow on some parts of C ∩ D
// and jump on others.
enum class Priority { jump, flow, random, model };

// Which successor of a set-valued G a single simulation follows (explore()
// follows all of them).
enum class JumpSelection { first, random };

// What a progress callback sees: the fractions of TSPAN and JSPAN done
// (a fraction is 0 when its span is unbounded).
struct SimulationProgress {
  double t = 0.0;
  long j = 0;
  double t_fraction = 0.0;
  double j_fraction = 0.0;
};

enum class FlowMethod { bdf, adams };

// What happens after the last jump JSPAN allows (j = J). `flow`: the
// solution flows on until a jump would be due again, and ends there with
// j_reached (the solution is as long as the horizon allows). `stop`: it ends
// at once, at the state right after jump J (the HyEQ Toolbox's rule).
enum class AfterLastJump { flow, stop };

struct SimulationOptions {
  Priority priority = Priority::jump;
  // CVODE: BDF with a dense direct linear solver (stiff-safe default), or
  // Adams with a fixed-point nonlinear solver (non-stiff).
  FlowMethod method = FlowMethod::bdf;
  double rtol = 1e-8;
  double atol = 1e-10;
  // Largest internal step (∞: no limit). A finite value bounds how long a
  // guard can stay unobserved between two step ends.
  double max_step = std::numeric_limits<double>::infinity();
  // Internal steps allowed in one flow segment before it is a solver_failure
  // (CV_TOO_MUCH_WORK); CVODE's own default of 500 per call is too small.
  long max_internal_steps = 1'000'000;
  // Also compare every guard's truth at k interior points of each accepted
  // step (on the dense output). Not needed for grazing contacts or two
  // crossings inside one step, which the engine's grazing check finds from
  // the guards' rates at checkpoints; it makes checkpoints denser where one
  // guard has several extrema inside one step (docs/numerics.md).
  int interior_samples = 0;
  // Membership tolerance. Unset (the default): each atom g ≥ 0 gets its own
  // tolerance, scaled to the atom's terms and to its rate of change
  // (docs/numerics.md, "Membership tolerances"). A value ≥ 0: that absolute
  // tolerance for every atom (g(x) ≥ -set_tolerance), as in earlier versions.
  std::optional<double> set_tolerance{};
  // Zeno suspicion: zeno_jumps consecutive jumps, each after at most
  // zeno_flow_time of flow, end the solution with zeno_suspected (so does a
  // flow impossible right after jumps whose gaps shrink: docs/numerics.md).
  long zeno_jumps = 1000;
  double zeno_flow_time = 1e-12;
  // A state with a component larger than this in magnitude is treated as an
  // escape to infinity (finite-time blow-up): state_not_finite.
  double max_state_magnitude = 1e100;
  // Store every accepted integrator step as a sample (true), or only the
  // segment ends and events (false).
  bool store_steps = true;
  // What the arc keeps of the samples above (arc_recording.hpp): all, or for
  // a caller that reports only the end, the ends of each flow interval and
  // the samples where recording_watch changes (O(jumps) memory).
  ArcRecording recording = ArcRecording::every_sample;
  ArcWatch recording_watch{};
  // Extra samples at these times (nondecreasing), from the integrator's
  // dense output, in addition to the steps (or instead of them with
  // store_steps = false): a solution on a caller's grid, e.g. to compare it
  // node by node with a time-stepping solution.
  std::vector<double> output_times{};
  // An output grid: samples at t0 + k·output_step inside every flow interval,
  // from the integrator's dense output, besides the steps and events
  // (0: no grid). Plots of curved flows are smooth without a smaller step.
  double output_step = 0.0;
  AfterLastJump after_last_jump = AfterLastJump::flow;
  double jump_probability = 0.5;  // Priority::random
  JumpSelection jump_selection = JumpSelection::first;
  // Seed of the random priority and random jump selection: same seed, same arc.
  std::uint64_t seed = 0;
  // Called after every accepted step and every jump; returning false cancels
  // the simulation (TerminationCause::cancelled). Empty: no callback.
  std::function<bool(const SimulationProgress&)> progress{};

  void validate() const;
};

}  // namespace hybrid
