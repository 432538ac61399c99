#pragma once
// Two fireflies (the classic synchronization example of the HyEQ Toolbox),
// an interconnection of two identical subsystems.
//
// Firefly i: timer τᵢ ∈ [0, 1], τᵢ' = 1, output yᵢ = τᵢ, input uᵢ = τ of the
// other firefly.
//   Cᵢ = { τᵢ ≤ 1 }
//   Dᵢ = { τᵢ ≥ 1 } ∪ { uᵢ ≥ 1 }     it flashes, or the other one flashes
//   gᵢ(τᵢ, uᵢ) = 0                     if τᵢ ≥ 1 (it flashes and resets)
//              = (1 + ε) τᵢ            if (1 + ε) τᵢ < 1 (pushed forward)
//              = 0                     otherwise (pushed to 1: it flashes too)
// that is, the pushed firefly moves to min((1 + ε) τ, 1) and resets if that
// is 1. Both jump in the same composite jump, with inputs from before it.
#include "hybrid/interconnection.hpp"
#include "hybrid/state_set.hpp"

namespace hybrid::models {

struct Firefly {
  static constexpr int dim = 1, inputs = 1, outputs = 1;
  double eps = 0.3;  // coupling strength ε > 0
  Vec<1> flow(const Vec<1>&, const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>& tau, const Vec<1>&) const {
    if (tau[0] >= 1.0) return Vec<1>::Zero();
    const double pushed = (1.0 + eps) * tau[0];
    return Vec<1>::Constant(pushed < 1.0 ? pushed : 0.0);
  }
  Vec<1> output(const Vec<1>& tau) const { return tau; }
  // Over z = (τ, u): dim + inputs components.
  StateSet flow_set() const { return at_most<dim + inputs>(0, 1.0); }
  StateSet jump_set() const { return at_least<dim + inputs>(0, 1.0) || at_least<dim + inputs>(1, 1.0); }
};

// The two fireflies wired to each other; states τ1, τ2, then counters j_1, j_2.
inline Interconnection make_fireflies(double eps) {
  Interconnection net;
  Subsystem a = make_subsystem("firefly1", Firefly{.eps = eps});
  a.state_names = {"tau1"};
  Subsystem b = make_subsystem("firefly2", Firefly{.eps = eps});
  b.state_names = {"tau2"};
  const int i = net.add(std::move(a));
  const int k = net.add(std::move(b));
  net.connect(i, 0, k, 0);
  net.connect(k, 0, i, 0);
  return net;
}

}  // namespace hybrid::models
