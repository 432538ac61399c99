// Event-driven simulation cost per impact: bouncing ball, 10 impacts,
// rtol 1e-10 (the accuracy of the closed-form test). Run:
//   build/release/bench/hybrid_bench --benchmark_filter=BouncingBall
#include <benchmark/benchmark.h>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"

namespace {

void BouncingBallTenImpacts(benchmark::State& state, hybrid::FlowMethod method) {
  const hybrid::models::BouncingBall ball;
  hybrid::CvodeIntegrator cvode;  // re-used: CVodeReInit per segment, as in a parameter sweep
  const hybrid::SimulationOptions opts{.method = method, .rtol = 1e-10, .atol = 1e-12};
  long steps = 0;
  for (auto _ : state) {
    auto r = hybrid::simulate_with(ball, hybrid::Vec<2>{1.0, 0.0}, hybrid::Horizon{.t = 100, .j = 10}, opts, cvode);
    steps = r.stats.steps;
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["impacts_per_s"] = benchmark::Counter(10.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BouncingBallTenImpacts, bdf, hybrid::FlowMethod::bdf);
BENCHMARK_CAPTURE(BouncingBallTenImpacts, adams, hybrid::FlowMethod::adams);

}  // namespace
