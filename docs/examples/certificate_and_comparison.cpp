// The user guide's second example: check a Lyapunov certificate of the
// paper on samples of the flow and jump sets, then compare the differential
// inclusion with its hybrid automaton (Lemma 3). Exit status 0 when both
// agree with the paper.
#include <cmath>
#include <cstdio>

#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/paper_certificates.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybrid/verification/representation_check.hpp"
#include "hybrid/verification/state_samplers.hpp"

using namespace hybrid;
using namespace hybrid::verification;

int main() {
  // 1. Vbar (27) along H_delta (23), Table 1 gains: <grad V, f> <= -c v^2 with
  //    c = 2 (kp kd - ki) (Proposition 4) on C, and V(g(x)) <= V(x) on D.
  const models::HdeltaCoulomb automaton;
  const Certificate V = certificate_from(models::HdeltaLyapunov27{automaton.p}, "Vbar (27)");
  const double c = models::dissipation_rate(automaton.p);
  enum { sigma, phi, v, q, tau };
  const Box box{{-3, -3, -3, 0, 0}, {3, 3, 3, 0, 2 * automaton.p.delta}};
  // q is discrete, and C_stick, D_0 are thin (v = 0): set them exactly.
  const Projector thin = [](std::span<double> x, Random& rng) {
    x[q] = std::floor(3.0 * rng.uniform()) - 1.0;
    if (rng.uniform() < 0.5) x[v] = 0.0;
  };
  const auto in_C = sample_in_set(automaton.flow_set(), box, {.count = 20000, .seed = 1}, thin);
  const auto in_D = sample_in_set(automaton.jump_set(), box, {.count = 20000, .seed = 2}, thin);
  // Relative tolerance 1e-9: rounding of the cancelling terms, far below the
  // O(1) violation of a wrong coefficient.
  const auto flow = check_flow(
      erase(automaton), V, in_C,
      {.tolerance = 1e-9, .rate = [c](std::span<const double> x) { return c * x[v] * x[v]; }, .relative = true});
  const auto jump = check_jump(erase(automaton), V, in_D, {.tolerance = 1e-9, .relative = true});
  // describe(report) gives the whole story: sampler, acceptance, worst state.
  std::printf("Vbar (27) flow condition on %ld samples of C: %s (worst %.3g)\n", flow.samples,
              flow.holds ? "holds" : "fails", flow.worst);
  std::printf("Vbar (27) jump condition on %ld samples of D: %s (worst %.3g)\n", jump.samples,
              jump.holds ? "holds" : "fails", jump.worst);

  // 2. Lemma 3: the inclusion (17) (Moreau, theta = 1/2, h = 1e-3) and the
  //    automaton (23) (CVODE, rtol 1e-12) from the same state, compared at the
  //    Moreau nodes over [0, 10].
  const Horizon horizon{.t = 10.0};
  const auto inclusion =
      simulate_moreau(models::PidLoop{}, Vec<3>{2.0, 0.0, 0.0}, horizon, {.h = 1e-3, .variant = MoreauVariant::theta});
  SimulationOptions options{.priority = Priority::model, .rtol = 1e-12, .atol = 1e-14};
  options.output_times = inclusion.simulation.arc.times();
  const auto automaton_run = simulate(automaton, Vec<5>{2.0, 0.0, 0.0, 0.0, 0.02}, horizon, options);
  const auto projected = project_arc(
      automaton_run.arc, [](std::span<const double> x, std::span<double> y) { std::copy_n(x.begin(), 3, y.begin()); },
      inclusion.simulation.arc.component_names());
  const double distance = sup_distance_at_samples(inclusion.simulation.arc, projected);
  // Moreau time-stepping is first order at the stick/slip switches, so the
  // bound is h = 1e-3 (measured: 2.3e-7); a wrong automaton is off by O(1).
  std::printf("Lemma 3: sup distance inclusion vs automaton on [0, 10] = %.3g (bound h = 1e-3)\n", distance);
  const bool ok = flow.holds && jump.holds && distance <= 1e-3;
  std::printf("%s\n", ok ? "both agree with the paper" : "DISAGREEMENT");
  return ok ? 0 : 1;
}
