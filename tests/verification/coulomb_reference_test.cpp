// The semi-analytic reference of (17) (PID + Coulomb friction, ψ ≡ 0) in the
// coordinates x = (σ, φ, v) of (16). Expected values come from hand analysis
// of the phases (stated in each test) or from an RK4 integration of the slip
// ODE written here, independent of the library. Default gains: Table 1
// (k_p = 3, k_i = 4, k_d = 6.4, F_s = 1), docs/paper_notes.md "Coordinates and data".
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "hybrid/errors.hpp"
#include "hybrid/verification/coulomb_reference.hpp"

namespace hybrid::verification {
namespace {

using Vec = Eigen::Vector3d;

int direction(FrictionPhase k) {
  return k == FrictionPhase::slip_positive ? 1 : k == FrictionPhase::slip_negative ? -1 : 0;
}

// Slip ODE x' = A x − b0 q F_s of (17) with A written out by rows, not taken
// from the library: σ' = −k_i v, φ' = σ − k_p v, v' = φ − k_d v − q F_s.
Vec slip_rhs(const CoulombPidGains& g, int q, const Vec& x) {
  return {-g.ki * x(2), x(0) - g.kp * x(2), x(1) - g.kd * x(2) - q * g.Fs};
}

Vec rk4_step(const CoulombPidGains& g, int q, const Vec& x, double h) {
  const Vec k1 = slip_rhs(g, q, x);
  const Vec k2 = slip_rhs(g, q, x + 0.5 * h * k1);
  const Vec k3 = slip_rhs(g, q, x + 0.5 * h * k2);
  const Vec k4 = slip_rhs(g, q, x + h * k3);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

double V(const CoulombPidGains& g, const Vec& x) { return coulomb_lyapunov_V(g, x); }

TEST(CoulombReference, PureStickIsAnExactRamp) {
  // x0 = (0.5, 0, 0): v0 = 0 and |φ0| = 0 < F_s, so stick; σ' = 0 and φ' = σ
  // give φ(t) = 0.5 t, which reaches F_s = 1 at t = 2 with σ > 0 pushing
  // outward, so slip in the positive direction follows.
  const CoulombPidGains g;
  const CoulombPidReference r(g, Vec(0.5, 0.0, 0.0), 5.0);
  ASSERT_GE(r.phases().size(), 2u);
  EXPECT_EQ(r.phases()[0].kind, FrictionPhase::stick);
  EXPECT_NEAR(r.phases()[0].t_end, 2.0, 1e-14);
  EXPECT_EQ(r.phases()[1].kind, FrictionPhase::slip_positive);
  EXPECT_TRUE(r.state_at(1.0).isApprox(Vec(0.5, 0.5, 0.0), 1e-15)) << r.state_at(1.0).transpose();
  EXPECT_NEAR((r.state_at(1.0) - Vec(0.5, 0.5, 0.0)).norm(), 0.0, 1e-15);
  // The slip starts on the edge of the stick band: φ = F_s exactly, v = 0.
  EXPECT_EQ(r.phases()[1].x_begin, Vec(0.5, 1.0, 0.0));
}

TEST(CoulombReference, EquilibriumInTheAttractorSticksForever) {
  // x0 = (0, 0.3, 0) ∈ A of (18): σ = 0 stops the ramp φ' = σ, so x is an
  // equilibrium and the solution is a single stick phase.
  const CoulombPidGains g;
  const Vec x0(0.0, 0.3, 0.0);
  const CoulombPidReference r(g, x0, 100.0);
  ASSERT_EQ(r.phases().size(), 1u);
  EXPECT_EQ(r.switch_count(), 0u);
  EXPECT_EQ(r.phases()[0].kind, FrictionPhase::stick);
  EXPECT_EQ(r.phases()[0].t_end, 100.0);
  for (double t : {0.0, 1.0, 37.5, 100.0}) EXPECT_EQ(r.state_at(t), x0) << "t = " << t;
}

TEST(CoulombReference, SlipPhaseMatchesRk4OfTheAffineOde) {
  // x0 = (2, 0, 0): v0 = 0, |φ0| = 0 ≤ F_s, σ0 = 2 > 0, so stick for
  // (F_s − 0)/2 = 0.5, then slip q = +1 from (2, 1, 0). RK4 with h = 1e-4
  // has a global error ~ T h⁴ |λ|⁵ / 120 ≈ 3e-14 here (|λ|max ≈ 6.01, docs/paper_notes.md).
  const CoulombPidGains g;
  const CoulombPidReference r(g, Vec(2.0, 0.0, 0.0), 20.0);
  ASSERT_GE(r.phases().size(), 3u);
  ASSERT_EQ(r.phases()[0].kind, FrictionPhase::stick);
  EXPECT_NEAR(r.phases()[0].t_end, 0.5, 1e-15);
  const ReferencePhase& slip = r.phases()[1];
  ASSERT_EQ(slip.kind, FrictionPhase::slip_positive);
  EXPECT_EQ(slip.x_begin, Vec(2.0, 1.0, 0.0));

  const double h = 1e-4;
  Vec x = slip.x_begin;
  double t = slip.t_begin;
  double worst = 0.0;
  for (long k = 1;; ++k) {
    const double next = slip.t_begin + k * h;
    if (next >= slip.t_end) break;
    x = rk4_step(g, 1, x, next - t);
    t = next;
    worst = std::max(worst, (x - r.state_in_phase(1, t)).norm());
  }
  EXPECT_LT(worst, 1e-10);
  // The last partial RK4 step lands on the computed slip end: v there is the
  // RK4 value, independent of the library's root finder.
  x = rk4_step(g, 1, x, slip.t_end - t);
  EXPECT_LT(std::abs(x(2)), 1e-12) << "RK4 v at the slip end";
  EXPECT_LT(std::abs(r.state_in_phase(1, slip.t_end)(2)), 1e-12);
  // v > 0 just before the end, by RK4 and by the closed form.
  Vec y = slip.x_begin;
  const double t_before = slip.t_end - 1e-6;
  const long n = static_cast<long>(std::ceil((t_before - slip.t_begin) / h));
  for (long k = 0; k < n; ++k) y = rk4_step(g, 1, y, (t_before - slip.t_begin) / n);
  EXPECT_GT(y(2), 0.0);
  EXPECT_GT(r.state_at(t_before)(2), 0.0);
  EXPECT_GT(r.state_at(slip.t_end - 1e-9)(2), 0.0);
}

TEST(CoulombReference, WholeSolutionKeepsTheInvariantsOfSection4) {
  // Along the solution from (2, 0, 0) on [0, 20]: continuity of x (a
  // solution of (17) is absolutely continuous), (20a) in stick, q v > 0 in
  // slip, decrease of |x|_A of (19) (Theorem 1), and V of (25) non-increasing
  // (Proposition 1: V(t2) − V(t1) ≤ −c ∫ v², so V never rises).
  const CoulombPidGains g;
  const double T = 20.0;
  const Vec x0(2.0, 0.0, 0.0);
  const CoulombPidReference r(g, x0, T);
  const auto& ph = r.phases();
  ASSERT_GE(ph.size(), 3u);
  EXPECT_EQ(ph.front().t_begin, 0.0);
  EXPECT_EQ(ph.back().t_end, T);
  double V_prev = V(g, x0);
  for (std::size_t k = 0; k < ph.size(); ++k) {
    const ReferencePhase& p = ph[k];
    SCOPED_TRACE("phase " + std::to_string(k));
    EXPECT_GT(p.t_end, p.t_begin);
    if (k + 1 < ph.size()) {
      EXPECT_EQ(ph[k + 1].t_begin, p.t_end);
      EXPECT_NE(ph[k + 1].kind, p.kind);
      const Vec left = r.state_in_phase(k, p.t_end);
      EXPECT_LT((left - ph[k + 1].x_begin).norm(), 1e-12) << "jump in x at t = " << p.t_end;
    }
    const int q = direction(p.kind);
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      // i = n exactly at t_end: t_begin + (t_end − t_begin) may round past it.
      const double t = i == n ? p.t_end : p.t_begin + (p.t_end - p.t_begin) * i / n;
      const Vec x = r.state_in_phase(k, t);
      if (q == 0) {
        EXPECT_EQ(x(2), 0.0);
        EXPECT_LE(std::abs(x(1)), g.Fs + 1e-12) << "t = " << t;
      } else if (i > 0 && i < n) {
        EXPECT_GT(q * x(2), 0.0) << "t = " << t;
      }
      // Interior samples and the boundaries: V evaluated with Sign(0) at the
      // boundaries where v = 0 (lower semicontinuity: V may drop there).
      const double Vx = V(g, (i == n && k + 1 < ph.size()) ? ph[k + 1].x_begin : x);
      EXPECT_LE(Vx, V_prev * (1.0 + 1e-12) + 1e-300) << "V rises at t = " << t;
      V_prev = Vx;
    }
  }
  EXPECT_LT(coulomb_distance_sq(g, r.state_at(T)), coulomb_distance_sq(g, x0));
  EXPECT_LT(coulomb_distance_sq(g, r.state_at(T)), 0.1 * coulomb_distance_sq(g, x0));
}

TEST(CoulombReference, ValidateNamesTheFailingInequality) {
  // Assumption 1 is the Routh–Hurwitz condition for det(sI − A) =
  // s³ + k_d s² + k_p s + k_i; k_d = 0.5 gives k_p k_d = 1.5 < k_i = 4.
  auto message = [](CoulombPidGains g) -> std::string {
    try {
      g.validate();
    } catch (const InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  CoulombPidGains g;
  EXPECT_EQ(message(g), "");
  g.kd = 0.5;
  EXPECT_NE(message(g).find("kp kd > ki"), std::string::npos) << message(g);
  EXPECT_THROW(CoulombPidReference(g, Vec(1, 0, 0), 1.0), InvalidArgument);
  EXPECT_NE(message({.kp = -1}).find("kp > 0"), std::string::npos);
  EXPECT_NE(message({.ki = 0}).find("ki > 0"), std::string::npos);
  EXPECT_NE(message({.Fs = 0}).find("Fs > 0"), std::string::npos);
  EXPECT_NE(message({.kp = std::nan("")}).find("kp > 0"), std::string::npos);
}

TEST(CoulombReference, VelocityReversalWithoutStick) {
  // x0 = (0, 0, 10). During the first slip (q = +1, v > 0): σ' = −k_i v < 0
  // so σ < 0, and φ' = σ − k_p v < 0, so at the end φ < −k_p ∫v dt: φ is
  // pulled below −F_s as soon as the mass travels more than F_s / k_p = 1/3.
  // With v0 = 10 it travels well over that (v decays at rate ≈ k_d, ∫v ≈
  // v0 / k_d ≈ 1.6), so the slip ends with φ < −F_s and, by the rule of (22),
  // slips at once with q = −1 (x ∈ S_{−1}).
  const CoulombPidGains g;
  const CoulombPidReference r(g, Vec(0.0, 0.0, 10.0), 5.0);
  const auto& ph = r.phases();
  ASSERT_GE(ph.size(), 2u);
  EXPECT_EQ(ph[0].kind, FrictionPhase::slip_positive);
  EXPECT_EQ(ph[1].kind, FrictionPhase::slip_negative);
  const Vec xr = ph[1].x_begin;
  EXPECT_EQ(xr(2), 0.0);
  EXPECT_LT(xr(1), -g.Fs);
  EXPECT_LT(xr(1), (g.kp / g.ki) * xr(0));  // φ_end < −k_p ∫v = (k_p/k_i) σ_end
  EXPECT_GT(r.state_at(ph[1].t_begin - 1e-9)(2), 0.0);
  EXPECT_LT(r.state_at(ph[1].t_begin + 1e-9)(2), 0.0);
  EXPECT_TRUE(std::isnan(r.stick_multiplier_at(ph[1].t_begin)));
}

TEST(CoulombReference, RestRulesOnTheEdgeOfTheStickBand) {
  // At v = 0 and |φ| = F_s the next phase depends on σ (S_{±1} of (22)):
  // φ' = σ pushing outward slips at once, inward or zero sticks. No phase
  // may have zero length.
  const CoulombPidGains g;
  struct Case {
    Vec x0;
    FrictionPhase first;
    double first_end;  // hand value; for slips just "> 0"
  };
  const std::array<Case, 6> cases{{
      {Vec(1.0, 1.0, 0.0), FrictionPhase::slip_positive, -1.0},    // outward: q v'' = σ > 0
      {Vec(-1.0, -1.0, 0.0), FrictionPhase::slip_negative, -1.0},  // outward
      {Vec(-1.0, 1.0, 0.0), FrictionPhase::stick, 2.0},            // inward: φ = 1 − t hits −1 at 2
      {Vec(0.5, -1.0, 0.0), FrictionPhase::stick, 4.0},            // inward: φ = −1 + t/2 hits 1 at 4
      {Vec(0.0, 1.0, 0.0), FrictionPhase::stick, 10.0},            // equilibrium on the edge of A
      {Vec(0.0, 1.5, 0.0), FrictionPhase::slip_positive, -1.0},    // |φ| > F_s: slip at once
  }};
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "x0 = " << c.x0.transpose());
    const CoulombPidReference r(g, c.x0, 10.0);
    EXPECT_EQ(r.phases()[0].kind, c.first);
    if (c.first_end > 0) {
      EXPECT_NEAR(r.phases()[0].t_end, c.first_end, 1e-15);
    }
    for (const auto& p : r.phases()) EXPECT_GT(p.t_end - p.t_begin, 1e-3);
  }
  // The inward stick is followed by a slip in the direction of σ.
  EXPECT_EQ(CoulombPidReference(g, Vec(-1.0, 1.0, 0.0), 10.0).phases()[1].kind, FrictionPhase::slip_negative);
}

TEST(CoulombReference, SlipsAfterStickAllLastTheSameTime) {
  // A slip that leaves stick starts at (σ, q F_s, 0), so x − x* = (σ, 0, 0)
  // and v(t) = σ (e^{At} e1)_3: its first zero does not depend on σ (nor on
  // q), and the end state is linear in σ. From (2, 0, 0) every slip phase
  // after a stick must have the same length and σ must shrink by the same
  // factor per slip (a hand consequence of homogeneity, not of the scan).
  const CoulombPidGains g;
  const CoulombPidReference r(g, Vec(2.0, 0.0, 0.0), 60.0);
  const auto& ph = r.phases();
  double first = -1.0, ratio = 0.0;
  int slips = 0;
  for (std::size_t k = 1; k + 1 < ph.size(); ++k) {
    if (ph[k].kind == FrictionPhase::stick) continue;
    ASSERT_EQ(ph[k - 1].kind, FrictionPhase::stick);
    const double len = ph[k].t_end - ph[k].t_begin;
    const double rho = ph[k + 1].x_begin(0) / ph[k].x_begin(0);
    if (first < 0) {
      first = len;
      ratio = rho;
    }
    EXPECT_NEAR(len, first, 1e-12 * first) << "slip " << k;
    EXPECT_NEAR(rho, ratio, 1e-12) << "slip " << k;
    ++slips;
  }
  EXPECT_GE(slips, 3);
  EXPECT_LT(ratio, 0.0);   // σ changes sign: the mass overshoots
  EXPECT_GT(ratio, -1.0);  // and |σ| shrinks (Theorem 1)
}

TEST(CoulombReference, FindsSlipsShorterThanTheScanStep) {
  // Taylor expansion at t = 0 of a slip, with v' = φ − k_d v − q F_s and
  // v'' ≈ σ − k_p v − k_d v' (hand values below), checked with RK4.
  const CoulombPidGains g;
  {
    // (−100, 1.0001, 0): φ > F_s, so slip q = +1 at once with v'(0) = 1e-4
    // and v''(0) = σ = −100: v ≈ 1e-4 t − 50 t², zero at t ≈ 2e-6, far
    // inside the first scan step (1e-3). Then φ ≈ 0.9999, so stick.
    const CoulombPidReference r(g, Vec(-100.0, 1.0001, 0.0), 0.01);
    ASSERT_GE(r.phases().size(), 2u);
    EXPECT_EQ(r.phases()[0].kind, FrictionPhase::slip_positive);
    EXPECT_NEAR(r.phases()[0].t_end, 2e-6, 1e-10);
    EXPECT_EQ(r.phases()[1].kind, FrictionPhase::stick);
  }
  {
    // (2, 0.999 + 6.4e-7, 1e-7): v(0) = 1e-7, v'(0) = −1e-3, v''(0) = 2 −
    // k_p 1e-7 + k_d 1e-3 = b ≈ 2.0064, so v ≈ 1e-7 − 1e-3 t + (b/2) t² dips
    // below 0 on about (1.13e-4, 8.9e-4) and is positive again at t = 1e-3:
    // both samples of the first scan step are positive, only the dip check
    // finds the first zero, the smaller root of the quadratic (the cubic
    // term v''' t³/6 ≈ −13 t³/6 shifts it by ~4e-9).
    const Vec x0(2.0, 0.999 + 6.4e-7, 1e-7);
    const CoulombPidReference r(g, x0, 0.01);
    ASSERT_GE(r.phases().size(), 2u);
    const ReferencePhase& slip = r.phases()[0];
    EXPECT_EQ(slip.kind, FrictionPhase::slip_positive);
    const double b = 2.0 - g.kp * 1e-7 + g.kd * 1e-3;
    EXPECT_NEAR(slip.t_end, (1e-3 - std::sqrt(1e-6 - 2.0 * b * 1e-7)) / b, 2e-8);
    EXPECT_EQ(r.phases()[1].kind, FrictionPhase::stick);
    Vec x = x0;
    for (int k = 0; k < 1000; ++k) x = rk4_step(g, 1, x, slip.t_end / 1000);
    EXPECT_LT(std::abs(x(2)), 1e-15) << "RK4 v at the computed slip end";
    x = x0;
    for (int k = 0; k < 1000; ++k) x = rk4_step(g, 1, x, 1e-6);
    EXPECT_GT(x(2), 0.0) << "v(1e-3) > 0: a sign-only scan would miss this zero";
  }
}

TEST(CoulombReference, StickMultiplierIsMinusPhi) {
  // In stick, v' = φ − k_d·0 + λ = 0 needs λ = −φ ∈ [−F_s, F_s]; slip has no
  // multiplier. From (0.5, 0, 0): φ(t) = 0.5 t on [0, 2].
  const CoulombPidGains g;
  const CoulombPidReference r(g, Vec(0.5, 0.0, 0.0), 3.0);
  EXPECT_EQ(r.stick_multiplier_at(0.0), -0.0);
  EXPECT_EQ(r.stick_multiplier_at(1.5), -0.75);
  EXPECT_TRUE(std::isnan(r.stick_multiplier_at(2.5)));
}

TEST(CoulombReference, RejectsTimesAndInputsOutOfRange) {
  const CoulombPidGains g;
  const CoulombPidReference r(g, Vec(0.5, 0.0, 0.0), 3.0);
  EXPECT_THROW(r.state_at(-1e-12), InvalidArgument);
  EXPECT_THROW(r.state_at(3.0 + 1e-12), InvalidArgument);
  EXPECT_THROW(r.stick_multiplier_at(std::nan("")), InvalidArgument);
  EXPECT_THROW(r.state_in_phase(0, 2.5), InvalidArgument);
  EXPECT_THROW(r.state_in_phase(9, 0.0), InvalidArgument);
  EXPECT_THROW(CoulombPidReference(g, Vec(0, std::nan(""), 0), 1.0), InvalidArgument);
  EXPECT_THROW(CoulombPidReference(g, Vec(0, 0, 0), -1.0), InvalidArgument);
  // t_end = 0 is a valid, one-point window.
  const CoulombPidReference z(g, Vec(0.0, 0.0, 1.0), 0.0);
  ASSERT_EQ(z.phases().size(), 1u);
  EXPECT_EQ(z.state_at(0.0), Vec(0.0, 0.0, 1.0));
}

}  // namespace
}  // namespace hybrid::verification
