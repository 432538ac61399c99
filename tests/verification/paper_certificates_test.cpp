// The paper's Lyapunov certificates (models/paper_certificates.hpp) checked
// numerically with lyapunov_check.hpp on seeded samples (1e5 per set) of the
// flow and jump sets of the automata, and along simulated solutions.
//
// Gains: Table 1 (k_p, k_i, k_d) = (3, 4, 6.4), F_s = 1, F_∞ = 1/3, δ = 0.01,
// so c = 2(k_p k_d − k_i) = 30.4. Samples: σ, φ (φ̂), v uniform in [−5, 5],
// τ in [0, 2δ]; the equalities of thin sets (v = 0, q = 0, σ = 0) and the
// discrete components (q, a, b) are set by projectors.
//
// Tolerances:
//  - identities (28a), (35a) on slip: relative 1e-10, i.e. the violation is
//    divided by 1 + Σ|∂_iV f_i| + |W| (the terms that cancel); rounding of a
//    handful of products of O(10²) numbers is ~1e-15 of that, 1e-10 leaves
//    room and still catches any wrong coefficient (those give O(1)).
//  - inequalities (Prop. 4 (ii), jumps): 1e-12 relative (rounding only;
//    a jump's V(g) − V(x) is divided by 1 + |V(x)|).
//  - along solutions: stated at each test (integration error of the scheme).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <tuple>

#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/paper_certificates.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybrid/verification/state_samplers.hpp"

