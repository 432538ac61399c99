#pragma once
// Numerical checks of Lyapunov certificates on sampled states and along
// simulated solutions. Numeric and honest: every check evaluates a violation
// at every sample, returns the largest one (worst), where it was attained
// (counterexample), and the verdict worst ≤ tolerance for a tolerance the
// caller states. A sampled check is evidence on the samples, not a proof.
//
//  flow      on C:      sup over x ∈ samples, f ∈ F(x), ζ ∈ ∂V(x) of ⟨ζ, f⟩ + W(x)
//  jump      on D:      sup over x ∈ samples, g ∈ G(x) of V(g) − V(x)
//  positivity on C ∪ D: sup over x ∈ samples of c₁|x|²_𝒜 − V(x)   (the negated
//                       minimum of V − c₁|x|²_𝒜)
//  along an arc:        the largest increase of V between consecutive samples,
//                       flow steps and jump steps reported separately.
//
// The flow map F(x) is
//  - {f(x)} for an ErasedModel;
//  - {f(x) − B F s : s ∈ Sign(cᵀx)} for an ErasedRelayModel: s = sign(cᵀx)
//    off the switching surface, and on it (|cᵀx| ≤ relay_zero_tolerance) the
//    sup over s ∈ [−1, 1] of the linear function ⟨ζ, f⟩ − F⟨ζ, B⟩ s, i.e. its
//    support function ⟨ζ, f⟩ + F|⟨ζ, B⟩| (or only the solution's velocity
//    there: FlowCheckOptions::on_surface).
// The gradient ∂V(x) is
//  - {∇V(x)} from Certificate::gradient, or from central finite differences
//    when it is empty (step 1e-6·(1 + |x_i|) per component; reports say so);
//  - for a locally Lipschitz V given by Certificate::generalized_gradient,
//    the convex hull of the gradients of the smooth pieces active at x (the
//    Clarke generalized gradient of a max of C¹ pieces, and a superset of it
//    for a continuous selection). The Clarke directional derivative
//    max_{ζ ∈ ∂V(x)} ⟨ζ, f⟩ of a linear function over a polytope is attained
//    at a vertex, so the check takes the max over the given vertices (and
//    over s, as above, for a relay: a max over a product of polytopes is a
//    max over pairs of vertices).
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "hybrid/erased_model.hpp"
#include "hybrid/hybrid_arc.hpp"
#include "hybrid/relay_model.hpp"
#include "hybrid/vec.hpp"
#include "hybrid/verification/convergence_metrics.hpp"  // StateFunction
#include "hybrid/verification/state_samplers.hpp"

