#pragma once
// The paper's hybrid automata H_δ: event-driven representations of the
// friction closed loops, with a logic variable q (stick 0, slip ±1) and a
// dwell timer τ ∈ [0, 2δ], τ' = 1 − dz₁(τ/δ).
//
//   HdeltaCoulomb               (23)   x̄ = (σ, φ, v, q, τ)
//   HdeltaStribeckLimit         (23) with the flow map (36) (slip friction F_∞)
//   HdeltaResetCoulomb          (32)   x̄ = (σ, φ, v, q, τ, a)
//   HdeltaResetCoulombShifted   (33)   x̂ = (σ, φ̂, v, q, τ, a), φ̂ = φ − a F_s (33a)
//   HdeltaResetStribeck         (44)   ξ̄ = (σ, φ, v, b, q, τ)
//
// Every set is written as in the paper, with the constraint set Ξ̄ as part
// of C and of D. Readings of extraction errors (docs/paper_notes.md): (23h) F_δ is
// F_s; (36) k_p̲ is k_p; (44d) k_l is k_i; (33e)-(33g) print φ for φ̂ (the sets
// follow from (32e)-(32h) through (33a): a φ ≤ F_s ⇔ a φ̂ ≤ 0).
//
// (32f) and (32g) are printed as one set, and (33f) says D̂₁ = D̂₋₁. Read
// literally, G is set-valued at a stick-to-slip transition (g₁ and g₋₁);
// the deterministic reading adds a = 1 to D₁ and a = −1 to D₋₁. Parameter
// `reading` selects it (0 deterministic, 1 literal).
//
// The jump maps evaluate "x ∈ D_i" with kJumpTolerance, the engine's default
// set_tolerance, since G is the union of g_i over the D_i that contain x.
//
// These are hybrid inclusions without a priority rule: on C ∩ D a solution
// may flow or jump, and the complete solutions of Lemmas 3 and 7 do both —
// at a stick-to-slip transition g₁ lands in C_slip ∩ D₀ (v = 0, |q| = 1) and
// must flow, while (44)'s resets D_σ, D_v must jump at once. Each automaton
// states its rule as prefers_jump(x), used with Priority::model (its
// default priority); explore() with branch_on_priority finds every solution
// regardless.
#include <algorithm>
#include <array>
#include <optional>
#include <string_view>
#include <vector>
#include "hybrid/simulation_options.hpp"

#include "hybrid/errors.hpp"
#include "hybrid/models/friction_pid.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/piecewise_affine.hpp"
#include "hybrid/state_set.hpp"

namespace hybrid::models {

inline constexpr double kJumpTolerance = 1e-9;

namespace automaton_sets {

// c ∈ {values}: a union of equalities (two atoms each).
// The component arguments are Component<N> (state_set.hpp): checked against
// the automaton's dimension at compile time, called as one_of<dim>(q, ...).
template <int N>
StateSet one_of(Component<N> i, std::initializer_list<double> values) {
  StateSet s = nowhere();
  for (double v : values) s = s || equal_to(i.index, v);
  return s;
}
// τ ∈ [lo, hi] with a relative slack of 1e-9 (docs/numerics.md: compare timers with
// a relative tolerance: ten steps of 0.001 sum to 0.009999999999999998).
template <int N>
StateSet timer_window(Component<N> tau, double lo, double hi) {
  constexpr double slack = 1e-9;
  return at_least(tau.index, lo * (1.0 - slack)) && at_most(tau.index, hi * (1.0 + slack));
}
// The timer constraint in C and D: τ ≥ lo only. The bound τ ≤ 2δ of Ξ̄ is
// forward invariant (τ' = 1 − dz₁(τ/δ) is 0 at 2δ and negative above, and
// jumps set τ to 0 or keep it), so on exact solutions it never binds; but
// τ rests on 2δ, and a numerical τ sits above it by the integration error
// (rtol·2δ + atol ≈ 3e-10 at the defaults, far beyond the 1e-9 relative
// slack): with the bound in C such a solution "left C" and ended
// (hdelta-coulomb from (2, 0, 0, 0, 2δ) ended at t = 0.76 with
// left_C_and_D). The bound stays in the initial-state check (Ξ̄).
template <int N>
StateSet timer_from(Component<N> tau, double lo) {
  constexpr double slack = 1e-9;
  return at_least(tau.index, lo * (1.0 - slack));
}

// G at a stick-to-slip transition of (32)/(33): g₁ and g₋₁ (q ← ±1, τ ← 0).
// Literal reading: both; deterministic: the one whose q agrees with a.
template <int N>
std::vector<Vec<N>> stick_to_slip(const Vec<N>& x, int q, int tau, int a, bool literal) {
  auto g = [&](double new_q) {
    Vec<N> y = x;
    y[q] = new_q;
    y[tau] = 0.0;
    return y;
  };
  if (literal) return {g(1.0), g(-1.0)};
  return {g(x[a] > 0.0 ? 1.0 : -1.0)};
}

// Refuses an initial state outside Ξ̄ (with the membership tolerance).
inline void require_in(const StateSet& xi, const double* x, int n, const char* model) {
  if (xi.contains(x, kJumpTolerance)) return;
  std::string s = "(";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + std::to_string(x[i]);
  throw InvalidArgument(std::string("initial state ") + s + ") is outside the constraint set Xi of " + model + ": " +
                        xi.describe());
}

}  // namespace automaton_sets

// (23): flow f̄ = (−k_i v, σ − k_p v, −k_d v + |q| φ − q F, 0, 1 − dz₁(τ/δ))
// with F = F_s (23d) or F = F_∞ (36); C = C_slip ∪ C_stick, D = D₁ ∪ D₋₁ ∪ D₀.
struct HdeltaCoulomb {
  static constexpr int dim = 5;
  enum { sigma, phi, v, q, tau };
  static constexpr std::array<std::string_view, dim> components{"sigma", "phi", "v", "q", "tau"};
  FrictionPidParameters p;
  bool slip_friction_is_Finf = false;  // (36)

