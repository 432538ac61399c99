#pragma once
// The paper's Lyapunov functions, with their gradients, on the states of the
// closed loops and automata (friction_pid.hpp, pid_loops.hpp,
// hdelta_automata.hpp). Gains and friction levels come from
// FrictionPidParameters; the checks live in hybrid::verification
// (lyapunov_check.hpp, certificate_from() adapts these structs).
//
//   M = [[k_d/k_i, −1], [−1, k_p]],   P = [[k_d/k_i, 0, −1], [0, 1, 0], [−1, 0, k_p]]   (25b)
//   AᵀP + PA = −c e₃e₃ᵀ,  c = 2(k_p k_d − k_i)                     (docs/paper_notes.md, checked identity)
//
//   PidLyapunov25            (25)  x = (σ, φ, v):
//       V = [σ v] M [σ v]ᵀ + min_{f ∈ F_s Sign(v)} (φ − f)²
//         = … + (φ − F_s sign v)² (v ≠ 0),  … + dz_{F_s}(φ)² (v = 0)
//     (docs/paper_notes.md: the trailing transpose in (25a) is a typo.) Lower
//     semicontinuous and discontinuous on all of {v = 0} (from both sides
//     where |φ| < F_s, from the side v·φ < 0 where |φ| ≥ F_s), so its
//     gradient is the one of the branch the sample is on; a flow check on
//     v = 0 means nothing (Proposition 1 states the integral form (26)):
//     check it off v = 0 and along solutions.
//   HdeltaLyapunov27         (27) on (23)'s x̄ = (σ, φ, v, q, τ), and (37) with
//                            level = F_∞ (use_Finf) on (23)+(36):
//       V̄ = [σ v] M [σ v]ᵀ + |q| (φ − q F)² + (1 − |q|) dz_F(φ)²,  F = F_s (27) or F_∞ (37)
//     (docs/paper_notes.md: k_l in (27)/(37) is k_i.)
//   ShiftedLyapunov35        (35) on (33)'s x̂ = (σ, φ̂, v, q, τ, a):
//       V̂ = [σ φ̂ v] P [σ φ̂ v]ᵀ
//   ResetStribeckLyapunov47  (47) on (44)'s ξ̄ = (σ, φ, v, b, q, τ):
//       V̄ₑ = [σ v] M [σ v]ᵀ + |q| (φ − b q F_s)² + (1 − |q|) dz_{F_s}(φ)²
//            + 2 (k_p/k_i) F_s (b q σ + (1 − |q|) |σ|)
//     Lipschitz (the |σ| term): generalized_gradient() gives the gradients of
//     the pieces ±σ active at ξ̄ (both at σ = 0, when q = 0).
//
// The discrete components (q, a, b) and the timer τ have zero partial
// derivatives here: V does not depend on τ, and q, a, b do not flow (their
// components of the flow map are 0), so they never enter ⟨∇V, f⟩.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "hybrid/models/friction_pid.hpp"
#include "hybrid/piecewise_affine.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::models {

// c of (26), (28a): 2(k_p k_d − k_i).
inline double dissipation_rate(const FrictionPidParameters& p) { return 2.0 * (p.kp * p.kd - p.ki); }

inline Eigen::Matrix2d lyapunov_M(const FrictionPidParameters& p) {
  Eigen::Matrix2d m;
  m << p.kd / p.ki, -1.0, -1.0, p.kp;
  return m;
}

inline Eigen::Matrix3d lyapunov_P(const FrictionPidParameters& p) {  // (25b)
  Eigen::Matrix3d m;
  m << p.kd / p.ki, 0.0, -1.0, 0.0, 1.0, 0.0, -1.0, 0.0, p.kp;
  return m;
}

// [σ v] M [σ v]ᵀ and its partial derivatives.
inline double quadratic_sigma_v(const FrictionPidParameters& p, double s, double v) {
  return (p.kd / p.ki) * s * s - 2.0 * s * v + p.kp * v * v;
}
inline double quadratic_sigma_v_ds(const FrictionPidParameters& p, double s, double v) {
  return 2.0 * (p.kd / p.ki) * s - 2.0 * v;
}
inline double quadratic_sigma_v_dv(const FrictionPidParameters& p, double s, double v) {
  return -2.0 * s + 2.0 * p.kp * v;
}

// d/dφ dz_F(φ)² = 2 dz_F(φ) sign φ (C¹).
inline double deadzone_squared_derivative(double phi, double F) {
  const double d = deadzone(phi, F);
  return phi > 0.0 ? 2.0 * d : -2.0 * d;
}

inline double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

struct PidLyapunov25 {
  static constexpr int dim = 3;
  enum { sigma, phi, v };
  FrictionPidParameters p;

  double friction_term(double ph, double vel) const {
    if (vel != 0.0) {
      const double e = ph - p.Fs * sign_of(vel);
      return e * e;
    }
    const double d = deadzone(ph, p.Fs);
    return d * d;
  }
  double value(const Vec<3>& x) const { return quadratic_sigma_v(p, x[sigma], x[v]) + friction_term(x[phi], x[v]); }
  // The gradient of the branch x is on (v ≠ 0: f = F_s sign v; v = 0: dz²).
  Vec<3> gradient(const Vec<3>& x) const {
    const double dphi = x[v] != 0.0 ? 2.0 * (x[phi] - p.Fs * sign_of(x[v])) : deadzone_squared_derivative(x[phi], p.Fs);
    return {quadratic_sigma_v_ds(p, x[sigma], x[v]), dphi, quadratic_sigma_v_dv(p, x[sigma], x[v])};
  }
  // |x|_𝒜 of (19).
  double distance_to_attractor(const Vec<3>& x) const {
    return models::distance_to_attractor(x[sigma], x[phi], x[v], p.Fs);
  }
  // V as quadratic pieces for `check --prove` (paper_certificate_pieces.cpp).
  PiecewiseQuadratic quadratic_pieces() const;
};

