// Data that depend on hybrid time (t, j), without a simulation: the model
// concept's forms of f and G, the erased thunks passing t and j, sets of
// (x, t, j) on the extended point, and interconnections with exogenous
// inputs u(t). Expected values are the formulas themselves, evaluated at
// chosen points (exact in floating point unless said otherwise).
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/interconnection.hpp"
#include "hybrid/simulate_with.hpp"
#include "hybrid/subsystems/linear_system.hpp"
#include "hybrid/subsystems/zero_order_hold.hpp"

namespace hybrid {
namespace {

struct OfX {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>& x) const { return -x; }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};
struct OfXT {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>&, double t) const { return Vec<1>{std::cos(t)}; }
  Vec<1> jump(const Vec<1>& x, double t, long j) const { return Vec<1>{x[0] + t * static_cast<double>(j)}; }
  StateSet flow_set() const { return time_at_most<dim>(2.0); }
  StateSet jump_set() const { return nowhere(); }
};
struct OfXTJ {
  static constexpr int dim = 1;
  Vec<1> flow(const Vec<1>& x, double t, long j) const { return Vec<1>{x[0] + t + static_cast<double>(j)}; }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};
// Two forms of f: which one is meant is ambiguous, so it is no model.
struct TwoFlows : OfX {
  Vec<1> flow(const Vec<1>& x) const { return x; }
  Vec<1> flow(const Vec<1>& x, double) const { return x; }
};

static_assert(HybridModel<OfX> && HybridModel<OfXT> && HybridModel<OfXTJ>);
static_assert(!HybridModel<TwoFlows>);
static_assert(flow_reads<OfX>() == FlowReads::x && flow_reads<OfXT>() == FlowReads::x_t &&
              flow_reads<OfXTJ>() == FlowReads::x_t_j);
static_assert(JumpReadsHybridTime<OfXT> && !JumpReadsHybridTime<OfX> && SingleValuedJump<OfXT>);

TEST(HybridTimeMaps, TheErasedThunksPassTAndJToTheFormTheModelDefines) {
  const double x[1] = {0.5};
  double dx[1] = {0.0};
  const OfX a;
  const ErasedModel ea = erase(a);
  ea.flow(ea.context, 7.0, 3, x, dx);
  EXPECT_EQ(dx[0], -0.5);  // f(x) = -x: t and j ignored
  EXPECT_FALSE(ea.sets_read_hybrid_time);

  const OfXT b;
  const ErasedModel eb = erase(b);
  eb.flow(eb.context, 0.3, 3, x, dx);
  EXPECT_EQ(dx[0], std::cos(0.3));
  std::vector<double> successors;
  eb.jump(eb.context, 1.5, 4, x, successors);
  ASSERT_EQ(successors.size(), 1u);
  EXPECT_EQ(successors[0], 0.5 + 1.5 * 4.0);
  EXPECT_TRUE(eb.sets_read_hybrid_time);  // C = {t <= 2}

  const OfXTJ c;
  const ErasedModel ec = erase(c);
  ec.flow(ec.context, 0.25, 2, x, dx);
  EXPECT_EQ(dx[0], 0.5 + 0.25 + 2.0);
}

TEST(HybridTimeSets, BoundsOfTAndJAreInlineBoundsOfTheExtendedPoint) {
  // State of 2 components: the extended point is (x0, x1, t, j).
  const StateSet s = time_at_least<2>(1.0) && jump_count_at_most<2>(3.0);
  EXPECT_TRUE(s.reads_hybrid_time());
  const double inside[4] = {9.0, -9.0, 1.5, 3.0}, early[4] = {9.0, -9.0, 0.5, 0.0}, late_j[4] = {0.0, 0.0, 2.0, 4.0};
  EXPECT_TRUE(s.contains(inside, 0.0));
  EXPECT_FALSE(s.contains(early, 0.0));
  EXPECT_FALSE(s.contains(late_j, 0.0));
  StateSet::BoundForm f;
  ASSERT_TRUE(s.bound_form(0, f));  // evaluated inline by the engine, no std::function
  EXPECT_EQ(f.component, 2);
  ASSERT_TRUE(s.bound_form(1, f));
  EXPECT_EQ(f.component, 3);
  EXPECT_EQ(s.describe({"p", "q"}), "(t >= 1 and j <= 3)");
  EXPECT_FALSE(at_least(0, 1.0).reads_hybrid_time());
}

