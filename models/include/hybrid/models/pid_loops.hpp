#pragma once
// The paper's closed loops as relay inclusions (x = (σ, φ, v) of (16)),
// simulated by Moreau time-stepping (solvers/moreau_solver.hpp).
//
//   PidLoop           (17): plain PID; C = ℝ³, D = ∅.
//   ResetPidLoop      (30) (Coulomb) / (38) (Stribeck): x = (σ, φ, v, τ),
//                     τ' = 1 − dz₁(τ/δ);
//                     D = {φσ ≤ 0, φv ≤ 0, τ ∈ [δ, 2δ]}                     (30c)
//                     C = {φσ ≥ 0} ∪ {φv ≥ 0} ∪ {τ ∈ [0, δ]}                (30d)
//                     g(x, τ) = (σ, −αφ, v, 0)                             (30b)
//   TwoStepResetPid   (39) with the robust jump sets (41)-(42): ξ = (σ, φ, v, b),
//                     C = Ξ = {bvσ ≥ 0, σφ ≥ (k_p/k_i)σ², bvφ ≥ 0, b ∈ {±1}}
//                     D_σ = {σφ ≤ 0, b = 1}:  g_σ = (σ, −φ, v, −b)
//                     D_v = {vφ ≥ 0, b = −1}: g_v = (σ, (k_p/k_i)σ, v, −b)
//   CleggPid          (48) in x coordinates, with ψ of (15): from (16),
//                     (s − r) x_c = −σ ((k_p/k_i)σ − φ)/k_i², so
//                     (s − r) x_c ≤ 0 ⇔ σφ ≤ (k_p/k_i) σ² and x_c⁺ = 0 ⇔
//                     φ⁺ = (k_p/k_i) σ:
//                     D = {σφ − (k_p/k_i)σ² ≤ 0, τ ∈ [δ, 2δ]}
//                     C = {σφ − (k_p/k_i)σ² ≥ 0} ∪ {τ ∈ [0, δ]}
//                     g(x, τ) = (σ, (k_p/k_i)σ, v, 0)
#include <array>
#include <optional>
#include <string_view>

#include "hybrid/models/friction_pid.hpp"
#include "hybrid/piecewise_affine.hpp"
#include "hybrid/state_set.hpp"

