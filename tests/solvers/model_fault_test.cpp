// Faults contained (hybrid/model_error.hpp): a model whose flow map, jump
// map, set or initial-state check throws, through CVODE (BDF, Adams), Odeint
// and Moreau. Each solution ends with model_error and the exception's
// message (a fixed text for `throw 42`) and keeps every sample stored before
// the throw.
//
// Where the expected values come from: the flows are x' = 1 (CVODE's and
// Odeint's error estimates vanish on a linear solution, so no step is
// rejected) and the throw time T is chosen. A step that evaluates the model
// at a time >= T throws; every stage time of a step lies in its interval, so
// the step that threw ends at or past T and started before T, at most
// max_step earlier. The same run with a model that never throws is the
// reference: the faulty arc is its prefix, bit for bit (the same
// deterministic computation up to the throw), the faulty arc's last time is
// below T, and the reference's next sample is at or past T. So the last
// sample is the last accepted step before the throw.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybrid/explore.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/ensemble.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();
constexpr const char* kNonStandard = "the model threw a non-standard exception";

enum class Fault { standard, non_standard };

[[noreturn]] void raise(Fault fault, const std::string& what) {
  if (fault == Fault::standard) throw std::runtime_error(what);
  throw 42;  // not a std::exception
}

std::string expected_message(Fault fault, const std::string& what) {
  return fault == Fault::standard ? what : kNonStandard;
}

// x' = 1 on C = ℝ, D = ∅; f(x, t) throws from t = throw_at on.
struct ThrowingFlow {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double throw_at = kNever;
  Fault fault = Fault::standard;
  Vec<1> flow(const Vec<1>&, double t, long) const {
    if (t >= throw_at) raise(fault, "flow map: no data from t = 2.55 on");
    return Vec<1>{1.0};
  }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  Set<1> flow_set() const { return everywhere(); }
  Set<1> jump_set() const { return nowhere(); }
};

// x' = 1 on C = {x <= 1}, x → 0 on D = {x >= 1}: from x0 = 0 the k-th jump is
// at t = k. G(x, t, j) throws from jump number throwing_jump + 1 (j =
// throwing_jump before it) on.
struct ThrowingJump {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  long throwing_jump = std::numeric_limits<long>::max();
  Fault fault = Fault::standard;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>{1.0}; }
  Vec<1> jump(const Vec<1>&, double, long j) const {
    if (j >= throwing_jump) raise(fault, "jump map: the third impact is not modelled");
    return Vec<1>{0.0};
  }
  Set<1> flow_set() const { return at_most(0, 1.0); }
  Set<1> jump_set() const { return at_least(0, 1.0); }
};

// x' = 1 on C = {(x, t, j) : x <= 100} as a general atom of hybrid time that
// throws from t = throw_at on; D = ∅. With CVODE the atom is a root function
// (called from C), with Odeint the engine evaluates it at step ends.
struct ThrowingSet {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double throw_at = kNever;
  Fault fault = Fault::standard;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>{1.0}; }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  Set<1> flow_set() const {
    const double at = throw_at;
    const Fault f = fault;
    return StateSet::atom(
        "x <= 100 (throws late)",
        [at, f](const double* x, double t, long) {
          if (t >= at) raise(f, "flow set: undefined from t = 2.55 on");
          return 100.0 - x[0];
        },
        dim);
  }
  Set<1> jump_set() const { return nowhere(); }
};

// The CVODE methods and Odeint, each a fresh integrator.
struct Backend {
  const char* name;
  FlowMethod method;
  bool odeint;
  std::unique_ptr<FlowIntegrator> make() const {
    if (odeint) return std::make_unique<OdeintIntegrator>();
    return std::make_unique<CvodeIntegrator>();
  }
};
const Backend kBackends[] = {{"cvode-bdf", FlowMethod::bdf, false},
                             {"cvode-adams", FlowMethod::adams, false},
                             {"odeint", FlowMethod::bdf, true}};

constexpr double kThrowAt = 2.55;
constexpr double kMaxStep = 0.1;
const Horizon kHorizon{.t0 = 0.0, .t = 10.0, .j = 100};

SimulationOptions options_for(const Backend& b) { return {.method = b.method, .max_step = kMaxStep}; }

template <class M>
SimulationResult run(const M& model, const Backend& b, double x0 = 0.0) {
  const auto integrator = b.make();
  return simulate_with(model, Vec<1>{x0}, kHorizon, options_for(b), *integrator);
}