namespace hybrid::verification {

using GradientFunction = std::function<void(std::span<const double> x, std::span<double> gradient)>;

struct Certificate {
  std::string name{};
  StateFunction V{};
  // ∇V(x) into `gradient` (dim values). Empty: central finite differences.
  GradientFunction gradient{};
  // Optional, for a Lipschitz V made of smooth pieces: append to `vertices`
  // the gradients (dim values each) of the pieces active at x. When set it
  // is used instead of `gradient`; it must append at least one vertex.
  std::function<void(std::span<const double> x, std::vector<double>& vertices)> generalized_gradient{};
};

// V from a struct with `static constexpr int dim` and
// `double value(const Vec<dim>&) const`, and, detected when present,
// `Vec<dim> gradient(const Vec<dim>&) const` and
// `std::vector<Vec<dim>> generalized_gradient(const Vec<dim>&) const`
// (the struct is copied into the certificate).
template <class C>
Certificate certificate_from(const C& c, std::string name);

struct CheckReport {
  // sup of the violation over the samples (−∞ with no samples; +∞ if a
  // violation was NaN: a NaN never passes).
  double worst = -std::numeric_limits<double>::infinity();
  // inf of the violation over the samples: with worst, both sides of an
  // identity (e.g. ⟨∇V, f⟩ + c v² = 0 needs |least| and |worst| small).
  double least = std::numeric_limits<double>::infinity();
  // The sample where worst was attained (a violation when !holds).
  std::vector<double> counterexample{};
  // The samples of the 8 largest violations, largest first (the starts of
  // counterexample refinement).
  std::vector<std::vector<double>> worst_samples{};
  long samples = 0;
  double tolerance = 0.0;
  bool holds = false;  // worst ≤ tolerance, on at least one compared sample
  // Nothing was compared (every sample of D without a successor): no
  // evidence either way, so neither holds nor fails (hybridsim: exit 3).
  bool undecided = false;
  std::string what{};  // the condition, the set, the gradient used, the counts
  // Not empty: user code (the model's maps or sets, V, its gradient, the
  // rate) threw at `counterexample`, with this message (model_error.hpp);
  // worst is +∞, holds false, and the samples after it were not checked.
  std::string model_error{};
};

// On the switching surface cᵀx = 0 of a relay model:
//  all        every velocity f − B F s, s ∈ [−1, 1] (the support function):
//             the strong condition, for a V continuous across the surface;
//  solutions  the velocity of the solution through x (Filippov): where
//             |cᵀf| ≤ F cᵀB it stays on the surface with s* = cᵀf / (F cᵀB)
//             (stick, ẏ = 0), ζ from ∂V at x (the surface's piece of V);
//             else it leaves to the side σ = sign(cᵀf) with s = σ, ζ from
//             the gradient of the piece of V on that side (taken at x moved
//             along σ B just past the surface's tolerance). For a V that
//             is discontinuous across the surface, as V (25) at v = 0, and
//             whose claim is a decrease along solutions (Prop. 1).
enum class SurfaceVelocities { all, solutions };

struct FlowCheckOptions {
  double tolerance = 0.0;
  // W in ⟨ζ, f⟩ + W(x) ≤ 0 (empty: 0), e.g. c v² for ⟨∇V, f⟩ ≤ −c v².
  StateFunction rate{};
  // Divide each violation by 1 + Σ_i |ζ_i f_i| (+ F|⟨ζ, B⟩| for a relay)
  // + |W(x)|: the size of the terms that cancel, so tolerance is relative
  // to the rounding scale of the identity.
  bool relative = false;
  // Relay models: |cᵀx| ≤ this counts as the switching surface (Sign = [−1, 1]).
  double relay_zero_tolerance = 0.0;
  // Relay models, on the switching surface: which velocities the condition
  // is checked for (SurfaceVelocities).
  SurfaceVelocities on_surface = SurfaceVelocities::all;
  // Every sample must lie in the model's C inflated by this (else
  // InvalidArgument: the check would be about another set). Negative: no test.
  double membership_tolerance = 1e-9;
};

struct JumpCheckOptions {
  double tolerance = 0.0;
  bool relative = false;  // divide V(g) − V(x) by 1 + |V(x)|
  // Every sample must lie in the model's D inflated by this. Negative: no test.
  double membership_tolerance = 1e-9;
};

// Throw InvalidArgument for empty samples, a dimension mismatch, or a sample
// outside C (resp. D). The jump check takes every successor the model's
// jump map gives (G(x) = ∪ g_i(x) over the D_i containing x).
CheckReport check_flow(const ErasedModel& model, const Certificate& V, const StateSamples& samples,
                       const FlowCheckOptions& options = {});
CheckReport check_flow(const ErasedRelayModel& model, const Certificate& V, const StateSamples& samples,
                       const FlowCheckOptions& options = {});
CheckReport check_jump(const ErasedModel& model, const Certificate& V, const StateSamples& samples,
                       const JumpCheckOptions& options = {});
CheckReport check_jump(const ErasedRelayModel& model, const Certificate& V, const StateSamples& samples,
                       const JumpCheckOptions& options = {});

// The violation a check compares at one state, as a function of the state
// (for counterexample refinement, counterexample_refinement.hpp): the flow
// check's sup over ∂V and F(x), the jump check's sup over G(x) (−∞ where x
// has no successor), with the same options (relative, rate, surface mode).
// No membership test: the caller keeps x in the set. The model must outlive
// the function; user code's exceptions become ModelError.
using ViolationFunction = std::function<double(std::span<const double> x)>;
ViolationFunction flow_violation_function(const ErasedModel& model, const Certificate& V,
                                          const FlowCheckOptions& options = {});
ViolationFunction flow_violation_function(const ErasedRelayModel& model, const Certificate& V,
                                          const FlowCheckOptions& options = {});
ViolationFunction jump_violation_function(const ErasedModel& model, const Certificate& V,
                                          const JumpCheckOptions& options = {});
ViolationFunction jump_violation_function(const ErasedRelayModel& model, const Certificate& V,
                                          const JumpCheckOptions& options = {});

// |∂_iV(x)| per component, for error allowances (arc_allowances.hpp, and the
// Moreau allowance's gradient argument): of the certificate's gradient, the
// largest over the vertices of a generalized gradient, or of central
// differences (step 1e-6 (1 + |x_i|)) when it has neither. Not thread-safe
// (it keeps scratch); `kind` (if given) says which.
GradientFunction gradient_magnitudes(const Certificate& V, int dim, std::string* kind = nullptr);

// The certificate's own gradient (or each single vertex of its generalized
// gradient; samples where several pieces are active are skipped and
// counted) against central differences of V (step 1e-6·(1 + |x_i|)) in the
// listed components (all when empty; leave out discrete ones, whose partial
// derivatives the certificate may set to 0): worst = the largest
// |∂_iV − Δ_iV| / (1 + |∂_iV|) (undecided, not holds, if every sample was
// skipped). A flow check with an analytic gradient
// trusts it; this is what makes that trust checked.
CheckReport check_gradient(const Certificate& V, const StateSamples& samples, const std::vector<int>& components,
                           double tolerance);

// The jump check for a given jump map on a given set D, e.g. one branch g_p
// on its own D_p (a statement "V(g_p(x)) ≤ V(x) for x ∈ D_p"): `G` appends
// the successors of x (dim values each) to its vector.
using JumpFunction = std::function<void(std::span<const double> x, std::vector<double>& successors)>;
CheckReport check_jump(int dim, const StateSet& D, const JumpFunction& G, const Certificate& V,
                       const StateSamples& samples, const JumpCheckOptions& options = {});

// V(x) ≥ c₁ distance(x)² on the samples: worst = max of c₁ distance² − V.
CheckReport check_positivity(const Certificate& V, const StateSamples& samples, const StateFunction& distance,
                             double c1, double tolerance);

// What the data's own error allows V to rise over one step k → k + 1 of an
// arc, in V's units (finite, >= 0): the exact solution from x_k would not
// rise, so a rise within it is the integrator's (arc_allowances.hpp for
// event-driven data, solvers' moreau_error_estimate.hpp for Moreau data).
using StepAllowance = std::function<double(const HybridArc& arc, std::size_t k)>;

struct ArcCheckOptions {
  // On (rise − allowance) / scale: the rounding of V's evaluation.
  double flow_tolerance = 0.0;
  double jump_tolerance = 0.0;
  // Increases are divided by this (e.g. V at the initial state, for a
  // tolerance relative to the size of the solution). Must be > 0.
  double scale = 1.0;
  // Steps k → k + 1 with k < first_step are not checked (e.g. a scheme's
  // initialization step); `what` says how many were skipped.
  std::size_t first_step = 0;
  // Empty: no allowance (the rise itself is compared with the tolerance).
  StepAllowance flow_allowance{};
  StepAllowance jump_allowance{};
};

// Where an arc report's worst step happened: the sample before it.
struct ArcStep {
  std::size_t arc = 0;     // index in the span of arcs
  std::size_t sample = 0;  // sample k of the step k → k + 1
  double t = 0.0;
  long j = 0;
  double rise = 0.0;       // V(x_{k+1}) − V(x_k) / scale
  double allowance = 0.0;  // the step's allowance / scale
};

struct ArcCheckReport {
  // worst = the largest (V(x_{k+1}) − V(x_k) − allowance_k)/scale over flow
  // steps (resp. jump steps); counterexample = x_k; samples = number of
  // such steps. A kind without steps is vacuous: holds, and `what` says so.
  CheckReport flow{}, jump{};
  ArcStep flow_at{}, jump_at{};
  // The verdict on the arcs: fails if either kind fails, undecided when
  // there was no step of either kind (nothing compared), else holds.
  bool holds() const { return flow.holds && jump.holds && !undecided(); }
  bool undecided() const { return flow.samples == 0 && jump.samples == 0; }
};

ArcCheckReport check_along_arcs(std::span<const HybridArc> arcs, const StateFunction& V,
                                const ArcCheckOptions& options = {});
inline ArcCheckReport check_along_arc(const HybridArc& arc, const StateFunction& V,
                                      const ArcCheckOptions& options = {}) {
  return check_along_arcs(std::span<const HybridArc>(&arc, 1), V, options);
}

// "name: worst = …, least = …, at (…), samples …, tolerance …, holds/FAILS"
std::string describe(const CheckReport& report);

// ---------------------------------------------------------------------------

template <class C>
Certificate certificate_from(const C& c, std::string name) {
  constexpr int n = C::dim;
  using X = Vec<n>;
  Certificate cert;
  cert.name = std::move(name);
  cert.V = [c](std::span<const double> x) { return static_cast<double>(c.value(X(Eigen::Map<const X>(x.data())))); };
  if constexpr (requires(const C& k, const X& x) {
                  { k.gradient(x) } -> std::convertible_to<X>;
                }) {
    cert.gradient = [c](std::span<const double> x, std::span<double> g) {
      Eigen::Map<X>(g.data()) = c.gradient(X(Eigen::Map<const X>(x.data())));
    };
  }
  if constexpr (requires(const C& k, const X& x) { k.generalized_gradient(x); }) {
    cert.generalized_gradient = [c](std::span<const double> x, std::vector<double>& out) {
      for (const X& g : c.generalized_gradient(X(Eigen::Map<const X>(x.data())))) {
        out.insert(out.end(), g.data(), g.data() + n);
      }
    };
  }
  return cert;
}

}  // namespace hybrid::verification
