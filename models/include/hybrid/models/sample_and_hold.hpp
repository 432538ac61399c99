#pragma once
// Sample-and-hold feedback of a scalar plant, HyEQ's classic example:
//
//   z' = a z + u,   u held between samples,   u⁺ = −k z every T.
//
// Two equal forms: SampleAndHoldLoop, one model struct with a timer τ, and
// make_sample_and_hold_network, the interconnection of the linear subsystem
// (the plant, its output y = −k z) and the zero-order hold (u = the held
// sample of y). Closed form (variation of constants with u constant on each
// sampling interval [t_k, t_k + T], a ≠ 0):
//   z(t_k + s) = e^{a s} z_k + (e^{a s} − 1) u_k / a,   u_{k+1} = −k z(t_k + T).
#include <array>
#include <string>
#include <string_view>

#include "hybrid/errors.hpp"
#include "hybrid/interconnection.hpp"
#include "hybrid/state_set.hpp"
#include "hybrid/subsystems/linear_system.hpp"
#include "hybrid/subsystems/zero_order_hold.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::models {

// x = (z, u, τ): z' = a z + u, u' = 0, τ' = 1 on C = {τ ≤ T};
// (z, u, τ)⁺ = (z, −k z, 0) on D = {τ ≥ T}.
struct SampleAndHoldLoop {
  static constexpr int dim = 3;
  enum Component { z, u, tau };
  static constexpr std::array<std::string_view, dim> components{"z", "u", "tau"};
  double a = 1.0;       // plant pole
  double k = 3.0;       // feedback gain
  double period = 0.1;  // sampling period T > 0

  Vec<3> flow(const Vec<3>& x) const { return {a * x[z] + x[u], 0.0, 1.0}; }
  Vec<3> jump(const Vec<3>& x) const { return {x[z], -k * x[z], 0.0}; }
  StateSet flow_set() const { return at_most<dim>(tau, period); }
  StateSet jump_set() const { return at_least<dim>(tau, period); }
  void validate() const {
    if (!(period > 0.0)) throw InvalidArgument("period = " + std::to_string(period) + " is invalid: must be > 0");
  }
};

// The same loop as an interconnection: subsystem 0 the plant (state z),
// subsystem 1 the hold (state (held, τ)); composite state (z, held, τ,
// j_plant, j_hold).
inline Interconnection make_sample_and_hold_network(double a = 1.0, double k = 3.0, double period = 0.1) {
  subsystems::LinearSystem<1, 1, 1> plant;
  plant.A << a;
  plant.B << 1.0;
  plant.C << -k;  // the control law u = −k z, sampled by the hold
  const subsystems::ZeroOrderHold hold{.period = period};
  Interconnection net;
  const int p = net.add(make_subsystem("plant", plant));
  const int h = net.add(make_subsystem("hold", hold));
  net.connect(p, 0, h, 0);  // the hold samples y = −k z
  net.connect(h, 0, p, 0);  // the plant's input is the held sample
  return net;
}

}  // namespace hybrid::models