// The faulty arc is the reference's prefix, bit for bit, and ends with the
// last accepted step before throw_at (see the top of the file).
void expect_prefix_ending_before(const SimulationResult& faulty, const SimulationResult& reference, double throw_at) {
  const std::size_t n = faulty.arc.size();
  ASSERT_GE(n, 2u) << "samples before the throw are missing";
  ASSERT_LT(n, reference.arc.size());
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(faulty.arc.t(k), reference.arc.t(k)) << "sample " << k;
    ASSERT_EQ(faulty.arc.j(k), reference.arc.j(k)) << "sample " << k;
    ASSERT_EQ(faulty.arc.x(k)[0], reference.arc.x(k)[0]) << "sample " << k;
  }
  const double last = faulty.arc.t(n - 1);
  EXPECT_LT(last, throw_at);
  EXPECT_GE(reference.arc.t(n), throw_at) << "the step after the last sample did not reach the throw time";
  EXPECT_GE(last, throw_at - kMaxStep);  // the step that threw was at most max_step long
  // x = t on x' = 1 from 0; 1e-12: a few hundred roundings of steps of 0.1.
  EXPECT_NEAR(faulty.arc.x(n - 1)[0], last, 1e-12);
}

TEST(ModelFault, ThrowingFlowMapEndsTheSolutionWithItsSamples) {
  for (const Backend& b : kBackends) {
    const SimulationResult reference = run(ThrowingFlow{}, b);
    ASSERT_EQ(reference.cause, TerminationCause::t_reached) << b.name << ": " << reference.message;
    for (Fault fault : {Fault::standard, Fault::non_standard}) {
      SCOPED_TRACE(std::string(b.name) + (fault == Fault::standard ? ", std::runtime_error" : ", throw 42"));
      const SimulationResult r = run(ThrowingFlow{.throw_at = kThrowAt, .fault = fault}, b);
      EXPECT_EQ(r.cause, TerminationCause::model_error) << r.message;
      EXPECT_EQ(r.message, expected_message(fault, "flow map: no data from t = 2.55 on"));
      expect_prefix_ending_before(r, reference, kThrowAt);
      EXPECT_GT(r.stats.steps, 0);  // the interrupted segment's statistics are kept
    }
  }
}

TEST(ModelFault, ThrowingSetAtomEndsTheSolutionWithItsSamples) {
  for (const Backend& b : kBackends) {
    const SimulationResult reference = run(ThrowingSet{}, b);
    ASSERT_EQ(reference.cause, TerminationCause::t_reached) << b.name << ": " << reference.message;
    for (Fault fault : {Fault::standard, Fault::non_standard}) {
      SCOPED_TRACE(std::string(b.name) + (fault == Fault::standard ? ", std::runtime_error" : ", throw 42"));
      const SimulationResult r = run(ThrowingSet{.throw_at = kThrowAt, .fault = fault}, b);
      EXPECT_EQ(r.cause, TerminationCause::model_error) << r.message;
      EXPECT_EQ(r.message, expected_message(fault, "flow set: undefined from t = 2.55 on"));
      expect_prefix_ending_before(r, reference, kThrowAt);
    }
  }
}

TEST(ModelFault, ThrowingJumpMapKeepsThePointBeforeTheJump) {
  // Jumps at t = 1 and 2 succeed; the third, at t = 3 with j = 2, throws.
  // The arc ends at the located point before it: (t, j) = (3, 2), x = 1.
  for (const Backend& b : kBackends) {
    const SimulationResult reference = run(ThrowingJump{}, b);
    for (Fault fault : {Fault::standard, Fault::non_standard}) {
      SCOPED_TRACE(std::string(b.name) + (fault == Fault::standard ? ", std::runtime_error" : ", throw 42"));
      const SimulationResult r = run(ThrowingJump{.throwing_jump = 2, .fault = fault}, b);
      EXPECT_EQ(r.cause, TerminationCause::model_error) << r.message;
      EXPECT_EQ(r.message, expected_message(fault, "jump map: the third impact is not modelled"));
      ASSERT_EQ(r.events.size(), 2u);
      const std::size_t n = r.arc.size();
      ASSERT_LT(n, reference.arc.size());
      for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(r.arc.x(k)[0], reference.arc.x(k)[0]) << "sample " << k;
      EXPECT_EQ(r.arc.j(n - 1), 2);
      // 1e-9: the crossing of x = 1 is located to the integrator's time
      // resolution (~1e-13 here), and x = t − 2 is integrated exactly.
      EXPECT_NEAR(r.arc.t(n - 1), 3.0, 1e-9);
      EXPECT_NEAR(r.arc.x(n - 1)[0], 1.0, 1e-9);
      EXPECT_EQ(reference.arc.j(n), 3);  // the reference jumps there
    }
  }
}

