// Moreau time-stepping throughput on pid-coulomb (17) from (2, 0, 0) over
// [0, 20] at h = 1e-4 (2e5 steps), keeping every 100th sample. Run:
//   build/release/bench/hybrid_bench --benchmark_filter=Moreau
#include <benchmark/benchmark.h>

#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace {

void MoreauPidCoulomb(benchmark::State& state, hybrid::MoreauVariant variant) {
  const hybrid::models::PidLoop loop;
  const auto relay = hybrid::erase_relay(loop);
  const hybrid::MoreauOptions o{.h = 1e-4, .variant = variant, .sample_every = 100};
  const double x0[3] = {2.0, 0.0, 0.0};
  long steps = 0;
  for (auto _ : state) {
    auto r = hybrid::simulate_moreau(relay, x0, hybrid::Horizon{.t = 20.0}, o);
    steps = r.simulation.stats.steps;
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(MoreauPidCoulomb, prox, hybrid::MoreauVariant::prox)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(MoreauPidCoulomb, algorithm1, hybrid::MoreauVariant::algorithm1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(MoreauPidCoulomb, theta, hybrid::MoreauVariant::theta)->Unit(benchmark::kMillisecond);

}  // namespace
