// Representation results of the paper, checked numerically: the automata
// (23), (32), (33), (44) against the inclusions (17), (30), (39) simulated by
// Moreau time-stepping, and the automata's own structural properties
// (coordinate change (33a), homogeneity Lemma 4, Conjecture 1).
//
// Automata run event-driven with CVODE at rtol 1e-12 / atol 1e-14 (their
// error, ~1e-10, stays far below the Moreau errors measured here) and
// max_step 2e-3 (so that the sup distance, taken at the automaton's samples,
// sees every part of the solution).
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/arc_operations.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/representation_check.hpp"

namespace hybrid {
namespace {

using namespace models;
using verification::AutomatonCandidate;

const SimulationOptions kAutomatonOptions{.priority = Priority::model, .rtol = 1e-12, .atol = 1e-14, .max_step = 2e-3};

// Every maximal solution from x0 (set-valued G explored); none when the
// automaton refuses x0 (outside Ξ̄).
template <class M>
AutomatonCandidate candidate(const M& m, const Vec<M::dim>& x0, double T) {
  AutomatonCandidate c;
  c.initial_state.assign(x0.data(), x0.data() + M::dim);
  try {
    for (auto& s : explore(m, x0, Horizon{.t = T, .j = 10000}, {.max_solutions = 64}, kAutomatonOptions).solutions) {
      c.solutions.push_back(std::move(s.result));
    }
  } catch (const InvalidArgument&) {
  }
  return c;
}

std::vector<double> tau_grid(double delta) { return {0.0, 0.5 * delta, delta, 1.5 * delta, 2.0 * delta}; }

void first_three(std::span<const double> a, std::span<double> x) {
  for (int i = 0; i < 3; ++i) x[i] = a[i];
}

TEST(Representation, Lemma3PidCoulombIsRepresentedByHdeltaCoulomb) {
  const double T = 20.0;
  const HdeltaCoulomb automaton;
  const PidLoop inclusion;
  // Five initial conditions: the paper's kind (stick first), one with
  // v0 ≠ 0, one with |φ0| > F_s (slip at once), and two more.
  const std::vector<Vec<3>> ics{
      {2.0, 0.0, 0.0}, {-1.5, 0.3, 0.0}, {0.5, 0.2, 0.8}, {1.0, 2.5, 0.0}, {-0.5, -1.2, -0.3}};
  for (const Vec<3>& x0 : ics) {
    std::vector<AutomatonCandidate> candidates;
    for (double q0 : {-1.0, 0.0, 1.0}) {
      for (double tau0 : tau_grid(automaton.dwell())) {
        candidates.push_back(candidate(automaton, Vec<5>{x0[0], x0[1], x0[2], q0, tau0}, T));
      }
    }
    std::vector<double> d;
    for (double h : {1e-2, 1e-3, 1e-4}) {
      const auto incl = simulate_moreau(inclusion, x0, Horizon{.t = T}, {.h = h, .variant = MoreauVariant::theta});
      const auto rep = verification::compare_representation(incl.simulation.arc, candidates, first_three, T);
      ASSERT_GT(rep.complete, 0) << rep.message;
      // The search compares at the automaton's samples, where the Moreau arc
      // is interpolated linearly: across a slip-to-stick kink of v that costs
      // O(h) whatever the scheme's order. The distance of the matched solution
      // is therefore measured at the Moreau nodes, with the automaton sampled
      // there from its dense output.
      SimulationOptions on_nodes = kAutomatonOptions;
      on_nodes.output_times = incl.simulation.arc.times();
      const Vec<5> matched = Eigen::Map<const Vec<5>>(rep.matched.data());
      const auto exact = simulate(automaton, matched, Horizon{.t = T}, on_nodes);
      const HybridArc projected =
          verification::project_arc(exact.arc, first_three, incl.simulation.arc.component_names());
      d.push_back(verification::sup_distance_at_samples(incl.simulation.arc, projected));
    }
    const double order = std::log10(d[0] / d[2]) / 2.0;
    std::printf(
        "Lemma 3 x0 = (%g, %g, %g): sup distance at the nodes %.3e, %.3e, %.3e (h = 1e-2, 1e-3, 1e-4), order %.2f\n",
        x0[0], x0[1], x0[2], d[0], d[1], d[2], order);
    EXPECT_LT(d[2], 1e-6);  // the bound at h = 1e-4
    EXPECT_GE(order, 1.8);  // θ = ½ is second order (MoreauConvergence)
  }
}

// (30) vs (32) from the initial conditions of Conjecture 1, (σ0, F_s sign σ0, 0).
TEST(Representation, ResetLaw30IsRepresentedBy32InBothReadings) {
  const double T = 20.0;
  for (double reading : {0.0, 1.0}) {
    HdeltaResetCoulomb automaton;
    automaton.reading = reading;
    for (double sigma0 : {2.0, -1.5}) {
      const double s = sigma0 > 0 ? 1.0 : -1.0;
      std::vector<AutomatonCandidate> candidates;
      for (double q0 : {-1.0, 0.0, 1.0}) {
        for (double tau0 : tau_grid(automaton.dwell())) {
          candidates.push_back(candidate(automaton, Vec<6>{sigma0, s, 0.0, q0, tau0, s}, T));
        }
      }
      std::vector<double> eps;
      for (double h : {1e-2, 1e-3, 1e-4}) {
        const auto incl =
            simulate_moreau(ResetPidLoop{}, Vec<4>{sigma0, s, 0.0, 2.0 * automaton.dwell()}, Horizon{.t = T}, {.h = h});
        const std::array<int, 3> physical{0, 1, 2};
        const HybridArc x3 = select_components(incl.simulation.arc, physical);
        const auto rep = verification::compare_representation(x3, candidates, first_three, T);
        ASSERT_GT(rep.complete, 0) << rep.message;
        eps.push_back(rep.closeness.epsilon);
        if (reading == 1.0 && h == 1e-2) EXPECT_GT(rep.ended_early, 0);  // the literal reading's dead branches
      }
      std::printf("(30) vs (32) %s, sigma0 = %g: (tau, eps)-closeness eps = %.3e, %.3e, %.3e\n",
                  reading == 0.0 ? "deterministic" : "literal", sigma0, eps[0], eps[1], eps[2]);
      ASSERT_TRUE(std::isfinite(eps[2])) << "jump counts differ";
      EXPECT_LT(eps[1], eps[0]);
      EXPECT_LT(eps[2], eps[1]);
    }
  }
}

TEST(Representation, CoordinateChange33aMaps32Onto33JumpForJump) {
  const double T = 20.0;
  const HdeltaResetCoulomb bar;
  const HdeltaResetCoulombShifted hat;
  const Vec<6> x0{2.0, 1.0, 0.0, 0.0, 0.02, 1.0};
  const Vec<6> xhat0{2.0, 1.0 - 1.0 * bar.p.Fs, 0.0, 0.0, 0.02, 1.0};  // φ̂ = φ − a F_s
  const auto a = simulate(bar, x0, Horizon{.t = T}, kAutomatonOptions);
  const auto b = simulate(hat, xhat0, Horizon{.t = T}, kAutomatonOptions);
  ASSERT_EQ(a.cause, TerminationCause::t_reached) << a.message;
  ASSERT_EQ(a.arc.jump_count(), b.arc.jump_count());
  const auto ta = a.arc.jump_times(), tb = b.arc.jump_times();
  double worst = 0.0;
  for (std::size_t k = 0; k < ta.size(); ++k) EXPECT_NEAR(ta[k], tb[k], 1e-8);
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    const auto& xa = a.events[k].x_after;
    const auto& xb = b.events[k].x_after;
    worst = std::max(
        {worst, std::abs(xa[0] - xb[0]), std::abs((xa[1] - xa[5] * bar.p.Fs) - xb[1]), std::abs(xa[2] - xb[2])});
    EXPECT_EQ(xa[3], xb[3]);
    EXPECT_EQ(xa[5], xb[5]);
  }
  std::printf("(32) vs (33): %zu jumps, worst state difference after a jump %.3e\n", ta.size(), worst);
  EXPECT_LT(worst, 1e-8);
}

TEST(Representation, Lemma4HomogeneityOfTheShiftedAutomaton) {
  const double T = 20.0;
  HdeltaResetCoulombShifted hat;
  hat.p.alpha = 1.0;
  const Vec<6> x0{2.0, 0.3, 0.0, 0.0, 0.02, 1.0};
  const auto base = simulate(hat, x0, Horizon{.t = T}, kAutomatonOptions);
  ASSERT_GT(base.arc.jump_count(), 3);
  for (double lambda : {0.1, 10.0}) {
    Vec<6> xl = x0;
    xl.head<3>() *= lambda;
    const auto scaled = simulate(hat, xl, Horizon{.t = T}, kAutomatonOptions);
    ASSERT_EQ(scaled.arc.jump_count(), base.arc.jump_count()) << "lambda " << lambda;
    const auto t0 = base.arc.jump_times(), t1 = scaled.arc.jump_times();
    for (std::size_t k = 0; k < t0.size(); ++k) EXPECT_NEAR(t1[k], t0[k], 1e-8 * (1.0 + t0[k])) << "lambda " << lambda;
    for (std::size_t k = 0; k < base.events.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        const double expect = lambda * base.events[k].x_after[i];
        EXPECT_NEAR(scaled.events[k].x_after[i], expect, 1e-8 * (std::abs(expect) + lambda)) << "lambda " << lambda;
      }
    }
  }
}

