// "No heap allocation per step": this executable replaces operator new with
// a counting one (its own binary, so no other suite is affected) and checks
// that the number of allocations of a run does not grow with the number of
// steps: a run of 10× the steps allocates exactly as often.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace {
long allocations = 0;
}

void* operator new(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hybrid {
namespace {

template <class F>
long count(F&& f) {
  const long before = allocations;
  f();
  return allocations - before;
}

TEST(NoAllocationPerStep, MoreauVariants) {
  const models::PidLoop loop;  // no jumps: every allocation is per run
  const auto relay = erase_relay(loop);
  const double x0[3] = {2.0, 0.0, 0.0};
  for (MoreauVariant v : {MoreauVariant::algorithm1, MoreauVariant::prox, MoreauVariant::theta}) {
    const MoreauOptions o{.h = 1e-4, .variant = v};
    const long short_run = count([&] { simulate_moreau(relay, x0, Horizon{.t = 1.0}, o); });
    const long long_run = count([&] { simulate_moreau(relay, x0, Horizon{.t = 10.0}, o); });
    EXPECT_EQ(short_run, long_run) << to_string(v) << ": 1e4 vs 1e5 steps";
  }
}

struct Oscillator {
  static constexpr int dim = 2;
  Vec<2> flow(const Vec<2>& x) const { return {x[1], -x[0]}; }
  Vec<2> jump(const Vec<2>& x) const { return x; }
  StateSet flow_set() const { return at_least(0, -10.0); }
  StateSet jump_set() const { return at_least(0, 10.0); }
};

TEST(NoAllocationPerStep, EventDrivenFlowWithoutStoredSteps) {
  // The event-driven engine with CVODE: a flow with no events and
  // store_steps = false allocates the same for 10× the steps.
  CvodeIntegrator cvode;
  const SimulationOptions o{.max_step = 1e-3, .store_steps = false};
  simulate_with(Oscillator{}, Vec<2>{1.0, 0.0}, Horizon{.t = 0.1}, o, cvode);  // warm up CVODE's memory
  const long short_run = count([&] { simulate_with(Oscillator{}, Vec<2>{1.0, 0.0}, Horizon{.t = 1.0}, o, cvode); });
  const long long_run = count([&] { simulate_with(Oscillator{}, Vec<2>{1.0, 0.0}, Horizon{.t = 10.0}, o, cvode); });
  EXPECT_EQ(short_run, long_run) << "1e3 vs 1e4 CVODE steps";
}

}  // namespace
}  // namespace hybrid
