// Simulations with data that depend on hybrid time and with exogenous
// inputs, each against a closed form: x' = cos t (x = sin t); jumps of
// (x, t, j) due on sets of (t, j); the sample-and-hold loop z' = z + u,
// u⁺ = −3 z every T = 0.1 as one model and as an interconnection, against
// the exact recursion of its samples.
#include <gtest/gtest.h>

#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/sample_and_hold.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

// Tight integrator tolerances: every comparison below is against the exact
// solution, so the numbers measure the simulator, not loose settings.
const SimulationOptions kTight{.rtol = 1e-12, .atol = 1e-14};

// x' = cos t on C = ℝ: x(t) = x0 + sin t.
struct CosineDrive {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&, double t) const { return Vec<1>{std::cos(t)}; }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

TEST(HybridTimeSimulation, FlowOfXAndTFollowsSinT) {
  CvodeIntegrator cvode;
  OdeintIntegrator odeint;
  for (FlowIntegrator* integ : {static_cast<FlowIntegrator*>(&cvode), static_cast<FlowIntegrator*>(&odeint)}) {
    const auto r = simulate_with(CosineDrive{}, Vec<1>{0.0}, Horizon{.t = 3.0}, kTight, *integ);
    ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
    double worst = 0.0;
    for (std::size_t i = 0; i < r.arc.size(); ++i)
      worst = std::max(worst, std::abs(r.arc.x(i)[0] - std::sin(r.arc.t(i))));
    // 1e-8: the global error of rtol 1e-12 / atol 1e-14 over 3 time units
    // with |x| <= 1 is ~1e-10 (100 rtol, as measured for the sample-and-hold
    // loop below); the margin covers Dopri5's looser error control.
    EXPECT_LT(worst, 1e-8) << integ->name();
  }
}

// x' = 0; C = {t <= j + 1}, D = {t >= j + 1} (callable atoms of (t, j));
// jump x⁺ = x + (j + 1) t. Jump j (counted from 0) is due at t = j + 1 and
// adds (j + 1)², so after J jumps x = Σ_{k=1}^{J} k² = J (J + 1)(2J + 1)/6.
struct SquaresClock {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Zero(); }
  Vec<1> jump(const Vec<1>& x, double t, long j) const { return Vec<1>{x[0] + static_cast<double>(j + 1) * t}; }
  StateSet flow_set() const {
    return StateSet::atom("t <= j + 1", [](const Vec<1>&, double t, long j) { return static_cast<double>(j + 1) - t; });
  }
  StateSet jump_set() const {
    return StateSet::atom("t >= j + 1", [](const Vec<1>&, double t, long j) { return t - static_cast<double>(j + 1); });
  }
};

TEST(HybridTimeSimulation, JumpsOfXTJAreDueOnSetsOfTAndJ) {
  CvodeIntegrator cvode;
  const auto r = simulate_with(SquaresClock{}, Vec<1>{0.0}, Horizon{.t = 4.5, .j = 10}, kTight, cvode);
  ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), 4u);
  // 1e-9: the crossing of g = t − (j + 1) is bracketed on the dense output to
  // the engine's time resolution (~1e-12 here); t itself is exact.
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], k + 1.0, 1e-9) << "jump " << k + 1;
  // 30 = 1 + 4 + 9 + 16; each jump adds (j + 1) t with t off by the bracket
  // width above, times j + 1 <= 4: 1e-8.
  EXPECT_NEAR(r.arc.x(r.arc.size() - 1)[0], 30.0, 1e-8);
}

// x' = 1, one jump x⁺ = x + t when t >= 0.5 and j <= 0 (inline bounds of
// the extended point); C = ℝ. From x0 = 0: x⁺ = 0.5 + 0.5 at t = 0.5, then
// x(t) = 1 + (t − 0.5), so x(2) = 2.5.
struct LateKick {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>& x, double t, long) const { return Vec<1>{x[0] + t}; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return time_at_least<dim>(0.5) && jump_count_at_most<dim>(0.0); }
};

TEST(HybridTimeSimulation, BoundsOfTAndJMakeOneJumpAtTheirTime) {
  CvodeIntegrator cvode;
  const auto r = simulate_with(LateKick{}, Vec<1>{0.0}, Horizon{.t = 2.0}, kTight, cvode);
  ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  ASSERT_EQ(r.arc.jump_times().size(), 1u);
  EXPECT_NEAR(r.arc.jump_times()[0], 0.5, 1e-9);  // bracket width, as above
  // x' = 1 is integrated exactly; the jump's t error enters twice (x⁺ and
  // the remaining flow time cancel to first order): 1e-9.
  EXPECT_NEAR(r.arc.x(r.arc.size() - 1)[0], 2.5, 1e-9);
  EXPECT_EQ(r.guard_names.back(), "D: j <= 0");
}

// The exact samples of the sample-and-hold loop (sample_and_hold.hpp) with
// a = 1: z_{k+1} = e^T z_k + (e^T − 1) u_k, u_{k+1} = −k z_{k+1}.
struct Sample {
  double z, u;
};
std::vector<Sample> exact_samples(double z0, double u0, double k, double T, int count) {
  std::vector<Sample> out{{z0, u0}};
  const double e = std::exp(T);
  for (int i = 0; i < count; ++i) {
    const double z = e * out.back().z + (e - 1.0) * out.back().u;
    out.push_back({z, -k * z});
  }
  return out;
}

