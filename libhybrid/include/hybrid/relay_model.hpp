#pragma once
// Relay inclusions, a flow-map kind of their own (the friction law (2), (6b)):
//
//   x' ∈ f(x) − B F Sign(cᵀx)   x ∈ C        x⁺ = g(x)   x ∈ D
//
// with Sign(y) = {sign y} for y ≠ 0 and [−1, 1] at 0. The event-driven
// solvers cannot take them (the flow is set-valued on {cᵀx = 0}); the Moreau
// time-stepping solver does, and the automata of the paper represent them
// for the event-driven solvers.
//
// A relay model is a plain struct with
//   static constexpr int dim;
//   Vec<n> smooth_flow(const Vec<n>& x) const;   f
//   Vec<n> relay_input() const;                  B
//   Vec<n> relay_output() const;                 c   (cᵀB > 0)
//   double relay_bound() const;                  F > 0
//   jump(x), flow_set(), jump_set()              as for HybridModel
// and, detected when present:
//   Eigen::Matrix<double, n, n> linear_part() const;   A with f(x) = A x + r(x)
//                                    (the θ-method is implicit in A only)
//   bool smooth_flow_is_linear() const;                 true when f(x) = A x
//                                    exactly (r ≡ 0: smooth_flow computes A x
//                                    with the same roundings), so the θ step
//                                    skips r = f − A x
//   PidLoopCoordinates pid_loop() const;               the physical
//                                    coordinates Algorithm 1 of the paper works in
//   components                                          names
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hybrid/errors.hpp"
#include "hybrid/model.hpp"

namespace hybrid {

// A PID-controlled mass in the coordinates x = (σ, φ, v) of (16):
// σ = −k_i (s − r), φ = −k_p (s − r) − k_i x_c, gains normalized by m as in
// (7). Algorithm 1 steps the physical state (s, v, x_c) with the
// un-normalized gains k̄ = m k and forces F̄_s = m F_s, h(v) = m ψ(v).
struct PidLoopCoordinates {
  double m = 1.0;
  double kp = 0.0, ki = 0.0, kd = 0.0;  // normalized
  double Fs = 0.0;                      // normalized static friction
  std::function<double(double v)> psi;  // normalized velocity-weakening ψ (empty: 0)
  int sigma = 0, phi = 1, v = 2;        // component indices in x
  // A dwell timer τ = x[timer] whose smooth flow is τ' = 1 − dz₁(τ/δ) with
  // δ = timer_delta (the reset laws' regularization; models::timer_rate):
  // the PID steps advance it inline, by the same formula, instead of
  // calling smooth_flow for it. −1: none.
  int timer = -1;
  double timer_delta = 0.0;
};

template <class M>
concept RelayModel = requires(const M& m, const Vec<M::dim>& x) {
  requires M::dim >
  0;
  { m.smooth_flow(x) } -> std::convertible_to<Vec<M::dim>>;
  { m.relay_input() } -> std::convertible_to<Vec<M::dim>>;
  { m.relay_output() } -> std::convertible_to<Vec<M::dim>>;
  { m.relay_bound() } -> std::convertible_to<double>;
  requires HasJumpMap<M>;
  { m.flow_set() } -> std::convertible_to<StateSet>;
  { m.jump_set() } -> std::convertible_to<StateSet>;
};

// A relay model through function pointers (the Moreau solver is compiled
// once for all models).
struct ErasedRelayModel {
  int dim = 0;
  std::vector<std::string> component_names;
  StateSet flow_set, jump_set;
  std::vector<double> B, c;
  double F = 0.0;
  std::vector<double> A;  // row-major n×n linear part; empty when the model has none
  bool linear = false;    // f(x) = A x exactly (smooth_flow_is_linear()): θ needs no r = f − A x
  std::optional<PidLoopCoordinates> pid;
  const void* context = nullptr;
  void (*smooth_flow)(const void* context, const double* x, double* f) = nullptr;
  // G(x, t, j), as ErasedModel::jump.
  void (*jump)(const void* context, double t, long j, const double* x, std::vector<double>& successors) = nullptr;
};

template <RelayModel M>
ErasedRelayModel erase_relay(const M& model) {
  constexpr int n = M::dim;
  ErasedRelayModel e;
  e.dim = n;
  if constexpr (requires { M::components; }) {
    for (const auto& c : M::components) e.component_names.emplace_back(c);
  } else {
    for (int i = 0; i < n; ++i) e.component_names.push_back("x" + std::to_string(i + 1));
  }
  e.flow_set = model.flow_set();
  e.jump_set = model.jump_set();
  if (e.flow_set.reads_hybrid_time() || e.jump_set.reads_hybrid_time()) {
    // The Moreau loop tests membership at the state itself.
    throw InvalidArgument("relay model: sets of hybrid time (t, j) are not supported by the Moreau solver");
  }
  const Vec<n> B = model.relay_input(), c = model.relay_output();
  e.B.assign(B.data(), B.data() + n);
  e.c.assign(c.data(), c.data() + n);
  e.F = model.relay_bound();
  if constexpr (requires { model.linear_part(); }) {
    const Eigen::Matrix<double, n, n, Eigen::RowMajor> A = model.linear_part();
    e.A.assign(A.data(), A.data() + n * n);
    if constexpr (requires { model.smooth_flow_is_linear(); }) e.linear = model.smooth_flow_is_linear();
  }
  if constexpr (requires { model.pid_loop(); }) e.pid = model.pid_loop();
  e.context = &model;
  e.smooth_flow = [](const void* ctx, const double* x, double* f) {
    Eigen::Map<Vec<n>> out(f);
    out = static_cast<const M*>(ctx)->smooth_flow(Eigen::Map<const Vec<n>>(x));
  };
  e.jump = [](const void* ctx, double t, long j, const double* x, std::vector<double>& successors) {
    for (const Vec<n>& y : jump_successors(*static_cast<const M*>(ctx), Vec<n>(Eigen::Map<const Vec<n>>(x)), t, j)) {
      successors.insert(successors.end(), y.data(), y.data() + n);
    }
  };
  return e;
}

}  // namespace hybrid