namespace hybrid {
namespace {

using namespace models;
using namespace verification;

// c ∈ {values} with a run-time index (automaton_sets::one_of takes an index
// checked against the automaton's dimension at compile time).
StateSet one_of(int i, std::initializer_list<double> values) {
  StateSet s = nowhere();
  for (double v : values) s = s || equal_to(i, v);
  return s;
}

constexpr long kSamples = 100000;
constexpr double kIdentity = 1e-10;  // relative, see above
constexpr double kRounding = 1e-12;  // relative, see above

const FrictionPidParameters kTable1{};
// Event-driven runs of the automata: their own priority rule, rtol 1e-10,
// and max_step 2e-3 as in representation_test.cpp. (Without max_step,
// hdelta-coulomb from (0.5, 0.2, 0.8, 1, 2δ) ends at t = 10.64 with
// left_C_and_D in the interior of C_stick, after a slip-to-stick event
// located at v = −1e-9: an engine issue, reported; max_step avoids it.)
const SimulationOptions kEventDriven{.priority = Priority::model, .rtol = 1e-10, .max_step = 2e-3};
const double kC = dissipation_rate(kTable1);  // 30.4

// Box: the listed components in [−5, 5], τ in [0, 2δ], the rest 0 (set by
// projectors).
Box box(int dim, std::initializer_list<int> continuous, int tau) {
  Box b{std::vector<double>(dim, 0.0), std::vector<double>(dim, 0.0)};
  for (int i : continuous) {
    b.lo[i] = -5.0;
    b.hi[i] = 5.0;
  }
  if (tau >= 0) b.hi[tau] = 2.0 * kTable1.delta;
  return b;
}

// The box with component i in [lo, hi]: used where the set lies in that
// slab anyway (|φ| ≤ F_s in stick, τ ≥ δ in D₁), so box ∩ set is unchanged
// and fewer candidates are rejected.
Box narrow(Box b, int i, double lo, double hi) {
  b.lo[i] = lo;
  b.hi[i] = hi;
  return b;
}

StateSamples sample(const StateSet& set, const Box& b, std::uint64_t seed, const Projector& projector = {}) {
  return sample_in_set(set, b, {.count = kSamples, .seed = seed}, projector);
}

StateFunction dissipation(int v) {
  return [v](std::span<const double> x) { return kC * x[v] * x[v]; };
}

FlowCheckOptions identity(int v) { return {.tolerance = kIdentity, .rate = dissipation(v), .relative = true}; }

void print(const CheckReport& r) { std::cout << "    " << describe(r) << "\n"; }

void expect_identity(const CheckReport& r) {
  print(r);
  EXPECT_TRUE(r.holds) << describe(r);
  EXPECT_GE(r.least, -kIdentity) << describe(r);
  EXPECT_EQ(r.samples, kSamples);
}

void expect_holds(const CheckReport& r) {
  print(r);
  EXPECT_TRUE(r.holds) << describe(r);
  EXPECT_EQ(r.samples, kSamples);
}

// ---------------------------------------------------------------------------
// Checked identity (docs/paper_notes.md) behind every flow identity below.

TEST(LyapunovPaper, RiccatiIdentityOfP) {
  // AᵀP + PA = −c e₃e₃ᵀ for P of (25b); with k_d/k_p (another reading of
  // the k_l of (27)) in place of k_d/k_i it fails: k_l is k_i.
  const Eigen::Matrix3d A = kTable1.A(), P = lyapunov_P(kTable1);
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected(2, 2) = -kC;
  EXPECT_LE((A.transpose() * P + P * A - expected).norm(), 1e-13);
  Eigen::Matrix3d other = P;
  other(0, 0) = kTable1.kd / kTable1.kp;
  EXPECT_GT((A.transpose() * other + other * A - expected).norm(), 0.1);
}

// The analytic gradients of paper_certificates.hpp against central
// differences of their V, in the continuous components (σ, φ, v): the flow
// checks below trust them. Tolerance 1e-5 relative: rounding of V/h is
// ~1e-8, and dz² is only C¹ (at |φ| = F the difference quotient is off by
// O(h) = 1e-6).
TEST(LyapunovPaper, GradientsMatchFiniteDifferences) {
  const Box b3 = box(3, {0, 1, 2}, -1);
  const auto pid = sample(everywhere(), b3, 91);  // v ≠ 0 almost surely: V (25) is smooth there
  expect_holds(check_gradient(certificate_from(PidLyapunov25{kTable1}, "V (25)"), pid, {0, 1, 2}, 1e-5));
  const HdeltaCoulomb h23;
  const Box b5 = box(5, {0, 1, 2}, 4);
  const auto c23 = sample(h23.flow_set() && one_of(3, {-1, 1}), b5, 92, all_of({choose(3, {-1, 1}), fold(2, {3})}));
  const auto s23 = sample(h23.flow_set() && equal_to(3, 0), narrow(b5, 1, -1, 1), 93, all_of({fix(3, 0), fix(2, 0)}));
  for (bool inf : {false, true}) {
    const Certificate V = certificate_from(HdeltaLyapunov27{kTable1, inf}, inf ? "(37)" : "(27)");
    expect_holds(check_gradient(V, c23, {0, 1, 2}, 1e-5));
    expect_holds(check_gradient(V, s23, {0, 1, 2}, 1e-5));
  }
  const HdeltaResetCoulombShifted h33;
  const auto c33 = sample(h33.flow_set(), box(6, {0, 1, 2}, 4), 94, all_of({choose(3, {-1, 1}), choose(5, {-1, 1})}));
  expect_holds(check_gradient(certificate_from(ShiftedLyapunov35{kTable1}, "(35)"), c33, {0, 1, 2}, 1e-5));
  const HdeltaResetStribeck h44;
  const Box b6 = box(6, {0, 1, 2}, 5);
  const auto c44 =
      sample(h44.flow_set(), b6, 95,
             all_of({choose(4, {-1, 1}), choose(3, {-1, 1}), fold(2, {4}), fold(0, {3, 4}), fold(1, {3, 4})}));
  const auto s44 = sample(h44.flow_set() && equal_to(4, 0), narrow(b6, 1, -1, 1), 96,
                          all_of({fix(4, 0), fix(2, 0), choose(3, {-1, 1}), fold(0, {1})}));
  for (const auto* c : {&c44, &s44}) {
    expect_holds(check_gradient(certificate_from(ResetStribeckLyapunov47{kTable1}, "(47)"), *c, {0, 1, 2}, 1e-5));
  }
}

// ---------------------------------------------------------------------------
// 2. (27) on hdelta-coulomb (23): Proposition 2 (ii), (iii).

// The components of (23) by their short names, for the tests of (27) and (37).
namespace hdelta_coulomb_components {
enum {
  s = HdeltaCoulomb::sigma,
  ph = HdeltaCoulomb::phi,
  v = HdeltaCoulomb::v,
  q = HdeltaCoulomb::q,
  tau = HdeltaCoulomb::tau
};
}  // namespace hdelta_coulomb_components

TEST(LyapunovPaper, Vbar27OnHdeltaCoulomb) {
  const HdeltaCoulomb m;
  const auto e = erase(m);
  using namespace hdelta_coulomb_components;
  const Certificate V = certificate_from(HdeltaLyapunov27{m.p}, "Vbar (27)");
  const Box b = box(5, {s, ph, v}, tau);
  std::cout << "  (27) on hdelta-coulomb:\n";
  // (28a): ⟨∇V̄, f̄⟩ = −c v̄² on C_slip and on C_stick (where both sides are 0).
  const auto slip = sample(m.flow_set() && one_of(q, {-1, 1}), b, 21, all_of({choose(q, {-1, 1}), fold(v, {q})}));
  expect_identity(check_flow(e, V, slip, identity(v)));
  const auto stick =
      sample(m.flow_set() && equal_to(q, 0), narrow(b, ph, -m.p.Fs, m.p.Fs), 22, all_of({fix(q, 0), fix(v, 0)}));
  expect_identity(check_flow(e, V, stick, identity(v)));
  // (28b) on D₁, D₋₁, D₀ separately (g₁, g₋₁: V̄ unchanged; g₀: dz(φ)² ≤ (φ − q F_s)²).
  const JumpCheckOptions jump{.tolerance = kRounding, .relative = true};
  const Box late = narrow(b, tau, m.p.delta, 2 * m.p.delta);  // D₁, D₋₁ ask τ ∈ [δ, 2δ]
  const auto d1 = sample(m.jump_set() && equal_to(q, 0) && at_least(ph, m.p.Fs), narrow(late, ph, m.p.Fs, 5), 23,
                         all_of({fix(q, 0), fix(v, 0)}));
  const auto dm1 = sample(m.jump_set() && equal_to(q, 0) && at_most(ph, -m.p.Fs), narrow(late, ph, -5, -m.p.Fs), 24,
                          all_of({fix(q, 0), fix(v, 0)}));
  const auto d0 = sample(m.jump_set() && one_of(q, {-1, 1}), b, 25, all_of({choose(q, {-1, 1}), fix(v, 0)}));
  for (const auto* d : {&d1, &dm1, &d0}) expect_holds(check_jump(e, V, *d, jump));
  // Positivity (Prop. 2 (i)): V̄ ≥ c₁|x̄|²_Ā with c₁ = min(λ_min(M), 1) = 1
  // (λ_min(M) = 1.079); c₁ = 1.01 fails (the φ direction has coefficient 1).
  const HdeltaLyapunov27 cert{m.p};
  const StateFunction dist = [cert](std::span<const double> x) {
    return cert.distance_to_attractor(Eigen::Map<const Vec<5>>(x.data()));
  };
  for (const auto* c : {&slip, &stick, &d1, &d0}) EXPECT_TRUE(check_positivity(V, *c, dist, 1.0, 1e-12).holds);
  EXPECT_FALSE(check_positivity(V, slip, dist, 1.01, 1e-12).holds);
}

TEST(LyapunovPaper, Vbar27OnStatesVisitedByHdeltaCoulomb) {
  // The same identity on the states an event-driven solution visits (the
  // samples sit within the engine's set tolerance 1e-9 of C).
  const HdeltaCoulomb m;
  const auto e = erase(m);
  std::vector<HybridArc> arcs;
  for (const Vec<5>& x0 :
       {Vec<5>{2, 0, 0, 0, 0.02}, Vec<5>{0.5, 0.2, 0.8, 1, 0.02}, Vec<5>{-0.5, -1.2, -0.3, -1, 0.02}}) {
    auto sim = simulate(m, x0, Horizon{.t = 20, .j = 1000}, kEventDriven);
    ASSERT_EQ(sim.cause, TerminationCause::t_reached) << sim.message;
    arcs.push_back(std::move(sim.arc));
  }
  const Certificate V = certificate_from(HdeltaLyapunov27{m.p}, "Vbar (27)");
  const auto visited = samples_from_arcs(arcs, m.flow_set());
  ASSERT_GT(visited.size(), 1000u);
  const auto r = check_flow(e, V, visited, identity(HdeltaCoulomb::v));
  print(r);
  EXPECT_TRUE(r.holds) << describe(r);
  EXPECT_GE(r.least, -kIdentity);
}

// ---------------------------------------------------------------------------
// 3. (35) on hdelta-reset-coulomb-shifted (33).

TEST(LyapunovPaper, Vhat35OnHdeltaResetCoulombShifted) {
  const HdeltaResetCoulombShifted m;  // α = 1 (Table 1)
  const auto e = erase(m);
  using M = HdeltaResetCoulombShifted;
  enum { s = M::sigma, ph = M::phihat, v = M::v, q = M::q, tau = M::tau, a = M::a };
  const Certificate V = certificate_from(ShiftedLyapunov35{m.p}, "Vhat (35)");
  const Box b = box(6, {s, ph, v}, tau);
  std::cout << "  (35) on hdelta-reset-coulomb-shifted:\n";
  // (35a) on Ĉ_slip: f̂ = A x̂ on (σ̂, φ̂, v̂), so ⟨∇V̂, f̂⟩ = −c v̂² exactly.
  const auto slip =
      sample(m.flow_set() && one_of(q, {-1, 1}), b, 31, all_of({choose(q, {-1, 1}), choose(a, {-1, 1}), fold(v, {q})}));
  expect_identity(check_flow(e, V, slip, identity(v)));
  // (35a) on Ĉ_stick does NOT hold as printed: there f̂ = (0, σ̂, 0, 0, ·, 0),
  // so ⟨∇V̂, f̂⟩ = 2 σ̂ φ̂, which Ĉ_stick = {q̂ = 0, v̂ = 0, â φ̂ ≤ 0} leaves
  // sign-indefinite (σ̂ is free). The check finds it: the counterexample
  // has σ̂ φ̂ > 0, and the worst is max 2σ̂φ̂ ≈ 2·5·5 = 50 over the box.
  const Projector stick_proj = all_of({fix(q, 0), fix(v, 0), choose(a, {-1, 1})});
  const auto stick = sample(m.flow_set() && equal_to(q, 0), b, 32, stick_proj);
  const auto fails = check_flow(e, V, stick, {.tolerance = kIdentity, .rate = dissipation(v)});
  print(fails);
  EXPECT_FALSE(fails.holds);
  EXPECT_GT(fails.counterexample[s] * fails.counterexample[ph], 0.0);
  EXPECT_GT(fails.worst, 0.95 * 50);
  EXPECT_NEAR(fails.worst, 2 * fails.counterexample[s] * fails.counterexample[ph], 1e-12 * 50);
  // The derivation is confirmed: ⟨∇V̂, f̂⟩ − 2σ̂φ̂ = 0 on Ĉ_stick.
  const auto derived = check_flow(
      e, V, stick,
      {.tolerance = kIdentity, .rate = [](std::span<const double> x) { return -2 * x[s] * x[ph]; }, .relative = true});
  expect_identity(derived);
  // It holds (as ≤ −c v̂² = 0) on the part of Ĉ_stick the solutions of
  // Conjecture 1 visit, â σ̂ ≥ 0 (after an overshoot σ̂ has the sign of â,
  // which the reset g₀ just toggled): there â φ̂ ≤ 0 gives σ̂ φ̂ ≤ 0.
  const StateSet overshoot = StateSet::atom("a sigma >= 0", [](const double* x) { return x[a] * x[s]; });
  const auto stick_ok = sample(m.flow_set() && equal_to(q, 0) && overshoot, b, 33, stick_proj);
  expect_holds(check_flow(e, V, stick_ok, {.tolerance = kRounding, .rate = dissipation(v), .relative = true}));
  // (35b) on D̂₁ = D̂₋₁ (ĝ₁, ĝ₋₁ change q̂, τ̂ only) and D̂₀ (ĝ₀ with α = 1:
  // φ̂⁺ = −φ̂, and P has no φ̂ cross terms): V̂ unchanged, worst = 0 exactly.
  const JumpCheckOptions jump{.tolerance = 0.0, .relative = true};
  const auto d1 = sample(m.jump_set() && equal_to(q, 0), narrow(b, tau, m.p.delta, 2 * m.p.delta), 34, stick_proj);
  const auto d0 =
      sample(m.jump_set() && one_of(q, {-1, 1}), b, 35, all_of({choose(q, {-1, 1}), fix(v, 0), choose(a, {-1, 1})}));
  for (const auto* d : {&d1, &d0}) {
    const auto r = check_jump(e, V, *d, jump);
    expect_holds(r);
    EXPECT_EQ(r.worst, 0.0);
  }
  // Positivity: V̂ ≥ |(σ̂, φ̂, v̂)|² (λ_min(P) = 1).
  const ShiftedLyapunov35 cert{m.p};
  const StateFunction dist = [cert](std::span<const double> x) {
    return cert.distance_to_attractor(Eigen::Map<const Vec<6>>(x.data()));
  };
  EXPECT_TRUE(check_positivity(V, slip, dist, 1.0, 1e-12).holds);
  // With α < 1, (35b) fails on D̂₀ (the paper restricts (35b) to α = 1):
  // |φ̂⁺| = (1 − α) F_s + α|φ̂| > |φ̂| when |φ̂| < F_s.
  HdeltaResetCoulombShifted half = m;
  half.p.alpha = 0.5;
  const auto eh = erase(half);
  const auto r = check_jump(eh, V, d0, jump);
  print(r);
  EXPECT_FALSE(r.holds);
  EXPECT_LT(std::abs(r.counterexample[ph]), half.p.Fs);
}

// ---------------------------------------------------------------------------
// 4. (37) on hdelta-stribeck-limit ((23) with the flow (36)).

TEST(LyapunovPaper, Vbar37FailsOnlyInTheStickBandOfHdeltaStribeckLimit) {
  HdeltaCoulomb m;
  m.slip_friction_is_Finf = true;
  const auto e = erase(m);
  using namespace hdelta_coulomb_components;
  const double Finf = m.p.Finf, Fs = m.p.Fs;
  const Certificate V = certificate_from(HdeltaLyapunov27{m.p, true}, "Vbar_inf (37)");
  const Box b = box(5, {s, ph, v}, tau);
  std::cout << "  (37) on hdelta-stribeck-limit:\n";
  // Slip: (36) is A x̄ on (σ, φ − q F_∞, v): the identity (28a) holds.
  const auto slip = sample(m.flow_set() && one_of(q, {-1, 1}), b, 41, all_of({choose(q, {-1, 1}), fold(v, {q})}));
  expect_identity(check_flow(e, V, slip, identity(v)));
  // Stick with |φ| ≤ F_∞: dz_{F_∞}(φ) = 0, ⟨∇V̄∞, f̄⟩ = 0 = −c v̄².
  const Projector stick = all_of({fix(q, 0), fix(v, 0)});
  const StateSet inner =
      StateSet::atom("Finf - |phi| >= 0", [Finf](const double* x) { return Finf - std::abs(x[ph]); });
  const StateSet band = StateSet::atom("|phi| - Finf >= 0", [Finf](const double* x) { return std::abs(x[ph]) - Finf; });
  const Box stick_box = narrow(b, ph, -Fs, Fs);  // C_stick has |φ| ≤ F_s
  expect_identity(check_flow(e, V, sample(m.flow_set() && equal_to(q, 0) && inner, stick_box, 42, stick), identity(v)));
  // Stick with F_∞ < |φ| ≤ F_s: ⟨∇V̄∞, f̄⟩ = 2 dz_{F_∞}(φ) sign(φ) σ, positive
  // when σ pushes |φ| up (the energy injection of Fig. 19): the check FAILS,
  // with its counterexample in the band, σφ > 0, and worst ≈ max
  // 2(|φ| − F_∞)|σ| = 2 (2/3) 5 = 6.67.
  const auto in_band = sample(m.flow_set() && equal_to(q, 0) && band, stick_box, 43, stick);
  const auto r = check_flow(e, V, in_band, {.tolerance = kIdentity, .rate = dissipation(v), .relative = true});
  print(r);
  const auto ra = check_flow(e, V, in_band, {.tolerance = kIdentity, .rate = dissipation(v)});
  print(ra);
  EXPECT_FALSE(r.holds);
  EXPECT_FALSE(ra.holds);
  for (const auto* rep : {&r, &ra}) {
    const double phi = std::abs(rep->counterexample[ph]);
    EXPECT_GT(phi, Finf);
    EXPECT_LT(phi, Fs);
    EXPECT_GT(rep->counterexample[s] * rep->counterexample[ph], 0.0);
  }
  EXPECT_GT(ra.worst, 0.95 * 2 * (Fs - Finf) * 5);
  EXPECT_LE(ra.worst, 2 * (Fs - Finf) * 5);
  // The jumps of (23) do not increase V̄∞ (g₁, g₋₁ leave it unchanged; g₀
  // needs only q φ ≤ F_s).
  const JumpCheckOptions jump{.tolerance = kRounding, .relative = true};
  expect_holds(check_jump(
      e, V, sample(m.jump_set() && equal_to(q, 0), narrow(b, tau, m.p.delta, 2 * m.p.delta), 44, stick), jump));
  expect_holds(check_jump(
      e, V, sample(m.jump_set() && one_of(q, {-1, 1}), b, 45, all_of({choose(q, {-1, 1}), fix(v, 0)})), jump));
}

// ---------------------------------------------------------------------------
// 5. (47) on hdelta-reset-stribeck (44): Proposition 4.

// The other reading of (47)'s second term, |q|(φ − q F_s)² (without b):
// it contradicts (46) (Āₑ has φ = b q F_s) and, below, (ii).
struct Vbar47WithoutB {
  static constexpr int dim = 6;
  FrictionPidParameters p;
  double value(const Vec<6>& x) const {
    ResetStribeckLyapunov47 w{p};
    const double aq = std::abs(x[4]), bq = x[3] * x[4];
    return w.value(x) - aq * std::pow(x[1] - bq * p.Fs, 2) + aq * std::pow(x[1] - x[4] * p.Fs, 2);
  }
};

TEST(LyapunovPaper, Vbare47OnHdeltaResetStribeck) {
  const HdeltaResetStribeck m;  // ψ of (15) with Table 1's L₂ = 13.1
  const auto e = erase(m);
  using M = HdeltaResetStribeck;
  enum { s = M::sigma, ph = M::phi, v = M::v, bb = M::b, q = M::q, tau = M::tau };
  const Certificate V = certificate_from(ResetStribeckLyapunov47{m.p}, "Vbar_e (47)");
  ASSERT_TRUE(V.generalized_gradient);
  const Box b = box(6, {s, ph, v}, tau);
  std::cout << "  (47) on hdelta-reset-stribeck:\n";
  // (ii): V̄ₑ° ≤ −c v̄² on C̄. In slip (|q| = 1, V̄ₑ smooth there) the
  // derivative is −c v² − 2k_p|v|(F_s − |ψ|) + 2qσ(F_s(1 − b) − |ψ|), every
  // extra term ≤ 0 on Ξ̄ (b q σ ≥ 0); in stick σ' = v' = 0 and dz'(φ) = 0,
  // so V̄ₑ° = 0, at σ = 0 too (both pieces of |σ| meet a zero σ').
  const FlowCheckOptions ineq{.tolerance = kRounding, .rate = dissipation(v), .relative = true};
  // Samplers: Ξ̄'s sign constraints (q v ≥ 0, b q σ ≥ 0, b q φ ≥ 0) by folds,
  // σφ ≥ (k_p/k_i)σ² by rejection; stick boxes |φ| ≤ F_s, and there
  // |σ| ≤ |φ| k_i/k_p ≤ 4/3 with the sign of φ (still the whole set).
  const Projector slip_proj =
      all_of({choose(q, {-1, 1}), choose(bb, {-1, 1}), fold(v, {q}), fold(s, {bb, q}), fold(ph, {bb, q})});
  const auto slip = sample(m.flow_set() && one_of(q, {-1, 1}), b, 51, slip_proj);
  const auto slip_report = check_flow(e, V, slip, ineq);
  expect_holds(slip_report);
  EXPECT_NE(slip_report.what.find("Clarke"), std::string::npos);
  const double smax = m.p.Fs / m.kpki();
  const Box stick_box = narrow(narrow(b, ph, -m.p.Fs, m.p.Fs), s, -smax, smax);
  const auto stick = sample(m.flow_set() && equal_to(q, 0), stick_box, 52,
                            all_of({fix(q, 0), fix(v, 0), choose(bb, {-1, 1}), fold(s, {ph})}));
  expect_holds(check_flow(e, V, stick, ineq));
  // σ = 0 in stick: both pieces of |σ| active (the Clarke part of (ii)).
  const auto stick0 = sample(m.flow_set() && equal_to(q, 0), stick_box, 53,
                             all_of({fix(q, 0), fix(v, 0), fix(s, 0), choose(bb, {-1, 1})}));
  expect_holds(check_flow(e, V, stick0, ineq));
  // (iii) on each D_p.
  const JumpCheckOptions jump{.tolerance = kRounding, .relative = true};
  const Box late = narrow(b, tau, m.p.delta, 2 * m.p.delta);
  const auto d_sigma =
      sample(m.d_sigma(), b, 54, all_of({fix(s, 0), fix(bb, 1), choose(q, {-1, 1}), fold(v, {q}), fold(ph, {q})}));
  const auto d_v = sample(m.d_v(), b, 55, all_of({fix(v, 0), fix(bb, -1), fix(q, 0), fold(ph, {s})}));
  const auto d_0 =
      sample(m.d_0(), b, 56,
             all_of({fix(v, 0), choose(q, {-1, 1}), choose(bb, {-1, 1}), fold(s, {bb, q}), fold(ph, {bb, q})}));
  const auto d_1 =
      sample(m.d_1(), narrow(late, ph, m.p.Fs, 5), 57, all_of({fix(v, 0), fix(bb, 1), fix(q, 0), fold(s, {ph})}));
  const auto d_m1 =
      sample(m.d_m1(), narrow(late, ph, -5, -m.p.Fs), 58, all_of({fix(v, 0), fix(bb, 1), fix(q, 0), fold(s, {ph})}));
  // g_p of (44e) on its own D_p, as (iii) states it. (The model's jump()
  // rebuilds five StateSets per call, ~130 µs: 5e5 calls would take over a
  // minute; the model's G is cross-checked against g_p on 1000 samples per
  // set below.)
  const double k = m.kpki();
  auto branch = [](auto g) {
    return [g](std::span<const double> x, std::vector<double>& out) {
      const Vec<6> y = g(Vec<6>(Eigen::Map<const Vec<6>>(x.data())));
      out.insert(out.end(), y.data(), y.data() + 6);
    };
  };
  const JumpFunction g_sigma = branch([](Vec<6> y) {
    y[ph] = -y[ph];
    y[bb] = -y[bb];
    return y;
  });
  const JumpFunction g_v = branch([k](Vec<6> y) {
    y[ph] = k * y[s];
    y[bb] = -y[bb];
    return y;
  });
  const JumpFunction g_0 = branch([](Vec<6> y) {
    y[q] = 0;
    return y;
  });
  const JumpFunction g_1 = branch([](Vec<6> y) {
    y[q] = 1;
    y[tau] = 0;
    return y;
  });
  const JumpFunction g_m1 = branch([](Vec<6> y) {
    y[q] = -1;
    y[tau] = 0;
    return y;
  });
  const std::vector<std::tuple<const char*, StateSet, const JumpFunction*, const StateSamples*>> branches{
      {"D_sigma", m.d_sigma(), &g_sigma, &d_sigma},
      {"D_v", m.d_v(), &g_v, &d_v},
      {"D_0", m.d_0(), &g_0, &d_0},
      {"D_1", m.d_1(), &g_1, &d_1},
      {"D_-1", m.d_m1(), &g_m1, &d_m1}};
  for (const auto& [name, D, G, d] : branches) {
    std::cout << "    " << name << ":";
    expect_holds(check_jump(6, D, *G, V, *d, jump));
    // The model's G(x) contains g_p(x), bit for bit.
    std::vector<double> mine, model;
    for (std::size_t i = 0; i < 1000; ++i) {
      mine.clear();
      model.clear();
      (*G)((*d)[i], mine);
      e.jump(e.context, 0.0, 0, (*d)[i].data(), model);
      bool found = false;
      for (std::size_t o = 0; o + 6 <= model.size(); o += 6) {
        found = found || std::equal(mine.begin(), mine.end(), model.begin() + static_cast<long>(o));
      }
      ASSERT_TRUE(found) << name << " sample " << i;
    }
  }
  // (i): V̄ₑ ≥ |ξ̄|²_Āₑ (the σ-term is ≥ 0 on Ξ̄).
  const ResetStribeckLyapunov47 cert{m.p};
  const StateFunction dist = [cert](std::span<const double> x) {
    return cert.distance_to_attractor(Eigen::Map<const Vec<6>>(x.data()));
  };
  for (const auto* c : {&slip, &stick, &d_v, &d_0}) EXPECT_TRUE(check_positivity(V, *c, dist, 1.0, 1e-12).holds);
  // The reading without b fails (ii) in slip with b = −1 (finite
  // differences: it has no analytic gradient).
  const auto other = check_flow(e, certificate_from(Vbar47WithoutB{m.p}, "(47) without b"), slip, ineq);
  print(other);
  EXPECT_FALSE(other.holds);
  EXPECT_EQ(other.counterexample[bb], -1.0);
}

// ---------------------------------------------------------------------------
// 6. (25) along solutions: Proposition 1 (2) and Proposition 3.

const std::vector<Vec<3>> kInitial{{2.0, 0.0, 0.0}, {-1.5, 0.3, 0.0},   {0.5, 0.2, 0.8},
                                   {1.0, 2.5, 0.0}, {-0.5, -1.2, -0.3}, {4.0, -3.0, 1.0}};

StateFunction v25_on(const FrictionPidParameters& p) {
  return [w = PidLyapunov25{p}](std::span<const double> x) { return w.value(Vec<3>{x[0], x[1], x[2]}); };
}

// The worst relative rise of V (25) per step over the initial conditions
// (each arc's rise divided by its V(x₀)), and where.
struct Along {
  double flow = -std::numeric_limits<double>::infinity(), jump = -std::numeric_limits<double>::infinity();
  long jumps = 0;
  std::string where;
};

template <class Loop>
Along along_moreau(const Loop& loop, const MoreauOptions& o, double T, std::size_t first_step,
                   const std::vector<Vec<3>>& ics = kInitial) {
  Along out;
  for (const Vec<3>& x3 : ics) {
    Vec<Loop::dim> x0 = Vec<Loop::dim>::Zero();
    x0.template head<3>() = x3;
    const auto res = simulate_moreau(loop, x0, Horizon{.t = T}, o);
    const StateFunction V = v25_on(loop.p);
    const auto r =
        check_along_arc(res.simulation.arc, V, {.scale = V(res.simulation.arc.x(0)), .first_step = first_step});
    if (r.flow.worst > out.flow) {
      std::ostringstream os;
      os << "x0 = (" << x3.transpose() << "), t = " << r.flow_at.t;
      out.where = os.str();
    }
    out.flow = std::max(out.flow, r.flow.worst);
    if (r.jump.samples > 0) out.jump = std::max(out.jump, r.jump.worst);
    out.jumps += r.jump.samples;
  }
  return out;
}

TEST(LyapunovAlongSolutions, V25AlongPidCoulombMoreau) {
  // Largest rise of V (25) per step relative to V(x₀), six initial
  // conditions, T = 20, h ∈ {1e-3, 1e-4}. Measured (see the output):
  //  - prox (for a PID loop this is Algorithm 1's discretization, the fixed
  //    point in closed form; explicit in the smooth part):
  //      · the first step from x₀ = (1, 2.5, 0) rises by 0.78 h relative:
  //        Algorithm 1's line 1 sets s_A[0] = s_A[1] = s₀, so line 5 adds
  //        h(s₀ − r) to x_c once more, i.e. φ gains an extra h σ₀, and V
  //        rises by 2 dz(φ₀) σ₀ h = 3h (V(x₀) = 3.85). It is O(h), not a
  //        flaw of V: checked below against that formula;
  //      · every later step: ≤ 2.75 h², at the slip reversal (v through 0
  //        with |φ| > F_s) from x₀ = (4, −3, 1); ≤ 0.625 h² at the slip
  //        onsets of the other initial conditions (docs/numerics.md: "~0.6 h² V per
  //        step"). The ratio between h = 1e-3 and 1e-4 is 100: O(h²) per
  //        step. Tolerance 4 h².
  //  - theta θ = ½: ≤ 0.07 h² (second order, not monotone). Tolerance h².
  //  - theta θ = 1 (backward Euler in A with the exact relay): ≤ 4e-16, V
  //    never rises (to rounding). Tolerance 1e-12.
  const PidLoop loop;
  std::cout << "  (25) along pid-coulomb (Moreau), largest relative rise per step:\n";
  for (double h : {1e-3, 1e-4}) {
    const auto all = along_moreau(loop, {.h = h, .variant = MoreauVariant::prox}, 20, 0);
    const auto prox = along_moreau(loop, {.h = h, .variant = MoreauVariant::prox}, 20, 1);
    const auto half = along_moreau(loop, {.h = h, .variant = MoreauVariant::theta, .theta = 0.5}, 20, 0);
    const auto be = along_moreau(loop, {.h = h, .variant = MoreauVariant::theta, .theta = 1.0}, 20, 0);
    std::cout << "    h = " << h << ": prox " << all.flow << " (" << all.where << "), after the first step "
              << prox.flow << " = " << prox.flow / (h * h) << " h^2 (" << prox.where << "); theta 0.5 " << half.flow
              << " = " << half.flow / (h * h) << " h^2; theta 1 " << be.flow << "\n";
    const double V0 = 1.6 * 1.0 + 1.5 * 1.5;  // V(1, 2.5, 0)
    EXPECT_NEAR(all.flow, 2 * 1.5 * 1.0 * h / V0, 0.01 * 2 * 1.5 * h / V0) << all.where;
    EXPECT_LE(prox.flow, 4 * h * h);
    EXPECT_GT(prox.flow, 0.1 * h * h);  // Algorithm 1 does let V rise (docs/numerics.md)
    EXPECT_LE(half.flow, h * h);
    EXPECT_LE(be.flow, 1e-12);
  }
}

TEST(LyapunovAlongSolutions, V25AlongEventDrivenHdeltaCoulomb) {
  // kEventDriven (CVODE, rtol 1e-10). V (25) of the (σ, φ, v) part, each
  // sample projected onto C̄ first (the engine's samples lie in C inflated
  // by set_tolerance 1e-9): v := 0 in stick (q = 0) and in slip where q v < 0.
  // Without it a residue |v| ≤ 1e-9 in stick would switch the branch of the
  // discontinuous V (25). Tolerance 1e-8 of V(x₀) per flow step (integration
  // error; measured ~1e-12) and 1e-12 at jumps (the slip-to-stick drop of V
  // shows there as a decrease; g₁, g₋₁ leave (σ, φ, v) unchanged).
  const HdeltaCoulomb m;
  const PidLyapunov25 w{m.p};
  const StateFunction V = [w](std::span<const double> x) {
    double v = x[2];
    if (x[3] == 0.0 || x[3] * v < 0.0) v = 0.0;
    return w.value(Vec<3>{x[0], x[1], v});
  };
  double flow_worst = -1e300, jump_worst = -1e300;
  long jumps = 0;
  for (const Vec<3>& x3 : kInitial) {
    const double q0 = x3[2] > 0 ? 1.0 : (x3[2] < 0 ? -1.0 : 0.0);
    const Vec<5> x0{x3[0], x3[1], x3[2], q0, 2 * m.p.delta};
    const auto sim = simulate(m, x0, Horizon{.t = 20, .j = 10000}, kEventDriven);
    ASSERT_EQ(sim.cause, TerminationCause::t_reached) << sim.message;
    const auto r =
        check_along_arc(sim.arc, V, {.flow_tolerance = 1e-8, .jump_tolerance = 1e-12, .scale = V(sim.arc.x(0))});
    EXPECT_TRUE(r.flow.holds) << describe(r.flow) << " at t = " << r.flow_at.t;
    EXPECT_TRUE(r.jump.holds) << describe(r.jump) << " at t = " << r.jump_at.t;
    flow_worst = std::max(flow_worst, r.flow.worst);
    jump_worst = std::max(jump_worst, r.jump.worst);
    jumps += r.jump.samples;
  }
  std::cout << "  (25) along hdelta-coulomb (CVODE rtol 1e-10), largest relative rise: flow " << flow_worst << ", jump "
            << jump_worst << " over " << jumps << " jumps\n";
  EXPECT_GT(jumps, 10);
}

TEST(LyapunovAlongSolutions, V25AlongResetPidCoulombIncludingResets) {
  // (30) by Moreau, h = 1e-3, τ₀ = 0, α ∈ {1, 0.5}: at every reset
  // V(g) ≤ V(x) (Prop. 3), tolerance 1e-12 relative (g is exact, φ⁺ = −αφ);
  // flow steps as for pid-coulomb: prox after its first step ≤ 4h² (measured
  // 0.625 h²), θ = 1 ≤ 1e-12.
  const double h = 1e-3;
  for (double alpha : {1.0, 0.5}) {
    ResetPidLoop loop;
    loop.p.alpha = alpha;
    const auto prox = along_moreau(loop, {.h = h, .variant = MoreauVariant::prox}, 20, 1);
    const auto be = along_moreau(loop, {.h = h, .variant = MoreauVariant::theta, .theta = 1.0}, 20, 0);
    std::cout << "  (25) along reset-pid-coulomb alpha = " << alpha << ": prox flow " << prox.flow << ", jump "
              << prox.jump << " over " << prox.jumps << " resets; theta 1 flow " << be.flow << ", jump " << be.jump
              << " over " << be.jumps << " resets\n";
    EXPECT_LE(prox.flow, 4 * h * h);
    EXPECT_LE(be.flow, 1e-12);
    for (const auto* r : {&prox, &be}) {
      EXPECT_LE(r->jump, 1e-12);
      EXPECT_GT(r->jumps, 5);
    }
  }
}

TEST(LyapunovPaper, V25JumpOfResetPidOnSamplesOfD) {
  // Prop. 3 on samples of D (30c) for α ∈ {0, 0.5, 1}: V(g) − V(x) ≤ 0.
  // Generic samples have v ≠ 0 (φ v ≤ 0: (|φ| + F_s)² → (α|φ| − F_s)²);
  // thin ones v = 0 (dz(φ)² → dz(αφ)²).
  for (double alpha : {0.0, 0.5, 1.0}) {
    ResetPidLoop loop;
    loop.p.alpha = alpha;
    const auto e = erase_relay(loop);
    const Certificate V = certificate_from(PidLyapunov25{loop.p}, "V (25)");
    Box b = box(4, {0, 1, 2}, -1);
    b.lo[3] = loop.p.delta;
    b.hi[3] = 2 * loop.p.delta;
    const auto d = sample(loop.jump_set(), b, 61);
    const auto d_v0 = sample(loop.jump_set(), b, 62, fix(2, 0.0));
    for (const auto* s : {&d, &d_v0}) expect_holds(check_jump(e, V, *s, {.tolerance = kRounding, .relative = true}));
  }
}

// ---------------------------------------------------------------------------
// 7. Negative controls: each must fail with a counterexample.

TEST(LyapunovNegative, V25RisesAlongPidStribeck) {
  // Hunting: along pid-stribeck (Table 1's ψ) V (25) rises during slip
  // (⟨∇V, b₀ψ⟩ = 2(k_p v − σ)ψ(v), the injection through velocity
  // weakening). Moreau θ = 1, which on the Coulomb loop never lets V rise
  // (≤ 4e-16 above), h = 1e-3: the along-solution check with tolerance 1e-12
  // fails, by orders of magnitude more than any scheme error seen above
  // (worst > 1e-5 relative per step), and V also rises over whole slip phases.
  PidLoop loop;
  loop.stribeck = true;
  const double h = 1e-3;
  for (const Vec<3>& x0 : {Vec<3>{2.0, 0.0, 0.0}, Vec<3>{0.5, 0.2, 0.8}}) {
    const auto res =
        simulate_moreau(loop, x0, Horizon{.t = 20}, {.h = h, .variant = MoreauVariant::theta, .theta = 1.0});
    const StateFunction V = v25_on(loop.p);
    const double V0 = V(res.simulation.arc.x(0));
    const auto r = check_along_arc(res.simulation.arc, V, {.flow_tolerance = 1e-12, .scale = V0});
    // The largest rise over any time interval, max_{t₁ < t₂} V(t₂) − V(t₁).
    const auto values = res.simulation.arc.evaluate(V);
    double running_min = values.front(), rise = 0.0;
    for (double x : values) {
      running_min = std::min(running_min, x);
      rise = std::max(rise, x - running_min);
    }
    std::cout << "  (25) along pid-stribeck from (" << x0.transpose() << "): " << describe(r.flow)
              << " at t = " << r.flow_at.t << "; largest rise over an interval " << rise / V0 << " of V(x0)\n";
    EXPECT_FALSE(r.flow.holds);
    EXPECT_GT(r.flow.worst, 1e-5);
    EXPECT_NE(r.flow.counterexample[2], 0.0);  // in slip
    // The rise is the Stribeck term: h (2(k_p v − σ)ψ(v) − c v²)/V(x₀) at
    // the counterexample, to 5% (the step's own O(h) change of the state).
    const double sg = r.flow.counterexample[0], vv = r.flow.counterexample[2];
    const double rate = 2 * (loop.p.kp * vv - sg) * loop.p.stribeck(vv) - kC * vv * vv;
    EXPECT_NEAR(r.flow.worst, h * rate / V0, 0.05 * h * rate / V0);
    EXPECT_GT(rise, 0.01 * V0);
  }
}

TEST(LyapunovNegative, V25WithPerturbedPFailsTheFlowCheck) {
  // On pid-coulomb (relay kind) samples (v ≠ 0 almost surely): the correct
  // V (25) satisfies ⟨∇V, f⟩ = −c v² (relative 1e-10); with k_d/k_i replaced
  // by 0.5 k_d/k_i in P the derivative is −c v² + k_d σ v (the σv terms
  // −2(0.5 k_d/k_i) k_i σv and +2 k_d σv no longer cancel), so the
  // violation ⟨∇V, f⟩ + c v² = k_d σ v is positive wherever σ v > 0.
  const PidLoop loop;
  const auto e = erase_relay(loop);
  const auto s = sample(loop.flow_set(), box(3, {0, 1, 2}, -1), 71);
  expect_identity(check_flow(e, certificate_from(PidLyapunov25{loop.p}, "V (25)"), s, identity(2)));
  FrictionPidParameters perturbed = loop.p;
  perturbed.kd = 0.5 * loop.p.kd;  // enters the certificate only as k_d/k_i in P(0, 0)
  const auto r = check_flow(e, certificate_from(PidLyapunov25{perturbed}, "V (25), P with 0.5 kd/ki"), s,
                            {.tolerance = kIdentity, .rate = dissipation(2), .relative = true});
  print(r);
  EXPECT_FALSE(r.holds);
  const auto& x = r.counterexample;
  EXPECT_GT(x[0] * x[2], 0.0);
  const auto abs_r = check_flow(e, certificate_from(PidLyapunov25{perturbed}, "V (25), P with 0.5 kd/ki"), s,
                                {.tolerance = kIdentity, .rate = dissipation(2)});
  EXPECT_NEAR(abs_r.worst, loop.p.kd * abs_r.counterexample[0] * abs_r.counterexample[2], 1e-9 * abs_r.worst);
  EXPECT_GT(abs_r.worst, 0.95 * loop.p.kd * 25);  // max of k_d σ v over the box: 6.4·25 = 160
}

// (30) with the jump φ⁺ = −1.5 φ (outside Prop. 3's α ∈ [0, 1]).
struct OverResetPidLoop : ResetPidLoop {
  Vec<4> jump(const Vec<4>& x) const { return {x[0], -1.5 * x[1], x[2], 0.0}; }
};

TEST(LyapunovNegative, OverResetFailsTheJumpCheck) {
  // V(g) − V(x): with v = 0, dz(1.5φ)² − dz(φ)² > 0 for |φ| > F_s/1.5; with
  // v ≠ 0 (φ v ≤ 0), (1.5|φ| − F_s)² − (|φ| + F_s)² > 0 for |φ| > 4 F_s.
  const OverResetPidLoop loop;
  const auto e = erase_relay(loop);
  const Certificate V = certificate_from(PidLyapunov25{loop.p}, "V (25)");
  Box b = box(4, {0, 1, 2}, -1);
  b.lo[3] = loop.p.delta;
  b.hi[3] = 2 * loop.p.delta;
  for (const auto& d : {sample(loop.jump_set(), b, 81), sample(loop.jump_set(), b, 82, fix(2, 0.0))}) {
    const auto r = check_jump(e, V, d, {.tolerance = kRounding, .relative = true});
    print(r);
    EXPECT_FALSE(r.holds);
    const double phi = std::abs(r.counterexample[1]);
    EXPECT_GT(phi, r.counterexample[2] == 0.0 ? loop.p.Fs / 1.5 : 4 * loop.p.Fs);
  }
}

}  // namespace
}  // namespace hybrid
