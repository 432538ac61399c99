// The contract every FlowIntegrator back end keeps with the engine
// (hybrid/flow_integrator.hpp), one typed suite over CVODE BDF, CVODE Adams
// and Odeint Dopri5: events located at the closed-form times, a restart from
// a point on a guard's boundary, statistics per segment and accumulated, a
// non-finite right-hand side reported by its failure kind (and so ending the
// run with state_not_finite), and cancellation by the progress callback.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate_with.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

using models::BouncingBall;

struct CvodeBdf {
  using Integrator = CvodeIntegrator;
  static constexpr FlowMethod method = FlowMethod::bdf;
};
struct CvodeAdams {
  using Integrator = CvodeIntegrator;
  static constexpr FlowMethod method = FlowMethod::adams;
};
struct OdeintDopri5 {
  using Integrator = OdeintIntegrator;
  static constexpr FlowMethod method = FlowMethod::bdf;  // ignored by Odeint
};

struct BackendNames {
  template <class T>
  static std::string GetName(int) {
    if constexpr (std::is_same_v<T, CvodeBdf>) return "CvodeBdf";
    if constexpr (std::is_same_v<T, CvodeAdams>) return "CvodeAdams";
    return "OdeintDopri5";
  }
};

template <class Backend>
class FlowIntegratorContract : public ::testing::Test {
 protected:
  // rtol 1e-10: the flights are parabolas, which every method integrates up
  // to its tolerance; 1e-8 on event times (as bouncing_ball_test.cpp) leaves
  // two orders of magnitude for the integration error and ~1e-15 s root
  // resolution.
  static SimulationOptions options() { return {.method = Backend::method, .rtol = 1e-10, .atol = 1e-12}; }
  SimulationResult simulate_ball(const Vec<2>& x0, const Horizon& h, const SimulationOptions& o = options()) {
    typename Backend::Integrator integrator;
    return simulate_with(ball, x0, h, o, integrator);
  }
  const BouncingBall ball{};
};

using Backends = ::testing::Types<CvodeBdf, CvodeAdams, OdeintDopri5>;
TYPED_TEST_SUITE(FlowIntegratorContract, Backends, BackendNames);

constexpr double kEventTimeTolerance = 1e-8;

TYPED_TEST(FlowIntegratorContract, LocatesTheImpactsOfTheBouncingBallAtTheirClosedFormTimes) {
  const double h0 = 1.0, g = this->ball.gravity, lambda = this->ball.restitution;
  const auto r = this->simulate_ball({h0, 0.0}, Horizon{.t = 100.0, .j = 5});
  ASSERT_EQ(r.cause, TerminationCause::j_reached) << r.message;
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), 5u);
  // t₁ = √(2 h0 / g); flight k after an impact lasts 2 λᵏ v₁ / g, v₁ = g t₁.
  const double t1 = std::sqrt(2.0 * h0 / g);
  double expected = t1;
  for (int k = 1; k <= 5; ++k) {
    EXPECT_NEAR(times[k - 1], expected, kEventTimeTolerance) << "impact " << k;
    expected += 2.0 * std::pow(lambda, k) * t1;  // v₁ / g = t₁
  }
  for (const auto& e : r.events) EXPECT_EQ(r.guard_names[e.guard], "D: height <= 0");
}

TYPED_TEST(FlowIntegratorContract, RestartsFromAPointOnTheGuardBoundary) {
  // On the floor moving up: h ≥ 0 holds with g = 0 and h ≤ 0 holds too, but
  // v ≤ 0 does not, so x ∉ D and nothing is an event until the ball comes
  // down at t = 2 v0 / g.
  const double v0 = 2.0, g = this->ball.gravity;
  const auto r = this->simulate_ball({0.0, v0}, Horizon{.t = 100.0, .j = 1});
  ASSERT_EQ(r.events.size(), 1u) << r.message;
  EXPECT_NEAR(r.events[0].t, 2.0 * v0 / g, kEventTimeTolerance);
  // A hair below the floor, within an absolute set_tolerance: the same
  // flight (the default scaled tolerances put a given x0 there outside C).
  SimulationOptions o = this->options();
  o.set_tolerance = 1e-9;
  const auto below = this->simulate_ball({-1e-12, v0}, Horizon{.t = 100.0, .j = 1}, o);
  ASSERT_EQ(below.events.size(), 1u) << below.message;
  EXPECT_NEAR(below.events[0].t, 2.0 * v0 / g, kEventTimeTolerance);
}

