// Checks of a certificate along solutions with the data's own error as the
// allowance: Moreau data (solvers/moreau_error_estimate.hpp) and
// event-driven data (verification/arc_allowances.hpp).
//
// Prop. 1: V (25) does not rise along the Coulomb PID loop (17), so the
// check must hold for every variant, step and sampling; with Stribeck
// friction the loop hunts (Section 3.2) and V rises while it slips, so the
// same check must fail. Initial states, horizons, steps and gains other than
// the paper report's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <vector>

#include "hybrid/errors.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/paper_certificates.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/moreau_error_estimate.hpp"
#include "hybrid/verification/arc_allowances.hpp"
#include "hybrid/verification/lyapunov_check.hpp"

namespace {

using namespace hybrid;
namespace hm = hybrid::models;
namespace hv = hybrid::verification;

struct Certificate25 {
  hm::PidLyapunov25 v;
  double operator()(std::span<const double> x) const { return v.value(Vec<3>(x[0], x[1], x[2])); }
  void gradient(std::span<const double> x, std::span<double> g) const {
    const Vec<3> d = v.gradient(Vec<3>(x[0], x[1], x[2]));
    for (int i = 0; i < 3; ++i) g[i] = d[i];
  }
};

struct MoreauCheck {
  hv::ArcCheckReport report;
  // The largest rise / allowance over the steps that rise by more than V's
  // rounding (1e-12 V(x0)): how close the allowance comes to being used up.
  double largest_ratio = 0.0;
};

// The check of the paper report: (rise − allowance) / V(x0) <= 1e-12, the
// rounding of V's evaluation (V's terms are within 1e3 of V(x0) here).
MoreauCheck check_moreau(const hm::PidLoop& loop, const Vec<3>& x0, const MoreauOptions& o, double T) {
  const auto arc = simulate_moreau(loop, x0, Horizon{.t = T}, o).simulation.arc;
  const Certificate25 V{hm::PidLyapunov25{loop.p}};
  const ErasedRelayModel erased = erase_relay(loop);
  const MoreauAllowance a =
      moreau_error_allowance(erased, o, [&V](std::span<const double> x, std::span<double> g) { V.gradient(x, g); });
  // Each step's allowance as the check computes it, kept for the ratios
  // (computing it again would double the test's time).
  std::vector<double> allowance(arc.size(), 0.0);
  const hv::StepAllowance recorded = [&](const HybridArc& data, std::size_t k) {
    return allowance[k] = a.flow_allowance(data, k);
  };
  MoreauCheck c;
  c.report = hv::check_along_arc(arc, V, {.flow_tolerance = 1e-12, .scale = V(arc.x(0)), .flow_allowance = recorded});
  for (std::size_t k = 0; k + 1 < arc.size(); ++k) {
    const double rise = V(arc.x(k + 1)) - V(arc.x(k));
    if (rise > 1e-12 * V(arc.x(0)) && !arc.is_jump(k)) c.largest_ratio = std::max(c.largest_ratio, rise / allowance[k]);
  }
  return c;
}

std::vector<hm::FrictionPidParameters> gains() {
  hm::FrictionPidParameters other;  // Table 2 (b)-like: faster, still kp kd > ki
  other.kp = 5.0;
  other.ki = 2.5;
  other.kd = 3.0;
  other.Fs = 0.8;
  return {hm::FrictionPidParameters{}, other};
}

const std::vector<Vec<3>>& initial_states() {
  static const std::vector<Vec<3>> x{{1.2, -2.0, 0.5}, {-0.7, 2.6, 0.0}, {2.5, 0.3, -1.0}, {0.4, 1.7, 0.0}};
  return x;
}

std::string label(MoreauVariant variant, double h, long every, const Vec<3>& x0, const hm::FrictionPidParameters& p) {
  std::ostringstream os;
  os << to_string(variant) << ", h = " << h << ", every " << every << ", x0 = (" << x0.transpose() << "), kp " << p.kp;
  return os.str();
}

template <class Body>
void for_each_case(Body body) {
  for (const auto& p : gains()) {
    for (auto variant : {MoreauVariant::prox, MoreauVariant::algorithm1, MoreauVariant::theta}) {
      for (double h : {1e-3, 2.5e-4}) {
        for (long every : {1L, 10L}) {
          for (const auto& x0 : initial_states())
            body(p, MoreauOptions{.h = h, .variant = variant, .sample_every = every}, x0);
        }
      }
    }
  }
}

TEST(MoreauAllowance, V25HoldsAlongTheCoulombPidLoopForEveryVariantStepAndSampling) {
  double largest = 0.0;
  for_each_case([&largest](const hm::FrictionPidParameters& p, const MoreauOptions& o, const Vec<3>& x0) {
    hm::PidLoop loop;
    loop.p = p;
    const auto c = check_moreau(loop, x0, o, 10.0);
    const auto& r = c.report;
    EXPECT_TRUE(r.holds()) << label(o.variant, o.h, o.sample_every, x0, p) << ": " << hv::describe(r.flow) << "; rise "
                           << r.flow_at.rise << ", allowance " << r.flow_at.allowance << " at t = " << r.flow_at.t;
    EXPECT_GT(r.flow.samples, 100);
    largest = std::max(largest, c.largest_ratio);
  });
  // docs/numerics.md quotes this: the margin the factor κ = 2 leaves.
  std::cout << "  Coulomb PID: largest rise / allowance over 96 runs = " << largest << "\n";
  EXPECT_LT(largest, 1.0);
}

// The hunting rises are O(h) per step (the slip's own dV/dt > 0), the
// allowance O(h^2): the excess must be far above the rounding tolerance,
// and some step of every run must rise far beyond its allowance.
TEST(MoreauAllowance, V25FailsAlongTheHuntingStribeckPidLoop) {
  double smallest = std::numeric_limits<double>::infinity();
  for_each_case([&smallest](const hm::FrictionPidParameters& p, const MoreauOptions& o, const Vec<3>& x0) {
    if (p.kp != hm::FrictionPidParameters{}.kp) return;  // Table 1's Stribeck curve (15) is stated for Table 1
    hm::PidLoop loop;
    loop.stribeck = true;
    const auto c = check_moreau(loop, x0, o, 10.0);
    EXPECT_FALSE(c.report.holds()) << label(o.variant, o.h, o.sample_every, x0, p);
    EXPECT_GT(c.report.flow.worst, 1e-6) << label(o.variant, o.h, o.sample_every, x0, p) << ": "
                                         << hv::describe(c.report.flow);
    smallest = std::min(smallest, c.largest_ratio);
  });
  std::cout << "  Stribeck PID: smallest over 48 runs of the largest rise / allowance = " << smallest << "\n";
  EXPECT_GT(smallest, 10.0);
}

TEST(MoreauAllowance, AnArcOfOtherOptionsIsRefused) {
  const hm::PidLoop loop;
  const auto arc = simulate_moreau(loop, Vec<3>(1.0, 2.0, 0.0), Horizon{.t = 1.0}, {.h = 1e-3}).simulation.arc;
  const ErasedRelayModel erased = erase_relay(loop);
  const MoreauAllowance a = moreau_error_allowance(erased, {.h = 2e-3}, [](auto, std::span<double> g) {
    for (double& v : g) v = 1.0;
  });
  EXPECT_THROW(a.flow_allowance(arc, 3), InvalidArgument);
  EXPECT_THROW(moreau_error_allowance(erased, {.h = 1e-3}, {}), InvalidArgument);
  EXPECT_THROW(moreau_error_allowance(
                   erased, {.h = 1e-3}, [](auto, auto) {}, 0.5),
               InvalidArgument);
}

// y = t² sampled at h = 0.1: every second difference is 2 h² = 0.02, and
// each step takes the larger of its two (both 0.02); the end steps have one.
TEST(MoreauAllowance, TheLocalErrorOfAStepIsTheLargerOfItsSecondDifferences) {
  MoreauStepWindow w{.dim = 1, .steps = 3, .before = 0, .states = {0.0, 0.01, 0.04, 0.09}};
  const auto e = moreau_local_errors(w);
  ASSERT_EQ(e.size(), 3u);
  for (double v : e) EXPECT_NEAR(v, 0.02, 1e-15);
  // y_2 off by 0.005: Δ²y_1 = 0.045 − 0.02 = 0.025, Δ²y_2 = 0.09 − 0.09 +
  // 0.01 = 0.01. Step 0 has Δ²y_1, step 1 both, step 2 Δ²y_2 alone.
  w.states = {0.0, 0.01, 0.045, 0.09};
  const auto d = moreau_local_errors(w);
  EXPECT_NEAR(d[0], 0.025, 1e-15);
  EXPECT_NEAR(d[1], 0.025, 1e-15);
  EXPECT_NEAR(d[2], 0.01, 1e-15);
  // One step with nothing before or after: no second difference.
  EXPECT_TRUE(moreau_local_errors({.dim = 1, .steps = 1, .before = 0, .states = {0.0, 1.0}}).empty());
}

// Event-driven data at a loose tolerance: Vbar (27) along (23) (Prop. 2)
// with rtol 1e-6, atol 1e-8, from states other than the paper's. With the
// local error test's allowance the check holds; Vbar_inf (37) along the
// Stribeck limit automaton (23)+(36) rises while sticking with |phi| in
// (Finf, Fs) (Section 6.1) and still fails with the same allowance.
TEST(IntegrationErrorAllowance, HoldsAlongTheCoulombAutomatonAndFailsAlongTheStribeckLimit) {
  const SimulationOptions o{.priority = Priority::model, .rtol = 1e-6, .atol = 1e-8, .max_step = 1e-2};
  for (bool limit : {false, true}) {
    hm::HdeltaCoulomb m;
    m.slip_friction_is_Finf = limit;
    const hv::Certificate V = hv::certificate_from(hm::HdeltaLyapunov27{m.p, limit}, limit ? "(37)" : "(27)");
    for (const Vec<5>& x0 : {Vec<5>(1.3, 0.4, 0.7, 1.0, 0.0), Vec<5>(-2.2, 1.8, 0.0, 0.0, 0.02)}) {
      const auto arc = simulate(m, x0, Horizon{.t = 20.0}, o).arc;
      const auto allowance = hv::integration_error_allowance(V, o.rtol, o.atol);
      const auto r = hv::check_along_arc(arc, V.V,
                                         {.flow_tolerance = 1e-12,
                                          .jump_tolerance = 1e-12,
                                          .scale = V.V(arc.x(0)),
                                          .flow_allowance = allowance,
                                          .jump_allowance = allowance});
      EXPECT_GT(r.flow.samples, 10);
      if (limit) {
        EXPECT_FALSE(r.holds()) << hv::describe(r.flow);
        EXPECT_GT(r.flow.worst, 1e-6) << hv::describe(r.flow);
      } else {
        EXPECT_TRUE(r.holds()) << hv::describe(r.flow) << "; " << hv::describe(r.jump);
      }
    }
  }
}

// V = x² over a step from x = 1 to 2: max |V'| = 4, w = rtol·2 + atol, n = 1,
// so the allowance is κ · 1 · 4 · (2 rtol + atol).
TEST(IntegrationErrorAllowance, IsTheLocalErrorTestsBoundOnVsIncrement) {
  HybridArc arc(1, {"x"});
  const double x0 = 1.0, x1 = 2.0;
  arc.push_back(0.0, 0, &x0);
  arc.push_back(0.1, 0, &x1);
  const hv::Certificate V{.name = "square",
                          .V = [](std::span<const double> x) { return x[0] * x[0]; },
                          .gradient = [](std::span<const double> x, std::span<double> g) { g[0] = 2.0 * x[0]; }};
  const auto a = hv::integration_error_allowance(V, 1e-3, 1e-6, 10.0);
  EXPECT_NEAR(a(arc, 0), 10.0 * 4.0 * (2e-3 + 1e-6), 1e-15);
  EXPECT_THROW(hv::integration_error_allowance(V, -1.0, 1e-6), InvalidArgument);
  EXPECT_THROW(hv::integration_error_allowance(V, 0.0, 0.0), InvalidArgument);
  EXPECT_THROW(hv::integration_error_allowance(V, 1e-6, std::nan(""), 10.0), InvalidArgument);
  EXPECT_THROW(hv::integration_error_allowance(V, 1e-6, 1e-9, 0.5), InvalidArgument);
}

}  // namespace