TEST(ModelFault, SetThrowingAtTheInitialStateLeavesXZeroAlone) {
  for (const Backend& b : kBackends) {
    const SimulationResult r = run(ThrowingSet{.throw_at = 0.0, .fault = Fault::non_standard}, b);
    EXPECT_EQ(r.cause, TerminationCause::model_error) << b.name;
    EXPECT_EQ(r.message, kNonStandard);
    ASSERT_EQ(r.arc.size(), 1u);
    EXPECT_EQ(r.arc.x(0)[0], 0.0);
  }
}

// check_initial_state: InvalidArgument is the model's refusal (bad input,
// thrown to the caller); anything else is a fault of that solution.
struct CheckingRamp : ThrowingFlow {
  bool refuse = false;
  void check_initial_state(const Vec<1>& x) const {
    if (x[0] < 0.0 && refuse) throw InvalidArgument("x0 must be >= 0");
    if (x[0] < 0.0) throw std::logic_error("the check itself is broken");
  }
};

TEST(ModelFault, InitialStateCheckThatThrowsIsAModelErrorAndItsRefusalIsBadInput) {
  CvodeIntegrator cvode;
  const SimulationResult r = simulate_with(CheckingRamp{}, Vec<1>{-1.0}, kHorizon, {}, cvode);
  EXPECT_EQ(r.cause, TerminationCause::model_error);
  EXPECT_EQ(r.message, "the check itself is broken");
  ASSERT_EQ(r.arc.size(), 1u);
  EXPECT_EQ(r.arc.x(0)[0], -1.0);
  CheckingRamp refusing;
  refusing.refuse = true;
  EXPECT_THROW(simulate_with(refusing, Vec<1>{-1.0}, kHorizon, {}, cvode), InvalidArgument);
}

TEST(ModelFault, TheIntegratorRunsTheNextSolutionAfterAFault) {
  // One integrator for both: the fault kept inside CVODE's callback must
  // not leak into the next solution.
  for (const Backend& b : kBackends) {
    const auto integrator = b.make();
    const auto faulty =
        simulate_with(ThrowingFlow{.throw_at = kThrowAt}, Vec<1>{0.0}, kHorizon, options_for(b), *integrator);
    EXPECT_EQ(faulty.cause, TerminationCause::model_error) << b.name;
    const auto next = simulate_with(ThrowingFlow{}, Vec<1>{0.0}, kHorizon, options_for(b), *integrator);
    EXPECT_EQ(next.cause, TerminationCause::t_reached) << b.name << ": " << next.message;
    // x(10) = 10; 1e-9: rounding over ~100 steps.
    EXPECT_NEAR(next.arc.x(next.arc.size() - 1)[0], 10.0, 1e-9) << b.name;
  }
}

// x' = 1, C = {x <= 1}, D = {x >= 1}, G(x) = {0, 0.5}: two solutions from
// x0 = 0 with JSPAN [0, 1]. After the jump at t = 1 the flow throws on the
// branch that took 0.5 (x − (t − 1) = 0.5 > 0.25 there), not on the other.
struct ThrowingBranch {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  Vec<1> flow(const Vec<1>& x, double t, long j) const {
    if (j == 1 && x[0] - (t - 1.0) > 0.25) throw std::runtime_error("branch 1 has no flow");
    return Vec<1>{1.0};
  }
  std::vector<Vec<1>> jump(const Vec<1>&) const { return {Vec<1>{0.0}, Vec<1>{0.5}}; }
  Set<1> flow_set() const { return at_most(0, 1.0); }
  Set<1> jump_set() const { return at_least(0, 1.0); }
};