  double dwell() const { return p.delta; }
  double slip_friction() const { return slip_friction_is_Finf ? p.Finf : p.Fs; }

  Vec<5> flow(const Vec<5>& x) const {
    return {-p.ki * x[v], x[sigma] - p.kp * x[v], -p.kd * x[v] + std::abs(x[q]) * x[phi] - x[q] * slip_friction(), 0.0,
            timer_rate(x[tau], dwell())};
  }
  // (23e): D₁ → g₁, D₋₁ → g₋₁ (q = 0, by the sign of φ), D₀ → g₀ (|q| = 1).
  Vec<5> jump(const Vec<5>& x) const {
    Vec<5> y = x;
    if (x[q] == 0.0) {
      y[q] = x[phi] > 0.0 ? 1.0 : -1.0;
      y[tau] = 0.0;
    } else {
      y[q] = 0.0;
    }
    return y;
  }
  StateSet xi(bool initial = false) const {  // (23a)
    using namespace automaton_sets;
    return one_of<dim>(q, {-1.0, 0.0, 1.0}) &&
           (initial ? timer_window<dim>(tau, 0.0, 2.0 * dwell()) : timer_from<dim>(tau, 0.0));
  }
  StateSet flow_set() const {
    using namespace automaton_sets;
    const StateSet slip = one_of<dim>(q, {-1.0, 1.0}) && product_at_least<dim>(q, v, 0.0, "q v >= 0");  // (23f)
    const StateSet stick = equal_to<dim>(q, 0.0) && equal_to<dim>(v, 0.0) && at_most<dim>(phi, p.Fs) &&
                           at_least<dim>(phi, -p.Fs);  // (23g)
    return xi() && (slip || stick);
  }
  StateSet jump_set() const {
    using namespace automaton_sets;
    const StateSet window = timer_from<dim>(tau, dwell());
    const StateSet d1 = equal_to<dim>(q, 0.0) && equal_to<dim>(v, 0.0) && at_least<dim>(phi, p.Fs) && window;   // (23h)
    const StateSet dm1 = equal_to<dim>(q, 0.0) && equal_to<dim>(v, 0.0) && at_most<dim>(phi, -p.Fs) && window;  // (23i)
    const StateSet d0 = one_of<dim>(q, {-1.0, 1.0}) && equal_to<dim>(v, 0.0) &&
                        product_at_most<dim>(q, phi, p.Fs, "q phi <= Fs");  // (23j)
    return xi() && (d1 || dm1 || d0);
  }
  static constexpr Priority default_priority = Priority::model;
  // Flow on C ∩ D: every jump of (23) is due only when the flow cannot go on.
  bool prefers_jump(const Vec<5>&) const { return false; }
  void check_initial_state(const Vec<5>& x) const {
    automaton_sets::require_in(xi(true), x.data(), dim,
                               slip_friction_is_Finf ? "hdelta-stribeck-limit" : "hdelta-coulomb");
  }
  // Its piecewise-affine data for `check --prove` (paper_piecewise_affine.cpp).
  std::optional<PiecewiseAffine> piecewise_affine() const;
  void validate() const { p.validate(); }
};

// (32): x̄ = (σ, φ, v, q, τ, a), a ∈ {−1, 1} with a φ ≥ 0, a v ≥ 0 (32a).
struct HdeltaResetCoulomb {
  static constexpr int dim = 6;
  enum { sigma, phi, v, q, tau, a };
  static constexpr std::array<std::string_view, dim> components{"sigma", "phi", "v", "q", "tau", "a"};
  FrictionPidParameters p;
  double reading = 0.0;  // 0: deterministic, 1: literal (32f) = (32g)