namespace hybrid::models {

// 1 − dz₁(τ/δ): rate 1 up to δ, then 2 − τ/δ, so τ stays in [0, 2δ].
inline double timer_rate(double tau, double delta) {
  const double r = tau / delta;
  return 1.0 - std::max(0.0, r - 1.0);
}

// The PID coordinates with x[tau] declared as the dwell timer of
// timer_rate (the Moreau PID steps advance it inline, same formula).
inline PidLoopCoordinates with_timer(PidLoopCoordinates c, int tau, double delta) {
  c.timer = tau;
  c.timer_delta = delta;
  return c;
}

struct PidLoop : FrictionLoopBase<3> {
  static constexpr std::array<std::string_view, 3> components{"sigma", "phi", "v"};
  Vec<3> smooth_flow(const Vec<3>& x) const { return loop_flow(x); }
  // Coulomb (ψ ≡ 0): f(x) = A x, and loop_flow computes each row as the
  // column-order product A x does (the zero entries of A add ±0), so
  // f − A x is exactly 0 and the θ step may skip it.
  bool smooth_flow_is_linear() const { return !stribeck; }
  Vec<3> jump(const Vec<3>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
  // Its piecewise-affine data for `check --prove` (Coulomb only; paper_piecewise_affine.cpp).
  std::optional<PiecewiseAffine> piecewise_affine() const;
};

struct ResetPidLoop : FrictionLoopBase<4> {
  static constexpr std::array<std::string_view, 4> components{"sigma", "phi", "v", "tau"};
  Vec<4> smooth_flow(const Vec<4>& x) const {
    Vec<4> f = loop_flow(x);
    f[3] = timer_rate(x[3], p.delta);
    return f;
  }
  Vec<4> jump(const Vec<4>& x) const { return {x[0], -p.alpha * x[1], x[2], 0.0}; }
  PidLoopCoordinates pid_loop() const { return with_timer(FrictionLoopBase<4>::pid_loop(), 3, p.delta); }
  StateSet flow_set() const {
    return product_at_least<dim>(1, 0, 0.0, "phi sigma >= 0") || product_at_least<dim>(1, 2, 0.0, "phi v >= 0") ||
           (at_least<dim>(3, 0.0) && at_most<dim>(3, p.delta));
  }
  StateSet jump_set() const {
    return product_at_most<dim>(1, 0, 0.0, "phi sigma <= 0") && product_at_most<dim>(1, 2, 0.0, "phi v <= 0") &&
           at_least<dim>(3, p.delta) && at_most<dim>(3, 2.0 * p.delta);
  }
  // Its piecewise-affine data for `check --prove` (Coulomb only; paper_piecewise_affine.cpp).
  std::optional<PiecewiseAffine> piecewise_affine() const;
};

struct TwoStepResetPid : FrictionLoopBase<4> {
  static constexpr std::array<std::string_view, 4> components{"sigma", "phi", "v", "b"};
  TwoStepResetPid() { stribeck = true; }
  Vec<4> smooth_flow(const Vec<4>& x) const {
    Vec<4> f = loop_flow(x);
    f[3] = 0.0;
    return f;
  }
  double kpki() const { return p.kp / p.ki; }
  Vec<4> jump(const Vec<4>& x) const {
    if (x[3] > 0.0) return {x[0], -x[1], x[2], -x[3]};  // g_σ on D_σ (b = 1)
    return {x[0], kpki() * x[0], x[2], -x[3]};          // g_v on D_v (b = −1)
  }
  // Ξ of (39a).
  StateSet flow_set() const {
    const double k = kpki();
    return StateSet::atom("b v sigma >= 0", [](const Vec<4>& x) { return x[3] * x[2] * x[0]; }) &&
           StateSet::atom("sigma phi - (kp/ki) sigma^2 >= 0",
                          [k](const Vec<4>& x) { return x[0] * x[1] - k * x[0] * x[0]; }) &&
           StateSet::atom("b v phi >= 0", [](const Vec<4>& x) { return x[3] * x[2] * x[1]; }) &&
           (equal_to<dim>(3, 1.0) || equal_to<dim>(3, -1.0));
  }
  // (41) ∪ (42).
  StateSet jump_set() const {
    const StateSet d_sigma = product_at_most<dim>(0, 1, 0.0, "sigma phi <= 0") && equal_to<dim>(3, 1.0);
    const StateSet d_v = product_at_least<dim>(2, 1, 0.0, "v phi >= 0") && equal_to<dim>(3, -1.0);
    return d_sigma || d_v;
  }
};

struct CleggPid : FrictionLoopBase<4> {
  static constexpr std::array<std::string_view, 4> components{"sigma", "phi", "v", "tau"};
  CleggPid() { stribeck = true; }
  Vec<4> smooth_flow(const Vec<4>& x) const {
    Vec<4> f = loop_flow(x);
    f[3] = timer_rate(x[3], p.delta);
    return f;
  }
  double kpki() const { return p.kp / p.ki; }
  Vec<4> jump(const Vec<4>& x) const { return {x[0], kpki() * x[0], x[2], 0.0}; }
  PidLoopCoordinates pid_loop() const { return with_timer(FrictionLoopBase<4>::pid_loop(), 3, p.delta); }
  StateSet flow_set() const {
    const double k = kpki();
    return StateSet::atom("(s-r) x_c >= 0", [k](const Vec<4>& x) { return x[0] * x[1] - k * x[0] * x[0]; }) ||
           (at_least<dim>(3, 0.0) && at_most<dim>(3, p.delta));
  }
  StateSet jump_set() const {
    const double k = kpki();
    return StateSet::atom("(s-r) x_c <= 0", [k](const Vec<4>& x) { return k * x[0] * x[0] - x[0] * x[1]; }) &&
           at_least<dim>(3, p.delta) && at_most<dim>(3, 2.0 * p.delta);
  }
};

}  // namespace hybrid::models