struct HdeltaLyapunov27 {
  static constexpr int dim = 5;
  enum { sigma, phi, v, q, tau };
  FrictionPidParameters p;
  bool use_Finf = false;  // (37): the level F_∞ in place of F_s

  double level() const { return use_Finf ? p.Finf : p.Fs; }
  double value(const Vec<5>& x) const {
    const double aq = std::abs(x[q]), F = level();
    const double e = x[phi] - x[q] * F, d = deadzone(x[phi], F);
    return quadratic_sigma_v(p, x[sigma], x[v]) + aq * e * e + (1.0 - aq) * d * d;
  }
  Vec<5> gradient(const Vec<5>& x) const {
    const double aq = std::abs(x[q]), F = level();
    Vec<5> g = Vec<5>::Zero();
    g[sigma] = quadratic_sigma_v_ds(p, x[sigma], x[v]);
    g[phi] = aq * 2.0 * (x[phi] - x[q] * F) + (1.0 - aq) * deadzone_squared_derivative(x[phi], F);
    g[v] = quadratic_sigma_v_dv(p, x[sigma], x[v]);
    return g;
  }
  // V as quadratic pieces for `check --prove` (paper_certificate_pieces.cpp).
  PiecewiseQuadratic quadratic_pieces() const;
  // |x̄|_Ā, Ā = {σ = v = 0, φ ∈ F Sign(q)}.
  double distance_to_attractor(const Vec<5>& x) const {
    const double F = level();
    const double e = x[q] != 0.0 ? x[phi] - x[q] * F : deadzone(x[phi], F);
    return std::sqrt(x[sigma] * x[sigma] + x[v] * x[v] + e * e);
  }
};

struct ShiftedLyapunov35 {
  static constexpr int dim = 6;
  enum { sigma, phihat, v, q, tau, a };
  FrictionPidParameters p;

  double value(const Vec<6>& x) const { return quadratic_sigma_v(p, x[sigma], x[v]) + x[phihat] * x[phihat]; }
  Vec<6> gradient(const Vec<6>& x) const {
    Vec<6> g = Vec<6>::Zero();
    g[sigma] = quadratic_sigma_v_ds(p, x[sigma], x[v]);
    g[phihat] = 2.0 * x[phihat];
    g[v] = quadratic_sigma_v_dv(p, x[sigma], x[v]);
    return g;
  }
  // V as quadratic pieces for `check --prove` (paper_certificate_pieces.cpp).
  PiecewiseQuadratic quadratic_pieces() const;
  // Distance to the origin of (σ, φ̂, v).
  double distance_to_attractor(const Vec<6>& x) const {
    return std::sqrt(x[sigma] * x[sigma] + x[phihat] * x[phihat] + x[v] * x[v]);
  }
};

struct ResetStribeckLyapunov47 {
  static constexpr int dim = 6;
  enum { sigma, phi, v, b, q, tau };
  FrictionPidParameters p;

  double kpki() const { return p.kp / p.ki; }
  double value(const Vec<6>& x) const {
    const double aq = std::abs(x[q]), bq = x[b] * x[q];
    const double e = x[phi] - bq * p.Fs, d = deadzone(x[phi], p.Fs);
    return quadratic_sigma_v(p, x[sigma], x[v]) + aq * e * e + (1.0 - aq) * d * d +
           2.0 * kpki() * p.Fs * (bq * x[sigma] + (1.0 - aq) * std::abs(x[sigma]));
  }
  // The gradient of the piece with |σ| = s σ, s = ±1.
  Vec<6> piece_gradient(const Vec<6>& x, double s) const {
    const double aq = std::abs(x[q]), bq = x[b] * x[q];
    Vec<6> g = Vec<6>::Zero();
    g[sigma] = quadratic_sigma_v_ds(p, x[sigma], x[v]) + 2.0 * kpki() * p.Fs * (bq + (1.0 - aq) * s);
    g[phi] = aq * 2.0 * (x[phi] - bq * p.Fs) + (1.0 - aq) * deadzone_squared_derivative(x[phi], p.Fs);
    g[v] = quadratic_sigma_v_dv(p, x[sigma], x[v]);
    return g;
  }
  // The pieces active at ξ̄: s = sign σ, both at σ = 0. ∂V̄ₑ is their convex
  // hull (V̄ₑ is a smooth function plus a nonnegative multiple of
  // |σ| = max(σ, −σ)).
  std::vector<Vec<6>> generalized_gradient(const Vec<6>& x) const {
    if (x[sigma] > 0.0) return {piece_gradient(x, 1.0)};
    if (x[sigma] < 0.0) return {piece_gradient(x, -1.0)};
    return {piece_gradient(x, 1.0), piece_gradient(x, -1.0)};
  }
  // V as quadratic pieces for `check --prove` (paper_certificate_pieces.cpp).
  PiecewiseQuadratic quadratic_pieces() const;
  // |ξ̄|_Āₑ, Āₑ = {σ = v = 0, φ ∈ F_s Sign(b q)} (46).
  double distance_to_attractor(const Vec<6>& x) const {
    const double bq = x[b] * x[q];
    const double e = bq != 0.0 ? x[phi] - bq * p.Fs : deadzone(x[phi], p.Fs);
    return std::sqrt(x[sigma] * x[sigma] + x[v] * x[v] + e * e);
  }
};

}  // namespace hybrid::models
