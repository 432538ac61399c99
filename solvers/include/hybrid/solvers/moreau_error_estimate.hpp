#pragma once
// The error of Moreau time-stepping data, estimated from the data itself,
// for checks of a certificate along its arcs (verification
// ArcCheckOptions::flow_allowance).
//
// Every variant is a one-step method of order 1 where a stick or slip
// starts (the switch is resolved to a step) and of order 1 or 2 elsewhere.
// For a first-order step, the local error x_{i+1} − φ_h(x_i) is (h²/2) ẍ
// + O(h³) on a smooth stretch, and the second difference of the computed
// states, Δ²y_i = y_{i+1} − 2 y_i + y_{i−1} = h² ẍ + O(h³), is twice it. A
// step with a defect ε of its own (a switch resolved to the step, the
// first step of Algorithm 1 from rest) shows in the second differences it
// takes part in as ε itself. So the local error of step i is taken as
//
//     e_i = max(|Δ²y_i|, |Δ²y_{i+1}|)   (componentwise),
//
// both second differences of the step: a switch the scheme resolves one
// step late (a stick held for one more step while |φ| has passed F_s)
// shows in the step after it. For θ = ½, second order on smooth stretches,
// e_i overstates the error there (by O(1/h)), which only matters against
// rises as small as the scheme's error.
//
// A certificate's V does not rise along the inclusion's exact solutions,
// so over one step V(y_{i+1}) − V(y_i) ≤ V(y_{i+1}) − V(φ_h(y_i)), which is
// ∇V · e_i to first order; over an interval of the arc the steps' bounds
// add (each step starts from the computed state: no propagation). The arc
// keeps every n-th state (sample_every), so the interval's steps are
// computed again from its first sample, with the arc's own options (they
// must reproduce its next sample, or the arc is not this scheme's output),
// and one step beyond it where the arc flows on.
//
//     allowance_k = κ Σ_i Σ_j max(|∂_jV(y_i)|, |∂_jV(y_{i+1})|) e_{i,j}
//
// with κ = 2 by default for the estimate's own error (docs/numerics.md,
// "Checks along solutions", has the measurements). ∂V is the gradient of the piece of V
// at the state (for V (25) at v = 0 the stick branch's): finite differences
// across a discontinuity of V would be meaningless.
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/relay_model.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace hybrid {

// The steps of one interval of an arc, computed again: states y_0 = x_k,
// ..., y_n = x_{k+1}; where the arc flows on after k + 1, y_{n+1}; and
// where the interval has a single step and another flow interval ends at
// x_k, the state one step before it, y_{−1}.
struct MoreauStepWindow {
  int dim = 0;
  long steps = 0;              // n
  long before = 0;             // 1 when y_{−1} is there
  std::vector<double> states;  // y_{−before}, ..., row after row
  std::span<const double> y(long i) const {
    return std::span<const double>(states).subspan(static_cast<std::size_t>((i + before) * dim),
                                                   static_cast<std::size_t>(dim));
  }
  long size() const { return dim > 0 ? static_cast<long>(states.size()) / dim : 0; }
};

// Recomputes flow intervals of arcs that simulate_moreau(model, ·, ·,
// options) wrote. The model (and what its erasure points to) must outlive
// the object.
class MoreauRefinement {
 public:
  MoreauRefinement(const ErasedRelayModel& model, const MoreauOptions& options);

  // Interval k → k + 1 of `arc`. Throws InvalidArgument when k + 1 is out
  // of range, when it is a jump step, or when the recomputation does not
  // reproduce x_{k+1} to 1e-12 relative (other options, model or parameters
  // than the arc's).
  MoreauStepWindow interval(const HybridArc& arc, std::size_t k) const;

 private:
  // The interval's states y_0, ..., y_n (checked against x_{k+1}).
  SimulationResult recompute(const HybridArc& arc, std::size_t k) const;

 public:
 private:
  const ErasedRelayModel& model_;
  MoreauOptions options_;
};

// e_i of the header for each step i of the window (dim values each); empty
// when the window has no second difference (one step, nothing after it).
std::vector<double> moreau_local_errors(const MoreauStepWindow& w);

using StateGradient = std::function<void(std::span<const double> x, std::span<double> gradient)>;

struct MoreauAllowance {
  std::function<double(const HybridArc& arc, std::size_t k)> flow_allowance;
  // Intervals without a second difference, which get no allowance (their
  // rise must be within the check's tolerance alone).
  std::shared_ptr<long> without_estimate = std::make_shared<long>(0);
};

// The flow-step allowance of the header for arcs of simulate_moreau(model,
// ·, ·, options). Throws InvalidArgument for an empty gradient or κ not
// finite and >= 1.
MoreauAllowance moreau_error_allowance(const ErasedRelayModel& model, const MoreauOptions& options,
                                       StateGradient gradient, double kappa = 2.0);

}  // namespace hybrid
