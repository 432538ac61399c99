// Refinement ladder of the Moreau variants on pid-coulomb (17), ψ ≡ 0, from
// x0 = (2, 0, 0) over [0, 20], against the semi-analytic solution
// (verification/coulomb_reference.hpp: matrix exponentials in slip, exact
// ramps in stick), independent of any time-stepping.
//
// Error e(h) = max over the nodes t_k = k h of |x_k − x(t_k)|_∞; observed
// order log10(e(h) / e(h/10)) for h = 1e-2 → 1e-3 → 1e-4.
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/coulomb_reference.hpp"

namespace hybrid {
namespace {

double ladder_error(const verification::CoulombPidReference& ref, MoreauVariant variant, double h) {
  const models::PidLoop loop;
  const auto r = simulate_moreau(loop, Vec<3>{2.0, 0.0, 0.0}, Horizon{.t = 20.0},
                                 {.h = h, .variant = variant, .theta = 0.5, .fixed_point_tolerance = 1e-14});
  const auto& arc = r.simulation.arc;
  double worst = 0.0;
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const Eigen::Vector3d exact = ref.state_at(std::min(arc.t(k), ref.t_end()));
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(arc.x(k)[i] - exact[i]));
  }
  return worst;
}

struct Ladder {
  double e2, e3, e4;
  double order_low() const { return std::log10(e2 / e3); }
  double order_high() const { return std::log10(e3 / e4); }
};

Ladder ladder(MoreauVariant variant) {
  const verification::CoulombPidReference ref({}, Eigen::Vector3d(2.0, 0.0, 0.0), 20.0);
  return {ladder_error(ref, variant, 1e-2), ladder_error(ref, variant, 1e-3), ladder_error(ref, variant, 1e-4)};
}

TEST(MoreauConvergence, FirstOrderForAlgorithm1AndProx) {
  for (MoreauVariant v : {MoreauVariant::algorithm1, MoreauVariant::prox}) {
    const Ladder l = ladder(v);
    std::printf("%s: e(1e-2) = %.3e, e(1e-3) = %.3e, e(1e-4) = %.3e, orders %.3f, %.3f\n",
                std::string(to_string(v)).c_str(), l.e2, l.e3, l.e4, l.order_low(), l.order_high());
    // The window [0.9, 1.1] for the observed order of a first-order
    // scheme (docs/numerics.md: order 1 is what dry friction shows).
    EXPECT_GE(l.order_low(), 0.9);
    EXPECT_LE(l.order_low(), 1.1);
    EXPECT_GE(l.order_high(), 0.9);
    EXPECT_LE(l.order_high(), 1.1);
  }
}

TEST(MoreauConvergence, SecondOrderForThetaOneHalf) {
  const Ladder l = ladder(MoreauVariant::theta);
  std::printf("theta 1/2: e(1e-2) = %.3e, e(1e-3) = %.3e, e(1e-4) = %.3e, orders %.3f, %.3f\n", l.e2, l.e3, l.e4,
              l.order_low(), l.order_high());
  EXPECT_GE(l.order_low(), 1.8);
  EXPECT_GE(l.order_high(), 1.8);
}

}  // namespace
}  // namespace hybrid
