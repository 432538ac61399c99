#pragma once
// Moreau time-stepping for relay inclusions with resets
// (hybrid/relay_model.hpp):  x' ∈ f(x) − B F Sign(cᵀx) on C,  x⁺ = g(x) on D.
//
// Fixed step h. Resets are evaluated at the start of each step (Remark 5 of
// the paper): while x ∈ D, x ← g(x) (one jump sample each), then one step.
// The relay is always implicit; the variants differ in the smooth part:
//
//  algorithm1  the paper's Algorithm 1 in the physical coordinates of a PID
//              loop (s, v, x_c; mass m, un-normalized gains, trapezoidal x_c,
//              s at the midpoint), with the fixed-point iteration of lines
//              7-13 (parameters mu, tolerance). docs/paper_notes.md corrections: line 4
//              S_M = s_M, line 5 is the running sum
//              x_c[k] = x_c[k−1] + Δt/2 ((s_A[k−1] − r) + (s_A[k] − r)).
//  prox        the same step with the fixed point replaced by its limit, the
//              closed-form saturation (Remark 4): for a PID loop it is
//              Algorithm 1's discretization, so the two agree to the
//              iteration tolerance (docs/paper_notes.md); for any other relay model it is
//              x₊ = x + h f(x) + h B λ₊, λ₊ ∈ −F Sign(cᵀx₊) (explicit smooth
//              part, exact relay).
//  theta       Siconos' EulerMoreauOSI: x₊ = x + hθAx₊ + h(1−θ)Ax + h r(x)
//              + hBλ₊, relay law on cᵀx₊, with A the model's linear_part()
//              and r = f − A x explicit; θ = ½ is second order on the
//              Coulomb loop.
//
// Time-stepping sees C only through D: a step is never refused because it
// ends outside C (the count is reported as steps_outside_C).
// No heap allocation per step: all buffers are sized before the first step.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hybrid/enum_names.hpp"
#include "hybrid/horizon.hpp"
#include "hybrid/relay_model.hpp"
#include "hybrid/simulation_options.hpp"
#include "hybrid/simulation_result.hpp"

namespace hybrid {

enum class MoreauVariant { algorithm1, prox, theta };

// The variants' names, in this order (command-line choices read them too).
std::span<const EnumName<MoreauVariant>> moreau_variant_names();
std::string_view to_string(MoreauVariant v);
// Inverse of to_string; throws InvalidArgument naming the known variants.
MoreauVariant moreau_variant_from_string(std::string_view name);

struct MoreauOptions {
  double h = 1e-3;  // step size
  MoreauVariant variant = MoreauVariant::prox;
  double theta = 0.5;  // θ ∈ [½, 1] of the theta variant
  // Algorithm 1's fixed point λ ← sat(λ − μ v_E): it contracts by
  // |1 − μ Δt/m|; 0 selects μ = m / (2 Δt) (factor ½ per iteration).
  double mu = 0.0;
  double fixed_point_tolerance = 1e-12;
  long max_fixed_point_iterations = 100000;
  // Keep every N-th step as a sample (jump samples and the last one always).
  long sample_every = 1;
  // Membership tolerance for D (absolute, in atom units).
  double set_tolerance = 1e-9;
  // This many jumps at one time step without a step in between: zeno_suspected.
  long zeno_jumps = 1000;
  // Setpoint r of Algorithm 1's physical coordinates (the x coordinates of
  // (16) do not depend on it).
  double setpoint = 0.0;
  // As SimulationOptions::progress: returning false cancels the run
  // (TerminationCause::cancelled; the arc ends with the state reached, a
  // prefix of the uncancelled run's arc). Called after every 4096th step
  // (not per step: it would cost more than a step), with t_fraction in
  // [0, 1], nondecreasing. Empty: no callback.
  std::function<bool(const SimulationProgress&)> progress{};
  // What the arc (and `multiplier`) keep: every sample kept above, or the
  // ends of each flow interval (arc_recording.hpp): O(jumps) memory for a
  // caller that reports only the end of the solution.
  ArcRecording recording = ArcRecording::every_sample;
  ArcWatch recording_watch{};
  // x0 is a sample of an earlier run of the same scheme, from which this
  // run recomputes (moreau_error_estimate.hpp): the first step then skips
  // Algorithm 1's initialization (line 1, s_A[0] = s_A[1] = s_0), whose
  // running sum the sample's φ already carries. Other variants ignore it.
  bool continues_run = false;

  void validate() const;
};

struct MoreauResult {
  SimulationResult simulation;  // arc, cause, message, stats.steps, event log
  // Per arc sample: the relay multiplier λ of the step that ended there
  // (x' = f + Bλ, λ ∈ −F Sign(cᵀx)); NaN for the initial and jump samples.
  std::vector<double> multiplier;
  long fixed_point_iterations = 0;  // algorithm1: total over all steps
  long steps_outside_C = 0;
};

MoreauResult simulate_moreau(const ErasedRelayModel& model, std::span<const double> x0, const Horizon& horizon,
                             const MoreauOptions& options);

template <RelayModel M>
MoreauResult simulate_moreau(const M& model, const Vec<M::dim>& x0, const Horizon& horizon,
                             const MoreauOptions& options = {}) {
  return simulate_moreau(erase_relay(model), std::span<const double>(x0.data(), M::dim), horizon, options);
}

}  // namespace hybrid
