// The user guide's example of data that depend on hybrid time: the
// sample-and-hold loop z' = z + u, u⁺ = −3 z every T = 0.1, as one model
// struct with a timer and as an interconnection of a linear subsystem and a
// zero-order hold, both against the closed-form recursion of the samples;
// and a flow map of (x, t). Exits 1 if a sample is off by more than 1e-9.
#include <cmath>
#include <cstdio>

#include "hybrid/interconnection.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/subsystems/linear_system.hpp"
#include "hybrid/subsystems/zero_order_hold.hpp"

using namespace hybrid;

// x = (z, u, tau): the hold is a timer and a component with zero flow.
struct SampleAndHold {
  static constexpr int dim = 3;
  enum { z, u, tau };
  double period = 0.1;

  Vec<3> flow(const Vec<3>& x) const { return {x[z] + x[u], 0.0, 1.0}; }
  Vec<3> jump(const Vec<3>& x) const { return {x[z], -3.0 * x[z], 0.0}; }
  Set<3> flow_set() const { return at_most(tau, period); }
  Set<3> jump_set() const { return at_least(tau, period); }
};

// A flow map of (x, t) and a jump map of (x, t, j): x' = cos t, so x = sin t
// from x0 = 0, and one jump x+ = x - 2 sin t at t = 1 (D reads hybrid time:
// t >= 1 and j <= 0), so x = sin t - 2 sin 1 after it.
struct Driven {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&, double t) const { return Vec<1>{std::cos(t)}; }
  Vec<1> jump(const Vec<1>& x, double t, long) const { return Vec<1>{x[0] - 2.0 * std::sin(t)}; }
  Set<1> flow_set() const { return everywhere(); }
  Set<1> jump_set() const { return time_at_least<dim>(1.0) && jump_count_at_most<dim>(0.0); }
};

Interconnection sample_and_hold_network() {
  subsystems::LinearSystem<1, 1, 1> plant;  // z' = z + u, y = -3 z
  plant.A << 1.0;
  plant.B << 1.0;
  plant.C << -3.0;
  Interconnection net;
  const int p = net.add(make_subsystem("plant", plant));
  const int h = net.add(make_subsystem("hold", subsystems::ZeroOrderHold{.period = 0.1}));
  net.connect(p, 0, h, 0);  // the hold samples y = -3 z
  net.connect(h, 0, p, 0);  // the plant's input is the held sample
  return net;
}

int main() {
  const SimulationOptions options{.rtol = 1e-12, .atol = 1e-14};
  const auto one = simulate(SampleAndHold{}, {1.0, 0.0, 0.0}, Horizon{.t = 1.05}, options);
  const Interconnection net = sample_and_hold_network();
  CvodeIntegrator cvode;  // plant z0 = 1; hold: held u0 = 0, tau0 = 0
  const auto two =
      simulate_erased(net.model(), net.initial_state({{1.0}, {0.0, 0.0}}), Horizon{.t = 1.05}, options, cvode);
  // z_{k+1} = e^T z_k + (e^T - 1) u_k, u_{k+1} = -3 z_{k+1}.
  double z = 1.0, u = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < one.events.size() && k < two.events.size(); ++k) {
    z = std::exp(0.1) * z + (std::exp(0.1) - 1.0) * u;
    u = -3.0 * z;
    worst = std::max({worst, std::abs(one.events[k].x_before[0] - z), std::abs(two.events[k].x_before[0] - z)});
    std::printf("sample %2zu at t = %.6f: z = %.9f\n", k + 1, one.events[k].t, one.events[k].x_before[0]);
  }
  const auto driven = simulate(Driven{}, Vec<1>{0.0}, Horizon{.t = 2.0}, options);
  const double x_end = driven.arc.x(driven.arc.size() - 1)[0];
  std::printf("samples %zu and %zu, worst error %.1e; driven x(2) = %.9f (closed form %.9f)\n", one.events.size(),
              two.events.size(), worst, x_end, std::sin(2.0) - 2.0 * std::sin(1.0));
  const bool ok = one.events.size() == 10 && two.events.size() == 10 && worst < 1e-9 &&
                  std::abs(x_end - (std::sin(2.0) - 2.0 * std::sin(1.0))) < 1e-8;
  return ok ? 0 : 1;
}