  bool literal() const { return reading != 0.0; }
  double dwell() const { return p.delta; }

  Vec<6> flow(const Vec<6>& x) const {  // (32b)
    return {-p.ki * x[v], x[sigma] - p.kp * x[v],      -p.kd * x[v] + std::abs(x[q]) * (x[phi] - x[a] * p.Fs),
            0.0,          timer_rate(x[tau], dwell()), 0.0};
  }
  // (32c); at q = 0 the literal reading has both g₁ and g₋₁.
  std::vector<Vec<6>> jump(const Vec<6>& x) const {
    if (x[q] == 0.0) return automaton_sets::stick_to_slip<6>(x, q, tau, a, literal());
    Vec<6> y = x;  // g₀: the reset (30b) and the toggle of a
    y[phi] = -p.alpha * x[phi];
    y[q] = 0.0;
    y[a] = -x[a];
    return {y};
  }
  StateSet xi(bool initial = false) const {  // (32a)
    using namespace automaton_sets;
    return one_of<dim>(q, {-1.0, 0.0, 1.0}) &&
           (initial ? timer_window<dim>(tau, 0.0, 2.0 * dwell()) : timer_from<dim>(tau, 0.0)) &&
           one_of<dim>(a, {-1.0, 1.0}) && product_at_least<dim>(a, phi, 0.0, "a phi >= 0") &&
           product_at_least<dim>(a, v, 0.0, "a v >= 0");
  }
  StateSet flow_set() const {
    using namespace automaton_sets;
    const StateSet slip = one_of<dim>(q, {-1.0, 1.0}) && product_at_least<dim>(q, v, 0.0, "q v >= 0");  // (32d)
    const StateSet stick =
        equal_to<dim>(q, 0.0) && equal_to<dim>(v, 0.0) && product_at_most<dim>(a, phi, p.Fs, "a phi <= Fs");  // (32e)
    return xi() && (slip || stick);
  }
  StateSet jump_set() const {
    using namespace automaton_sets;
    const StateSet to_slip = equal_to<dim>(q, 0.0) && equal_to<dim>(v, 0.0) &&
                             product_at_least<dim>(a, phi, p.Fs, "a phi >= Fs") &&
                             timer_from<dim>(tau, dwell());  // (32f), (32g)
    const StateSet d_slip = literal() ? to_slip : (to_slip && (equal_to<dim>(a, 1.0) || equal_to<dim>(a, -1.0)));
    const StateSet d0 = one_of<dim>(q, {-1.0, 1.0}) && equal_to<dim>(v, 0.0) &&
                        product_at_most<dim>(a, phi, p.Fs, "a phi <= Fs");  // (32h)
    return xi() && (d_slip || d0);
  }
  static constexpr Priority default_priority = Priority::model;
  bool prefers_jump(const Vec<6>&) const { return false; }  // as (23)
  void check_initial_state(const Vec<6>& x) const {
    automaton_sets::require_in(xi(true), x.data(), dim, "hdelta-reset-coulomb");
  }
  void validate() const { p.validate(); }
};

// (33): the shifted coordinates x̂ = (σ, φ̂, v, q, τ, a), φ̂ = φ − a F_s. The
// sets (33d)-(33g) carry only the discrete constraints (q, a, τ ranges) and
// a v ≥ 0: the paper drops a φ ≥ 0 (a φ̂ ≥ −F_s), which is what makes the
// dynamics homogeneous in (σ̂, φ̂, v̂) for α = 1 (Lemma 4).
struct HdeltaResetCoulombShifted {
  static constexpr int dim = 6;
  enum { sigma, phihat, v, q, tau, a };
  static constexpr std::array<std::string_view, dim> components{"sigma", "phihat", "v", "q", "tau", "a"};
  FrictionPidParameters p;
  double reading = 0.0;  // as in HdeltaResetCoulomb, for (33f)

