// Interconnections: the two fireflies (expected times derived below) and two
// independent balls (per-subsystem jump counters).
#include <gtest/gtest.h>

#include <cmath>

#include "arc_assertions.hpp"
#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/fireflies.hpp"
#include "hybrid/simulate.hpp"

namespace hybrid {
namespace {

SimulationResult run(const Interconnection& net, const std::vector<double>& X0, const Horizon& h,
                     const SimulationOptions& o) {
  CvodeIntegrator cvode;
  return simulate_erased(net.model(), X0, h, o, cvode);
}

// Derivation (ε = 0.3, τ(0) = (0.5, 0), τ' = 1 for both). When one timer
// reaches 1 it resets, the other goes to (1 + ε)τ (or resets too if that is
// ≥ 1). Writing (a, b) for the timers just after each jump:
//   t = 0.5:          (0, 0.65)            firefly 1 flashes; 1.3·0.5
//   t = 0.5 + 0.35    = 0.85:   (0.455, 0) 1.3·0.35
//   t = 0.85 + 0.545  = 1.395:  (0, 0.7085)            1.3·0.545
//   t = 1.395 + 0.2915 = 1.6865: (0.37895, 0)          1.3·0.2915
//   t = 1.6865 + 0.62105 = 2.30755: (0, 0.807365)      1.3·0.62105
//   t = 2.30755 + 0.192635 = 2.500185: (0.2504255, 0)  1.3·0.192635
//   t = 2.500185 + 0.7495745 = 3.2497595: (0, 0.97444685)
//   t = 3.2497595 + 0.02555315 = 3.27531265: (0.033219095, 0)
//   t = 3.27531265 + 0.966780905 = 4.242093555: firefly 2 is at 0.966780905,
//       1.3 times that is ≥ 1, so both reset: (0, 0), synchronized; then both
//       flash together every time unit: 5.242093555, 6.242093555.
TEST(Interconnection, FirefliesSynchronizeAtTheDerivedTimes) {
  const Interconnection net = models::make_fireflies(0.3);
  const auto X0 = net.initial_state({{0.5}, {0.0}});
  const auto r = run(net, X0, Horizon{.t = 7.0}, {.rtol = 1e-10, .atol = 1e-12});
  const std::vector<double> expected{0.5,       0.85,       1.395,       1.6865,      2.30755,    2.500185,
                                     3.2497595, 3.27531265, 4.242093555, 5.242093555, 6.242093555};
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), expected.size()) << r.message;
  // 1e-8: τ' = 1 is integrated exactly; the error is event bracketing
  // (~1e-15 s) accumulated over 11 jumps, far below the bound.
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], expected[k], 1e-8) << "jump " << k + 1;
  // After 4.242093555 both timers are equal: synchronized.
  const auto idx = r.arc.jump_sample_indices();
  for (std::size_t k = 8; k < idx.size(); ++k) {
    const auto x = r.arc.x(idx[k] + 1);
    EXPECT_EQ(x[0], 0.0);
    EXPECT_EQ(x[1], 0.0);
  }
  // Both fireflies take part in every composite jump (one flashes, the other
  // is pushed), so j_1 = j_2 = j.
  const auto end = r.arc.x(r.arc.size() - 1);
  EXPECT_EQ(end[net.counter_index(0)], 11.0);
  EXPECT_EQ(end[net.counter_index(1)], 11.0);
  EXPECT_EQ(r.arc.component_names()[0], "tau1");
  test_support::expect_arc_invariants(r, net.model());
}

// Two balls with no inputs: composite jumps are the union of their impacts,
// and each counter counts its own ball's impacts only.
struct Ball {
  static constexpr int dim = 2, inputs = 0, outputs = 0;
  double restitution;
  Vec<2> flow(const Vec<2>& x, const Eigen::Matrix<double, 0, 1>&) const { return {x[1], -9.81}; }
  Vec<2> jump(const Vec<2>& x, const Eigen::Matrix<double, 0, 1>&) const { return {0.0, -restitution * x[1]}; }
  Eigen::Matrix<double, 0, 1> output(const Vec<2>&) const { return {}; }
  StateSet flow_set() const { return at_least(0, 0.0); }
  StateSet jump_set() const { return at_most(0, 0.0) && at_most(1, 0.0); }
};

TEST(Interconnection, IndependentSubsystemsKeepTheirOwnJumpCounters) {
  Interconnection net;
  net.add(make_subsystem("a", Ball{.restitution = 0.8}));
  net.add(make_subsystem("b", Ball{.restitution = 0.5}));
  // T = 1.5 stays clear of ball b's Zeno time 3 t1 = 1.92 (λ = 0.5, h0 = 2).
  const auto r =
      run(net, net.initial_state({{1.0, 0.0}, {2.0, 0.0}}), Horizon{.t = 1.5}, {.rtol = 1e-10, .atol = 1e-12});
  // Closed form per ball: impacts at t1 + Σ 2 λ^i v1 / g (bouncing_ball_test).
  auto impacts = [](double h0, double lambda, double T) {
    std::vector<double> out;
    const double t1 = std::sqrt(2.0 * h0 / 9.81), v1 = 9.81 * t1;
    for (double t = t1, v = v1; t <= T; v *= lambda, t += 2.0 * v / 9.81) out.push_back(t);
    return out;
  };
  const auto ta = impacts(1.0, 0.8, 1.5), tb = impacts(2.0, 0.5, 1.5);
  ASSERT_EQ(ta.size(), 2u);  // 0.4515, 1.1740
  ASSERT_EQ(tb.size(), 2u);  // 0.6386, 1.2772
  const auto end = r.arc.x(r.arc.size() - 1);
  EXPECT_EQ(end[net.counter_index(0)], static_cast<double>(ta.size()));
  EXPECT_EQ(end[net.counter_index(1)], static_cast<double>(tb.size()));
  EXPECT_EQ(r.arc.jump_count(), static_cast<long>(ta.size() + tb.size()));  // never simultaneous here
  std::vector<double> all = ta;
  all.insert(all.end(), tb.begin(), tb.end());
  std::sort(all.begin(), all.end());
  const auto times = r.arc.jump_times();
  ASSERT_EQ(times.size(), all.size());
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_NEAR(times[k], all[k], 1e-8);
  test_support::expect_arc_invariants(r, net.model());
}

TEST(Interconnection, WiringErrorsAreReported) {
  Interconnection net;
  const int a = net.add(make_subsystem("a", models::Firefly{}));
  EXPECT_THROW(net.model(), InvalidArgument);  // input 0 of a is not wired
  EXPECT_THROW(net.connect(a, 1, a, 0), InvalidArgument);
  EXPECT_THROW(net.connect(a, 0, 3, 0), InvalidArgument);
  net.connect(a, 0, a, 0);
  EXPECT_THROW(net.connect(a, 0, a, 0), InvalidArgument);  // wired twice
  EXPECT_NO_THROW(net.model());
}

}  // namespace
}  // namespace hybrid
