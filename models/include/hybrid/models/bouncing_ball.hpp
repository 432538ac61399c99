#pragma once
// The bouncing ball, the "hello world" of hybrid systems.
//
//   x = (h, v)          height, velocity
//   C = { h ≥ 0 }                      F(x) = (v, −γ)
//   D = { h ≤ 0, v ≤ 0 }               G(x) = (0, −λ v)
//
// γ = gravity > 0, λ = restitution ∈ [0, 1). From (h0, 0) with h0 > 0 the
// impacts happen at t₁ = √(2h0/γ), then after flights of 2λᵏv₁/γ (v₁ = γt₁),
// accumulating at the Zeno time t₁ + 2λv₁/(γ(1−λ)).
#include <array>
#include <string_view>

#include "hybrid/errors.hpp"
#include "hybrid/state_set.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::models {

struct BouncingBall {
  static constexpr int dim = 2;
  enum Component { height, velocity };
  static constexpr std::array<std::string_view, dim> components{"height", "velocity"};

  double gravity = 9.81;
  double restitution = 0.8;

  Vec<2> flow(const Vec<2>& x) const { return {x[velocity], -gravity}; }
  Vec<2> jump(const Vec<2>& x) const { return {0.0, -restitution * x[velocity]}; }
  // at_least<dim>: the component index is checked against dim when this
  // compiles (Component<N>, state_set.hpp).
  StateSet flow_set() const { return at_least<dim>(height, 0.0); }
  StateSet jump_set() const { return at_most<dim>(height, 0.0) && at_most<dim>(velocity, 0.0); }

  void validate() const {
    if (!(gravity > 0.0)) throw InvalidArgument("gravity = " + std::to_string(gravity) + " is invalid: must be > 0");
    if (!(restitution >= 0.0 && restitution < 1.0)) {
      throw InvalidArgument("restitution = " + std::to_string(restitution) + " is invalid: must be in [0, 1)");
    }
  }
};

}  // namespace hybrid::models