  bool literal() const { return reading != 0.0; }
  double dwell() const { return p.delta; }

  Vec<6> flow(const Vec<6>& x) const {  // (33c)
    return {-p.ki * x[v], x[sigma] - p.kp * x[v],      -p.kd * x[v] + std::abs(x[q]) * x[phihat],
            0.0,          timer_rate(x[tau], dwell()), 0.0};
  }
  std::vector<Vec<6>> jump(const Vec<6>& x) const {
    if (x[q] == 0.0) return automaton_sets::stick_to_slip<6>(x, q, tau, a, literal());
    Vec<6> y = x;  // ĝ₀: φ̂⁺ = (1 − α) a F_s − α φ̂, a⁺ = −a
    y[phihat] = (1.0 - p.alpha) * x[a] * p.Fs - p.alpha * x[phihat];
    y[q] = 0.0;
    y[a] = -x[a];
    return {y};
  }
  StateSet xi(bool initial = false) const {
    using namespace automaton_sets;
    return one_of<dim>(q, {-1.0, 0.0, 1.0}) &&
           (initial ? timer_window<dim>(tau, 0.0, 2.0 * dwell()) : timer_from<dim>(tau, 0.0)) &&
           one_of<dim>(a, {-1.0, 1.0}) && product_at_least<dim>(a, v, 0.0, "a v >= 0");
  }
  StateSet flow_set() const {
    using namespace automaton_sets;
    const StateSet slip = one_of<dim>(q, {-1.0, 1.0}) && product_at_least<dim>(q, v, 0.0, "q v >= 0");  // (33d)
    const StateSet stick = equal_to<dim>(q, 0.0) && equal_to<dim>(v, 0.0) &&
                           product_at_most<dim>(a, phihat, 0.0, "a phihat <= 0");  // (33e)
    return xi() && (slip || stick);
  }
  StateSet jump_set() const {
    using namespace automaton_sets;
    const StateSet to_slip = equal_to<dim>(q, 0.0) && equal_to<dim>(v, 0.0) &&
                             product_at_least<dim>(a, phihat, 0.0, "a phihat >= 0") &&
                             timer_from<dim>(tau, dwell());  // (33f)
    const StateSet d0 = one_of<dim>(q, {-1.0, 1.0}) && equal_to<dim>(v, 0.0) &&
                        product_at_most<dim>(a, phihat, 0.0, "a phihat <= 0");  // (33g)
    return xi() && (to_slip || d0);
  }
  static constexpr Priority default_priority = Priority::model;
  bool prefers_jump(const Vec<6>&) const { return false; }  // as (23)
  void check_initial_state(const Vec<6>& x) const {
    automaton_sets::require_in(xi(true), x.data(), dim, "hdelta-reset-coulomb-shifted");
  }
  // Its piecewise-affine data for `check --prove` (paper_piecewise_affine.cpp).
  std::optional<PiecewiseAffine> piecewise_affine() const;
  void validate() const { p.validate(); }
};

// (44): ξ̄ = (σ, φ, v, b, q, τ) with ψ of (15).
struct HdeltaResetStribeck {
  static constexpr int dim = 6;
  enum { sigma, phi, v, b, q, tau };
  static constexpr std::array<std::string_view, dim> components{"sigma", "phi", "v", "b", "q", "tau"};
  FrictionPidParameters p;

  double dwell() const { return p.delta; }
  double kpki() const { return p.kp / p.ki; }

