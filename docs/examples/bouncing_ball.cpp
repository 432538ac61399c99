// The user guide's first example: a model in a few lines, simulated with
// CVODE event location. Prints the impact times.
#include <cstdio>

#include "hybrid/simulate.hpp"

using namespace hybrid;

struct BouncingBall {
  static constexpr int dim = 2;
  enum { height, velocity };
  static constexpr std::array<std::string_view, dim> components{"height", "velocity"};
  double gravity = 9.81, restitution = 0.8;

  Vec<2> flow(const Vec<2>& x) const { return {x[velocity], -gravity}; }
  Vec<2> jump(const Vec<2>& x) const { return {0.0, -restitution * x[velocity]}; }
  Set<2> flow_set() const { return at_least(height, 0.0); }
  Set<2> jump_set() const { return at_most(height, 0.0) && at_most(velocity, 0.0); }
};

int main() {
  const auto sol = simulate(BouncingBall{}, {1.0, 0.0}, Horizon{.t = 10, .j = 5});
  int k = 0;
  for (double t : sol.arc.jump_times()) std::printf("impact %d at t = %.6f\n", ++k, t);
  std::printf("ended: %s (%s)\n", std::string(to_string(sol.cause)).c_str(), sol.message.c_str());
  sol.arc.write_csv("ball.csv");  // t, j, height, velocity: hybridsim plot reads it
}