// Times between resets (g₀ jumps: φ changes) and ratios of σ at consecutive
// resets along (32) with α = 1 from (σ0, F_s sign σ0, 0).
struct ResetPattern {
  std::vector<double> times, sigmas;
};
ResetPattern resets_of(const SimulationResult& r, int phi_index) {
  ResetPattern p;
  for (const auto& e : r.events) {
    if (e.x_after[phi_index] != e.x_before[phi_index]) {
      p.times.push_back(e.t);
      p.sigmas.push_back(e.x_before[0]);
    }
  }
  return p;
}

TEST(Representation, Conjecture1ConstantInterResetTimesAndSigmaRatio) {
  const double T = 30.0;
  HdeltaResetCoulomb bar;
  bar.p.alpha = 1.0;
  const auto a = simulate(bar, Vec<6>{2.0, 1.0, 0.0, 0.0, 0.02, 1.0}, Horizon{.t = T}, kAutomatonOptions);
  const ResetPattern p = resets_of(a, 1);
  ASSERT_GE(p.times.size(), 4u);
  const double dt = p.times[1] - p.times[0], ratio = p.sigmas[1] / p.sigmas[0];
  for (std::size_t k = 2; k < p.times.size(); ++k) {
    EXPECT_NEAR(p.times[k] - p.times[k - 1], dt, 1e-6) << "reset " << k;
    EXPECT_NEAR(p.sigmas[k] / p.sigmas[k - 1], ratio, 1e-6) << "reset " << k;
  }
  std::printf("Conjecture 1 along (32): inter-reset time %.9f, sigma ratio %.9f\n", dt, ratio);
  // Along (30) with Moreau the same quantities approach these as h shrinks.
  std::vector<double> dev;
  for (double h : {1e-2, 1e-3, 1e-4}) {
    const auto m = simulate_moreau(ResetPidLoop{}, Vec<4>{2.0, 1.0, 0.0, 0.02}, Horizon{.t = T}, {.h = h});
    const ResetPattern q = resets_of(m.simulation, 1);
    ASSERT_GE(q.times.size(), 4u);
    const double mdt = q.times[2] - q.times[1], mratio = q.sigmas[2] / q.sigmas[1];
    dev.push_back(std::max(std::abs(mdt - dt), std::abs(mratio - ratio)));
    std::printf("  (30) Moreau h = %g: inter-reset time %.6f, sigma ratio %.6f\n", h, mdt, mratio);
  }
  EXPECT_LT(dev[1], dev[0]);
  EXPECT_LT(dev[2], dev[1]);
}