  Vec<6> flow(const Vec<6>& x) const {  // (44d); docs/paper_notes.md: −q(F_s − |ψ(v)|) = −F_s sign v + ψ(v) in slip
    return {-p.ki * x[v],
            x[sigma] - p.kp * x[v],
            -p.kd * x[v] + std::abs(x[q]) * x[phi] - x[q] * (p.Fs - std::abs(p.stribeck(x[v]))),
            0.0,
            0.0,
            timer_rate(x[tau], dwell())};
  }
  // (44e): the union of g_p over the D_p that contain ξ̄.
  std::vector<Vec<6>> jump(const Vec<6>& x) const {
    std::vector<Vec<6>> out;
    const double* d = x.data();
    const JumpBranches& D = branches();
    if (D.sigma.contains(d, kJumpTolerance)) out.push_back({x[sigma], -x[phi], x[v], -x[b], x[q], x[tau]});
    if (D.v.contains(d, kJumpTolerance)) out.push_back({x[sigma], kpki() * x[sigma], x[v], -x[b], x[q], x[tau]});
    if (D.zero.contains(d, kJumpTolerance)) out.push_back({x[sigma], x[phi], x[v], x[b], 0.0, x[tau]});
    if (D.one.contains(d, kJumpTolerance)) out.push_back({x[sigma], x[phi], x[v], x[b], 1.0, 0.0});
    if (D.minus_one.contains(d, kJumpTolerance)) out.push_back({x[sigma], x[phi], x[v], x[b], -1.0, 0.0});
    return out;
  }
  // The five D_p, built once per thread and parameter set: a sampled check
  // evaluates G at every sample of D, and building the sets (their names,
  // compiled programs) costs far more than testing them. They depend on p
  // alone, so one cache serves every instance with the same parameters.
  struct JumpBranches {
    FrictionPidParameters p;
    StateSet sigma, v, zero, one, minus_one;
  };
  const JumpBranches& branches() const {
    thread_local std::optional<JumpBranches> cache;
    if (!cache || !(cache->p == p)) cache.emplace(JumpBranches{p, d_sigma(), d_v(), d_0(), d_1(), d_m1()});
    return *cache;
  }
  StateSet xi(bool initial = false) const {  // (44a)
    using namespace automaton_sets;
    const double k = kpki();
    return one_of<dim>(b, {-1.0, 1.0}) && one_of<dim>(q, {-1.0, 0.0, 1.0}) &&
           (initial ? timer_window<dim>(tau, 0.0, 2.0 * dwell()) : timer_from<dim>(tau, 0.0)) &&
           product_at_least<dim>(q, v, 0.0, "q v >= 0") &&
           StateSet::atom(
               "b q sigma >= 0", [](const double* y) { return y[b] * y[q] * y[sigma]; }, dim) &&
           StateSet::atom(
               "sigma phi - (kp/ki) sigma^2 >= 0",
               [k](const double* y) { return y[sigma] * y[phi] - k * y[sigma] * y[sigma]; }, dim) &&
           StateSet::atom(
               "b q phi >= 0", [](const double* y) { return y[b] * y[q] * y[phi]; }, dim);
  }
  StateSet d_sigma() const {
    return xi() && equal_to<dim>(sigma, 0.0) && equal_to<dim>(b, 1.0) && automaton_sets::one_of<dim>(q, {-1.0, 1.0});
  }
  StateSet d_v() const { return xi() && equal_to<dim>(v, 0.0) && equal_to<dim>(b, -1.0) && equal_to<dim>(q, 0.0); }
  StateSet d_0() const { return xi() && equal_to<dim>(v, 0.0) && automaton_sets::one_of<dim>(q, {-1.0, 1.0}); }
  StateSet d_1() const {
    return xi() && equal_to<dim>(v, 0.0) && at_least<dim>(phi, p.Fs) && equal_to<dim>(b, 1.0) &&
           equal_to<dim>(q, 0.0) && automaton_sets::timer_from<dim>(tau, dwell());
  }
  StateSet d_m1() const {
    return xi() && equal_to<dim>(v, 0.0) && at_most<dim>(phi, -p.Fs) && equal_to<dim>(b, 1.0) &&
           equal_to<dim>(q, 0.0) && automaton_sets::timer_from<dim>(tau, dwell());
  }
  StateSet flow_set() const {  // (44f)
    const StateSet slip = automaton_sets::one_of<dim>(q, {-1.0, 1.0});
    const StateSet stick =
        equal_to<dim>(v, 0.0) && at_most<dim>(phi, p.Fs) && at_least<dim>(phi, -p.Fs) && equal_to<dim>(q, 0.0);
    return xi() && (slip || stick);
  }
  StateSet jump_set() const { return d_sigma() || d_v() || d_0() || d_1() || d_m1(); }  // (44g)
  static constexpr Priority default_priority = Priority::model;
  // The resets of (39) happen at once (as in (39), whose C = Ξ leaves no
  // choice); the stick/slip changes D₀, D₁, D₋₁ only when flow cannot go on.
  bool prefers_jump(const Vec<6>& x) const {
    const JumpBranches& D = branches();
    return D.sigma.contains(x.data(), kJumpTolerance) || D.v.contains(x.data(), kJumpTolerance);
  }
  void check_initial_state(const Vec<6>& x) const {
    automaton_sets::require_in(xi(true), x.data(), dim, "hdelta-reset-stribeck");
  }
  void validate() const { p.validate(); }
  // Its piecewise-affine data for `check --prove` (paper_piecewise_affine.cpp).
  std::optional<PiecewiseAffine> piecewise_affine() const;
};

}  // namespace hybrid::models