// 1000 rtol = 1e-9. CVODE controls the local error of each step to
// rtol |z| + atol (|z| <= 1 here), not the global one: the error at a sample
// is the sum of its steps' local errors, each propagated by at most e^{aT};
// measured, it is ~120 rtol (1.2e-10). The loop contracts (z_{k+1} =
// (e^T − 3 (e^T − 1)) z_k = 0.78 z_k), so the errors do not grow over the 20
// samples; a sample-time error δ (~1e-12) adds |z'| δ <= 3e-12.
const double kSampleTolerance = 1000.0 * kTight.rtol;

TEST(SampleAndHold, OneModelWithATimerMatchesTheExactRecursion) {
  const models::SampleAndHoldLoop loop;  // a = 1, k = 3, T = 0.1
  CvodeIntegrator cvode;
  const auto r = simulate_with(loop, Vec<3>{1.0, 0.0, 0.0}, Horizon{.t = 2.05}, kTight, cvode);
  ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  const auto exact = exact_samples(1.0, 0.0, 3.0, 0.1, 20);
  ASSERT_EQ(r.events.size(), 20u);
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const EventRecord& ev = r.events[i];
    EXPECT_NEAR(ev.t, 0.1 * (i + 1), 1e-9) << "sample " << i + 1;  // τ' = 1: exact up to the bracket
    EXPECT_NEAR(ev.x_before[0], exact[i + 1].z, kSampleTolerance) << "sample " << i + 1;
    EXPECT_NEAR(ev.x_after[1], exact[i + 1].u, 3.0 * kSampleTolerance) << "sample " << i + 1;  // u = −3 z
  }
  test_support::expect_arc_invariants(r, loop);
}

TEST(SampleAndHold, TheLinearSubsystemAndTheZeroOrderHoldMatchTheExactRecursion) {
  const Interconnection net = models::make_sample_and_hold_network(1.0, 3.0, 0.1);
  // Plant z0 = 1; hold: held u0 = 0, τ0 = 0 (first sample after a full T).
  const auto X0 = net.initial_state({{1.0}, {0.0, 0.0}});
  CvodeIntegrator cvode;
  const ErasedModel m = net.model();
  const auto r = simulate_erased(m, X0, Horizon{.t = 2.05}, kTight, cvode);
  ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  const auto exact = exact_samples(1.0, 0.0, 3.0, 0.1, 20);
  ASSERT_EQ(r.events.size(), 20u);
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const EventRecord& ev = r.events[i];
    EXPECT_NEAR(ev.t, 0.1 * (i + 1), 1e-9) << "sample " << i + 1;
    EXPECT_NEAR(ev.x_before[0], exact[i + 1].z, kSampleTolerance) << "sample " << i + 1;
    EXPECT_NEAR(ev.x_after[1], exact[i + 1].u, 3.0 * kSampleTolerance) << "sample " << i + 1;
  }
  // Only the hold jumps; the plant never does (D_plant = ∅).
  const auto end = r.arc.x(r.arc.size() - 1);
  EXPECT_EQ(end[net.counter_index(0)], 0.0);
  EXPECT_EQ(end[net.counter_index(1)], 20.0);
  test_support::expect_arc_invariants(r, m);
}

// A subsystem x' = 0 that jumps x⁺ = x + 1 when its input u reaches x + 1/2,
// with u(t) = t exogenous: D over (x, u) reads hybrid time through u. Jumps
// at t = k − 1/2 (x = k − 1 then), so x(3.2) = 3.
struct Staircase {
  static constexpr int dim = 1, inputs = 1, outputs = 0;
  Vec<1> flow(const Vec<1>&, const Vec<1>&) const { return Vec<1>::Zero(); }
  Vec<1> jump(const Vec<1>& x, const Vec<1>&) const { return Vec<1>{x[0] + 1.0}; }
  Eigen::Matrix<double, 0, 1> output(const Vec<1>&) const { return {}; }
  StateSet flow_set() const {
    return StateSet::atom("u <= x + 1/2", [](const Vec<2>& z) { return z[0] + 0.5 - z[1]; });
  }
  StateSet jump_set() const {
    return StateSet::atom("u >= x + 1/2", [](const Vec<2>& z) { return z[1] - z[0] - 0.5; });
  }
};

TEST(ExogenousInputs, AnInputOfTimeMakesJumpsDueThroughTheSets) {
  Interconnection net;
  const int k = net.add(make_subsystem("stairs", Staircase{}));
  net.connect_input(k, 0, [](double t) { return t; });
  const ErasedModel m = net.model();
  CvodeIntegrator cvode;
  const auto r = simulate_erased(m, net.initial_state({{0.0}}), Horizon{.t = 3.2}, kTight, cvode);
  ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), 3u);
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], i + 0.5, 1e-9) << "jump " << i + 1;
  EXPECT_EQ(r.arc.x(r.arc.size() - 1)[0], 3.0);  // x⁺ = x + 1 from 0: exact
  test_support::expect_arc_invariants(r, m);
}

TEST(ExogenousInputs, AnIntegratorOfCosTFollowsSinT) {
  subsystems::LinearSystem<1, 1, 1> integrator;
  integrator.B << 1.0;
  integrator.C << 1.0;
  Interconnection net;
  net.connect_input(net.add(make_subsystem("integrator", integrator)), 0, [](double t) { return std::cos(t); });
  CvodeIntegrator cvode;
  const auto r = simulate_erased(net.model(), net.initial_state({{0.0}}), Horizon{.t = 3.0}, kTight, cvode);
  ASSERT_EQ(r.cause, TerminationCause::t_reached) << r.message;
  EXPECT_NEAR(r.arc.x(r.arc.size() - 1)[0], std::sin(3.0), 1e-8);  // as FlowOfXAndTFollowsSinT
}

}  // namespace
}  // namespace hybrid
