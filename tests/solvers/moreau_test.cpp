// Moreau time-stepping (solvers/moreau_solver.hpp) on relay inclusions and
// the paper's closed loops. Expected values: closed forms (x' ∈ −Sign x),
// the agreement docs/paper_notes.md states (Algorithm 1's fixed point is the prox
// step), and the sets of (30c).
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/arc_operations.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/convergence_metrics.hpp"

namespace hybrid {
namespace {

using models::PidLoop;
using models::ResetPidLoop;
using models::TwoStepResetPid;

// x' ∈ −Sign(x): B = c = 1, F = 1, f = 0. From x0 = 1 the solution is
// max(1 − t, 0); backward Euler in the relay gives x_k = max(1 − k h, 0)
// exactly at the nodes (docs/numerics.md).
struct SignInclusion {
  static constexpr int dim = 1;
  Vec<1> smooth_flow(const Vec<1>&) const { return Vec<1>::Zero(); }
  Vec<1> relay_input() const { return Vec<1>::Ones(); }
  Vec<1> relay_output() const { return Vec<1>::Ones(); }
  double relay_bound() const { return 1.0; }
  Eigen::Matrix<double, 1, 1> linear_part() const { return Eigen::Matrix<double, 1, 1>::Zero(); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

TEST(Moreau, SignInclusionIsExactAtTheNodes) {
  for (MoreauVariant variant : {MoreauVariant::prox, MoreauVariant::theta}) {
    // h = 1/8: every node value 1 − k/8 is a binary fraction, so "exact" is
    // bitwise equality.
    const auto r = simulate_moreau(SignInclusion{}, Vec<1>{1.0}, Horizon{.t = 2.0}, {.h = 0.125, .variant = variant});
    ASSERT_EQ(r.simulation.arc.size(), 17u);
    for (std::size_t k = 0; k < r.simulation.arc.size(); ++k) {
      EXPECT_EQ(r.simulation.arc.x(k)[0], std::max(1.0 - 0.125 * k, 0.0)) << "node " << k;
    }
    // h = 0.1 is not a binary fraction: the recursion x − h rounds once per
    // step, so allow k ulps of 1.
    const auto q = simulate_moreau(SignInclusion{}, Vec<1>{1.0}, Horizon{.t = 2.0}, {.h = 0.1, .variant = variant});
    for (std::size_t k = 0; k < q.simulation.arc.size(); ++k) {
      EXPECT_NEAR(q.simulation.arc.x(k)[0], std::max(1.0 - 0.1 * k, 0.0), 1e-16 * (k + 1)) << "node " << k;
    }
    EXPECT_EQ(q.simulation.arc.x(q.simulation.arc.size() - 1)[0], 0.0);  // stuck exactly at 0
  }
}

TEST(Moreau, Algorithm1AgreesWithTheProxStep) {
  // docs/paper_notes.md: the fixed point of lines 7-13 solves (13)-(14) exactly; with
  // tolerance 1e-14 the iterates are within ~1e-14 of it, and 2e4 steps of
  // a contracting loop keep the difference below 1e-12.
  const PidLoop loop;
  const Horizon h{.t = 20.0};
  const auto a = simulate_moreau(loop, Vec<3>{2.0, 0.0, 0.0}, h,
                                 {.h = 1e-3, .variant = MoreauVariant::algorithm1, .fixed_point_tolerance = 1e-14});
  const auto p = simulate_moreau(loop, Vec<3>{2.0, 0.0, 0.0}, h, {.h = 1e-3, .variant = MoreauVariant::prox});
  ASSERT_EQ(a.simulation.arc.size(), p.simulation.arc.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < a.simulation.arc.size(); ++k) {
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(a.simulation.arc.x(k)[i] - p.simulation.arc.x(k)[i]));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(a.fixed_point_iterations, a.simulation.stats.steps);  // it did iterate
}

// Stick: v = 0 exactly and the multiplier inside [−F_s, F_s]; slip: the
// multiplier is ±F_s. Checked per step for all three variants.
TEST(Moreau, StickPhasesHaveZeroVelocityAndBoundedMultiplier) {
  for (bool stribeck : {false, true}) {
    PidLoop loop;
    loop.stribeck = stribeck;
    for (MoreauVariant variant : {MoreauVariant::algorithm1, MoreauVariant::prox, MoreauVariant::theta}) {
      const auto r = simulate_moreau(loop, Vec<3>{2.0, 0.0, 0.0}, Horizon{.t = 20.0},
                                     {.h = 1e-3, .variant = variant, .fixed_point_tolerance = 1e-14});
      const auto& arc = r.simulation.arc;
      long stick_steps = 0;
      for (std::size_t k = 1; k < arc.size(); ++k) {
        const double lam = r.multiplier[k];
        ASSERT_LE(std::abs(lam), loop.p.Fs * (1.0 + 1e-15)) << "step " << k;
        const bool stick = std::abs(lam) < loop.p.Fs;
        if (stick) {
          ++stick_steps;
          EXPECT_EQ(arc.x(k)[2], 0.0) << "stick step " << k << " has v != 0";
        }
      }
      EXPECT_GT(stick_steps, 100) << "the solution from (2, 0, 0) sticks (Fig. 7)";
    }
  }
}

TEST(Moreau, ResetsHappenWhere30cSays) {
  const ResetPidLoop loop;
  const auto r = simulate_moreau(loop, Vec<4>{2.0, 0.0, 0.0, 0.0}, Horizon{.t = 40.0}, {.h = 1e-3});
  ASSERT_GE(r.simulation.events.size(), 3u);
  const double tol = 1e-9;  // the solver's membership tolerance
  for (const auto& e : r.simulation.events) {
    const auto& x = e.x_before;
    EXPECT_LE(x[1] * x[0], tol) << "phi sigma <= 0 at t = " << e.t;
    EXPECT_LE(x[1] * x[2], tol) << "phi v <= 0 at t = " << e.t;
    EXPECT_GE(x[3], loop.p.delta - tol) << "tau >= delta at t = " << e.t;
    EXPECT_EQ(e.x_after[1], -loop.p.alpha * x[1]);  // (30b)
    EXPECT_EQ(e.x_after[3], 0.0);
  }
}

double distance_A(std::span<const double> x) { return models::distance_to_attractor(x[0], x[1], x[2], 1.0); }

TEST(Moreau, ResetsSettleFarFasterThanPlainPid) {
  // Settling time to |x|_A ≤ 1e-3 (the paper's Fig. 12 comparison), h = 1e-3.
  const Horizon h{.t = 400.0};
  const MoreauOptions o{.h = 1e-3, .sample_every = 10};
  const auto plain = simulate_moreau(PidLoop{}, Vec<3>{2.0, 0.0, 0.0}, h, o);
  const auto reset = simulate_moreau(ResetPidLoop{}, Vec<4>{2.0, 0.0, 0.0, 0.0}, h, o);
  const double t_plain = verification::settling_time(plain.simulation.arc, distance_A, 1e-3);
  const double t_reset = verification::settling_time(reset.simulation.arc, distance_A, 1e-3);
  std::printf("settling time to |x|_A <= 1e-3 from (2, 0, 0): PID %.3f, reset PID (30) %.3f\n", t_plain, t_reset);
  ASSERT_TRUE(std::isfinite(t_reset));
  // "Far faster": plain PID has not settled by t = 400 (its |x|_A decays
  // only through ever longer stick phases, (29)); with resets it settles at
  // ~42 (measured). Asserted: a factor of at least 3, and settled.
  EXPECT_GT(t_plain, 3.0 * t_reset);
  EXPECT_LT(t_reset, 100.0);
}

TEST(Moreau, StribeckHuntsWithPidAndConvergesWithTheTwoStepReset) {
  // Fig. 5/8: plain PID on the Stribeck plant oscillates forever (hunting);
  // (39) converges (Theorem 3). From (1, 0.75, 0) over [0, 200], h = 1e-3.
  const Horizon h{.t = 200.0};
  const MoreauOptions o{.h = 1e-3, .sample_every = 10};
  PidLoop pid;
  pid.stribeck = true;
  const auto hunting = simulate_moreau(pid, Vec<3>{1.0, 0.75, 0.0}, h, o);
  const auto reset = simulate_moreau(TwoStepResetPid{}, Vec<4>{1.0, 0.75, 0.0, 1.0}, h, o);
  auto abs_sigma = [](std::span<const double> x) { return std::abs(x[0]); };
  auto window_max = [&](const SimulationResult& r, double a, double b) {
    const auto w = restrict_t(r.arc, a, b);
    return verification::max_after(w, abs_sigma, a);
  };
  const double pid_mid = window_max(hunting.simulation, 100.0, 150.0);
  const double pid_late = window_max(hunting.simulation, 150.0, 200.0);
  const double reset_late = window_max(reset.simulation, 150.0, 200.0);
  const double dist_reset = distance_A(reset.simulation.arc.x(reset.simulation.arc.size() - 1));
  std::printf("max |sigma|: PID [100,150] %.4g, [150,200] %.4g; (39) [150,200] %.4g; |x|_A(200) with (39) %.4g\n",
              pid_mid, pid_late, reset_late, dist_reset);
  // Hunting: the σ amplitude (measured 0.138, a limit cycle) stays far from
  // 0 (margin 2.7× over 0.05) and does not decay (ratio of consecutive
  // windows ≥ 0.9; measured 1.0000).
  EXPECT_GT(pid_late, 0.05);
  EXPECT_GT(pid_late, 0.9 * pid_mid);
  // (39): σ is below 1e-2 after t = 150 (measured 5.7e-4, a stick phase of
  // the slow, non-exponential convergence the paper describes; margin 17×)
  // and at least 10× below the hunting amplitude.
  EXPECT_LT(reset_late, 1e-2);
  EXPECT_LT(reset_late, 0.1 * pid_late);
  EXPECT_LT(dist_reset, 1e-2);
}

TEST(Moreau, DecimationKeepsJumpSamples) {
  const auto full = simulate_moreau(ResetPidLoop{}, Vec<4>{2.0, 0.0, 0.0, 0.0}, Horizon{.t = 20.0}, {.h = 1e-3});
  const auto thin =
      simulate_moreau(ResetPidLoop{}, Vec<4>{2.0, 0.0, 0.0, 0.0}, Horizon{.t = 20.0}, {.h = 1e-3, .sample_every = 100});
  ASSERT_EQ(full.simulation.arc.jump_count(), thin.simulation.arc.jump_count());
  EXPECT_EQ(full.simulation.arc.jump_times(), thin.simulation.arc.jump_times());
  const auto ji = thin.simulation.arc.jump_sample_indices();
  for (std::size_t n = 0; n < ji.size(); ++n) {
    // The pre-jump sample is the state at the jump time.
    EXPECT_EQ(thin.simulation.arc.t(ji[n]), thin.simulation.arc.jump_times()[n]);
  }
  EXPECT_LT(thin.simulation.arc.size(), full.simulation.arc.size() / 50);
  EXPECT_EQ(thin.simulation.arc.end_time().t, 20.0);
}

TEST(Moreau, BadOptionsAndModelsAreRefused) {
  EXPECT_THROW(simulate_moreau(PidLoop{}, Vec<3>{1.0, 0.0, 0.0}, Horizon{.t = 1.0}, {.h = 0.0}), InvalidArgument);
  EXPECT_THROW(simulate_moreau(PidLoop{}, Vec<3>{1.0, 0.0, 0.0}, Horizon{.t = 1.0}, {.theta = 0.2}), InvalidArgument);
  EXPECT_THROW(simulate_moreau(SignInclusion{}, Vec<1>{1.0}, Horizon{.t = 1.0}, {.variant = MoreauVariant::algorithm1}),
               InvalidArgument);  // no physical coordinates
  EXPECT_THROW(simulate_moreau(PidLoop{}, Vec<3>{NAN, 0.0, 0.0}, Horizon{.t = 1.0}), InvalidArgument);
}

}  // namespace
}  // namespace hybrid