TEST(Representation, Lemma7TwoStepResetIsRepresentedByHdeltaResetStribeck) {
  const double T = 20.0;
  const HdeltaResetStribeck automaton;
  const TwoStepResetPid inclusion;
  const double k = inclusion.p.kp / inclusion.p.ki;
  // Three initial conditions in Ξ of (39a): x_c(0) = 0, i.e. φ0 = (k_p/k_i) σ0.
  for (double sigma0 : {1.0, -0.8, 2.0}) {
    const Vec<4> xi0{sigma0, k * sigma0, 0.0, 1.0};
    std::vector<AutomatonCandidate> candidates;
    for (double q0 : {-1.0, 0.0, 1.0}) {
      for (double tau0 : tau_grid(automaton.dwell())) {
        candidates.push_back(candidate(automaton, Vec<6>{xi0[0], xi0[1], xi0[2], xi0[3], q0, tau0}, T));
      }
    }
    auto project = [](std::span<const double> a, std::span<double> x) {
      for (int i = 0; i < 4; ++i) x[i] = a[i];  // (σ, φ, v, b)
    };
    std::vector<double> eps;
    for (double h : {1e-2, 1e-3, 1e-4}) {
      const auto incl = simulate_moreau(inclusion, xi0, Horizon{.t = T}, {.h = h});
      const auto rep = verification::compare_representation(incl.simulation.arc, candidates, project, T);
      ASSERT_GT(rep.complete, 0) << rep.message;
      eps.push_back(rep.closeness.epsilon);
    }
    std::printf("Lemma 7 sigma0 = %g: (tau, eps)-closeness eps = %.3e, %.3e, %.3e\n", sigma0, eps[0], eps[1], eps[2]);
    ASSERT_TRUE(std::isfinite(eps[2]));
    EXPECT_LT(eps[1], eps[0]);
    EXPECT_LT(eps[2], eps[1]);
  }
}

}  // namespace
}  // namespace hybrid
