#pragma once
// HyEQ's zero-order hold (the Toolbox's ZOH block), a typed subsystem for
// make_subsystem: a sample-and-hold of period T for one signal (hold
// several signals with one hold each: equal periods and timers sample them
// at the same instants, in one composite jump).
//
//   state (h, τ) ∈ ℝ × ℝ: the held sample and a timer
//   h' = 0,  τ' = 1                on C = {τ ≤ T}
//   h⁺ = u,  τ⁺ = 0                on D = {τ ≥ T}
//   y = h                          (the output does not depend on u)
//
// So the output is piecewise constant, and samples the input every T of
// ordinary time (at t₀ + T − τ₀, then every T). Start with τ₀ = T to sample
// at once, τ₀ = 0 to hold h₀ for a first full period.
#include <array>
#include <string_view>

#include "hybrid/state_set.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::subsystems {

struct ZeroOrderHold {
  static constexpr int dim = 2, inputs = 1, outputs = 1;
  enum Component { held, tau };
  static constexpr std::array<std::string_view, dim> components{"held", "tau"};

  double period = 0.1;  // T > 0

  Vec<dim> flow(const Vec<dim>&, const Vec<inputs>&) const { return {0.0, 1.0}; }
  Vec<dim> jump(const Vec<dim>&, const Vec<inputs>& u) const { return {u[0], 0.0}; }
  Vec<outputs> output(const Vec<dim>& x) const { return Vec<outputs>{x[held]}; }
  // Over z = (h, τ, u): only τ is read.
  StateSet flow_set() const { return at_most(tau, period); }
  StateSet jump_set() const { return at_least(tau, period); }
};

}  // namespace hybrid::subsystems
