// Uses every installed target: a model from hybrid::models, the CVODE
// simulate from hybrid::solvers, the invariant check from
// hybrid::verification. First impact of a ball dropped from 1 m:
// t1 = sqrt(2/9.81) = 0.45152...
#include <cstdio>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/verification/arc_invariants.hpp"

int main() {
  const hybrid::models::BouncingBall ball;
  const auto r = hybrid::simulate(ball, hybrid::Vec<2>{1.0, 0.0}, hybrid::Horizon{.t = 10.0, .j = 3});
  const auto check = hybrid::verification::check_arc_invariants(r.arc, ball);
  if (!check.ok()) {
    std::printf("%s", check.summary().c_str());
    return 1;
  }
  std::printf("consumer: %ld jumps, first at %.4f\n", r.arc.jump_count(), r.arc.jump_times().at(0));
  return 0;
}