TEST(HybridTimeSets, CallableAtomsOfXTJReadTheExtendedPoint) {
  // g = t - x - j, over a state of one component.
  const StateSet callable = StateSet::atom(
      "t - x - j >= 0", [](const Vec<1>& x, double t, long j) { return t - x[0] - static_cast<double>(j); });
  const StateSet raw = StateSet::atom(
      "raw", [](const double* x, double t, long j) { return t - x[0] - static_cast<double>(j); }, 1);
  for (const StateSet& s : {callable, raw}) {
    EXPECT_TRUE(s.reads_hybrid_time());
    const double p[3] = {0.25, 2.5, 2.0};
    EXPECT_EQ(s.atom_value(0, p), 2.5 - 0.25 - 2.0);
    EXPECT_NO_THROW(s.require_components(1, "model m: jump set D"));
  }
}

TEST(HybridTimeSets, AnAtomOfHybridTimeMustBeWrittenForTheModelsDimension) {
  // Written for 1 component, used with 2: its "t" would be the state's x[1].
  try {
    time_at_least<1>(0.0).require_components(2, "model m: flow set C");
    FAIL() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "model m: flow set C has the atom 't >= 0' of hybrid time written for a state of 1 components, but "
                 "the state has 2");
  }
  // A plain bound of component n is still a read past the state.
  EXPECT_THROW(at_least(1, 0.0).require_components(1, "model m: flow set C"), InvalidArgument);
  EXPECT_NO_THROW(time_at_least<1>(0.0).require_components(1, "model m: flow set C"));
}

// x' = u on a linear subsystem (A = 0, B = 1, C = 1) whose input is u(t).
TEST(ExogenousInputs, AnInputWiredToASignalOfTimeEntersTheFlow) {
  subsystems::LinearSystem<1, 1, 1> integrator;
  integrator.B << 1.0;
  integrator.C << 1.0;
  Interconnection net;
  const int k = net.add(make_subsystem("integrator", integrator));
  net.connect_input(k, 0, [](double t) { return std::cos(t); });
  const ErasedModel m = net.model();
  EXPECT_TRUE(m.sets_read_hybrid_time);  // u(t) may enter the sets over (x, u)
  const double X[2] = {0.0, 0.0};
  double dX[2] = {1.0, 1.0};
  m.flow(m.context, 0.5, 0, X, dX);
  EXPECT_EQ(dX[0], std::cos(0.5));
  EXPECT_EQ(dX[1], 0.0);  // the jump counter does not flow
}

TEST(ExogenousInputs, WiringMistakesAreRefusedByName) {
  subsystems::LinearSystem<1, 1, 1> plant;
  Interconnection net;
  const int k = net.add(make_subsystem("plant", plant));
  try {
    (void)net.model();
    FAIL() << "an unwired input was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "input 0 of subsystem plant is not connected");
  }
  EXPECT_THROW(net.connect_input(k, 0, {}), InvalidArgument);  // an empty signal
  EXPECT_THROW(net.connect_input(k, 1, [](double) { return 0.0; }), InvalidArgument);
  net.connect_input(k, 0, [](double) { return 0.0; });
  try {
    net.connect(k, 0, k, 0);
    FAIL() << "an input wired twice was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "connect: input 0 of plant is wired twice");
  }
}

TEST(ZeroOrderHold, HoldsItsSampleAndSamplesEveryPeriod) {
  const subsystems::ZeroOrderHold zoh{.period = 0.25};
  const Vec<2> x{0.7, 0.1};
  const Vec<1> u{-2.0};
  EXPECT_EQ(zoh.flow(x, u), (Vec<2>{0.0, 1.0}));   // h' = 0, τ' = 1
  EXPECT_EQ(zoh.jump(x, u), (Vec<2>{-2.0, 0.0}));  // h⁺ = u, τ⁺ = 0
  EXPECT_EQ(zoh.output(x)[0], 0.7);
  const double before[3] = {0.7, 0.2, -2.0}, due[3] = {0.7, 0.25, -2.0};  // z = (h, τ, u)
  EXPECT_TRUE(zoh.flow_set().contains(before, 0.0));
  EXPECT_FALSE(zoh.jump_set().contains(before, 0.0));
  EXPECT_TRUE(zoh.jump_set().contains(due, 0.0));
}

}  // namespace
}  // namespace hybrid