TYPED_TEST(FlowIntegratorContract, CountsStepsAndRightHandSidesPerSegment) {
  typename TypeParam::Integrator integrator;
  const SimulationOptions o = this->options();
  FlowProblem p;
  p.dim = 2;
  p.rhs_context = &this->ball;
  p.rhs = [](const void* ctx, double, long, const double* x, double* dxdt) {
    dxdt[0] = x[1];
    dxdt[1] = -static_cast<const BouncingBall*>(ctx)->gravity;
  };
  const double x0[2] = {1.0, 0.0};
  for (int segment = 0; segment < 2; ++segment) {  // the second start resets the counters
    integrator.start(p, o, 0.0, x0, 10.0);
    for (int k = 1; k <= 5; ++k) {
      const StepReport rep = integrator.advance();
      ASSERT_EQ(rep.kind, StepReport::Kind::step) << rep.message;
      EXPECT_EQ(rep.failure, FlowFailure::none);
      const SolverStats s = integrator.segment_stats();
      EXPECT_EQ(s.steps, k) << "segment " << segment;
      EXPECT_GE(s.rhs_evaluations, s.steps) << "segment " << segment;
    }
  }
}

TYPED_TEST(FlowIntegratorContract, AccumulatesStatisticsOverSegments) {
  const auto one = this->simulate_ball({1.0, 0.0}, Horizon{.t = 100.0, .j = 1});
  const auto three = this->simulate_ball({1.0, 0.0}, Horizon{.t = 100.0, .j = 3});
  EXPECT_EQ(one.stats.segments, 2);  // to impact 1, then to impact 2 (due at J = 1)
  EXPECT_EQ(three.stats.segments, 4);
  EXPECT_GT(one.stats.steps, 0);
  EXPECT_GE(one.stats.rhs_evaluations, one.stats.steps);
  EXPECT_GT(three.stats.steps, one.stats.steps);
  EXPECT_GT(three.stats.rhs_evaluations, one.stats.rhs_evaluations);
  EXPECT_GE(three.stats.rhs_evaluations, three.stats.steps);
  // At least the four impacts; a step that turns several atoms at once
  // (apex and floor in one Adams or Dopri5 step) locates each of them.
  EXPECT_GE(three.stats.located_events, 4);
}

// x' = NaN from the start, in C = ℝ, D = ∅.
ErasedModel nan_flow_model() {
  ErasedModel m;
  m.dim = 1;
  m.component_names = {"x"};
  m.flow_set = everywhere();
  m.jump_set = nowhere();
  m.flow = [](const void*, double, long, const double*, double* dxdt) {
    dxdt[0] = std::numeric_limits<double>::quiet_NaN();
  };
  m.jump = [](const void*, double, long, const double*, std::vector<double>&) {};
  return m;
}

TYPED_TEST(FlowIntegratorContract, ReportsANonFiniteRightHandSideByItsFailureKind) {
  const ErasedModel m = nan_flow_model();
  typename TypeParam::Integrator integrator;
  FlowProblem p;
  p.dim = 1;
  p.rhs = m.flow;
  const double x0[1] = {0.0};
  integrator.start(p, this->options(), 0.0, x0, 1.0);
  const StepReport rep = integrator.advance();
  EXPECT_EQ(rep.kind, StepReport::Kind::failure);
  EXPECT_EQ(rep.failure, FlowFailure::nonfinite_rhs) << rep.message;
}

TYPED_TEST(FlowIntegratorContract, ANonFiniteRightHandSideEndsTheRunWithStateNotFinite) {
  const ErasedModel m = nan_flow_model();
  typename TypeParam::Integrator integrator;
  const double x0[1] = {0.0};
  const auto r = simulate_erased(m, x0, Horizon{.t = 1.0}, this->options(), integrator);
  EXPECT_EQ(r.cause, TerminationCause::state_not_finite) << r.message;
  EXPECT_EQ(r.message.rfind("the flow map returned a non-finite value near t = ", 0), 0u) << r.message;
}

TYPED_TEST(FlowIntegratorContract, CancelsThroughTheProgressCallbackWithAPrefixOfTheFullArc) {
  // The callback is called after every accepted step and every jump; the
  // full run counts the calls, the second run stops halfway.
  const Horizon h{.t = 100.0, .j = 4};
  SimulationOptions o = this->options();
  int calls = 0;
  o.progress = [&calls](const SimulationProgress&) { return ++calls > 0; };
  const auto full = this->simulate_ball({1.0, 0.0}, h, o);
  ASSERT_EQ(full.cause, TerminationCause::j_reached) << full.message;
  const int stop_at = calls / 2;
  ASSERT_GE(stop_at, 2);
  calls = 0;
  o.progress = [&calls, stop_at](const SimulationProgress&) { return ++calls < stop_at; };
  const auto cut = this->simulate_ball({1.0, 0.0}, h, o);
  EXPECT_EQ(cut.cause, TerminationCause::cancelled) << cut.message;
  EXPECT_EQ(calls, stop_at);
  ASSERT_LT(cut.arc.size(), full.arc.size());
  ASSERT_GE(cut.arc.size(), 2u);
  for (std::size_t k = 0; k < cut.arc.size(); ++k) {
    ASSERT_EQ(cut.arc.t(k), full.arc.t(k)) << "sample " << k;
    ASSERT_EQ(cut.arc.j(k), full.arc.j(k)) << "sample " << k;
    for (int i = 0; i < 2; ++i) ASSERT_EQ(cut.arc.x(k)[i], full.arc.x(k)[i]) << "sample " << k;
  }
}

}  // namespace
}  // namespace hybrid