TEST(ModelFault, ExploreEndsOnlyTheThrowingBranch) {
  CvodeIntegrator cvode;
  const auto ex = explore_with(ThrowingBranch{}, Vec<1>{0.0}, Horizon{.t0 = 0.0, .t = 1.5, .j = 1}, {}, cvode);
  ASSERT_EQ(ex.solutions.size(), 2u);
  const SimulationResult& flows = ex.solutions[0].result;
  const SimulationResult& throws = ex.solutions[1].result;
  EXPECT_EQ(flows.cause, TerminationCause::t_reached) << flows.message;
  EXPECT_EQ(throws.cause, TerminationCause::model_error);
  EXPECT_EQ(throws.message, "branch 1 has no flow");
  // It ends at the point after its jump: (t, j) = (1, 1), x = 0.5 (1e-9:
  // the located jump time, to the integrator's resolution).
  const std::size_t n = throws.arc.size();
  EXPECT_EQ(throws.arc.j(n - 1), 1);
  EXPECT_NEAR(throws.arc.t(n - 1), 1.0, 1e-9);
  EXPECT_EQ(throws.arc.x(n - 1)[0], 0.5);
}

// Moreau: τ' = 1, v' = −v − F Sign(v) (B = c = e_v), with f(x) throwing
// once τ >= throw_tau. The prox step evaluates f at the step's start x_k
// (τ_k = k h up to rounding ~1e-13), so step k throws for the first k with
// k h >= throw_tau, and x_k, at t = k h, is the last sample.
struct ThrowingRelay {
  static constexpr int dim = 2;
  static constexpr std::array<std::string_view, dim> components{"tau", "v"};
  double throw_tau = kNever;
  Fault fault = Fault::standard;
  Vec<2> smooth_flow(const Vec<2>& x) const {
    if (x[0] >= throw_tau) raise(fault, "relay flow: tau past its table");
    return Vec<2>{1.0, -x[1]};
  }
  Vec<2> relay_input() const { return Vec<2>{0.0, 1.0}; }
  Vec<2> relay_output() const { return Vec<2>{0.0, 1.0}; }
  double relay_bound() const { return 0.5; }
  Vec<2> jump(const Vec<2>& x) const { return x; }
  Set<2> flow_set() const { return everywhere(); }
  Set<2> jump_set() const { return nowhere(); }
};

TEST(ModelFault, MoreauKeepsTheStepsBeforeTheThrow) {
  const MoreauOptions mo{.h = 0.01, .variant = MoreauVariant::prox};
  const Horizon horizon{.t0 = 0.0, .t = 5.0};
  const std::vector<double> x0{0.0, 1.0};
  for (Fault fault : {Fault::standard, Fault::non_standard}) {
    const ThrowingRelay model{.throw_tau = 2.555, .fault = fault};
    const ErasedRelayModel erased = erase_relay(model);
    const MoreauResult r = simulate_moreau(erased, x0, horizon, mo);
    EXPECT_EQ(r.simulation.cause, TerminationCause::model_error);
    EXPECT_EQ(r.simulation.message, expected_message(fault, "relay flow: tau past its table"));
    // Samples at t_k = k h for k = 0 … 256: ⌈2.555 / 0.01⌉ = 256.
    ASSERT_EQ(r.simulation.arc.size(), 257u);
    EXPECT_EQ(r.simulation.arc.t(256), 256 * 0.01);
    EXPECT_EQ(r.simulation.stats.steps, 256);
  }
}

TEST(ModelFault, OneThrowingStateDoesNotStopAMoreauEnsemble) {
  // τ0 = 3 is past throw_tau: that run throws at its first step (x0 alone);
  // the others never reach τ = 2.555 in [0, 2] and complete.
  const ThrowingRelay model{.throw_tau = 2.555, .fault = Fault::non_standard};
  const ErasedRelayModel erased = erase_relay(model);
  const std::vector<std::vector<double>> states{{0.0, 1.0}, {3.0, 1.0}, {0.5, -1.0}};
  const auto results = simulate_moreau_ensemble(erased, states, Horizon{.t0 = 0.0, .t = 2.0},
                                                {.h = 0.01, .variant = MoreauVariant::prox}, 2);
  ASSERT_EQ(results.size(), 3u);
  EXPECT_EQ(results[0].simulation.cause, TerminationCause::t_reached);
  EXPECT_EQ(results[1].simulation.cause, TerminationCause::model_error);
  EXPECT_EQ(results[1].simulation.message, kNonStandard);
  EXPECT_EQ(results[1].simulation.arc.size(), 1u);
  EXPECT_EQ(results[2].simulation.cause, TerminationCause::t_reached);
}

}  // namespace
}  // namespace hybrid
