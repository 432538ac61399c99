// Parallel ensemble speed-up: 10 000 initial conditions of reset-pid-coulomb
// (30) on a 100 × 100 grid (σ0, φ0) ∈ [−2, 2]², v0 = τ0 = 0, over [0, 60]
// at h = 1e-3 (6e4 steps each, 6e8 in all), one sample in 1000 kept, on 1
// thread and on all cores. Outside the timed region, the all-cores results
// are checked to be bit-for-bit those of one thread (sample count and final
// state of every run); a mismatch fails the benchmark with an error. Run:
//   build/release/bench/hybrid_bench --benchmark_filter=Ensemble
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <chrono>
#include <thread>
#include <vector>

#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/ensemble.hpp"

namespace {

std::vector<std::vector<double>> grid(int side) {
  std::vector<std::vector<double>> x0;
  x0.reserve(static_cast<std::size_t>(side) * side);
  for (int a = 0; a < side; ++a) {
    for (int b = 0; b < side; ++b) {
      x0.push_back({-2.0 + 4.0 * a / (side - 1), -2.0 + 4.0 * b / (side - 1), 0.0, 0.0});
    }
  }
  return x0;
}

const hybrid::Horizon kHorizon{.t = 60.0};
const hybrid::MoreauOptions kOptions{.h = 1e-3, .sample_every = 1000};

// What must not depend on the thread count, per run: the sample count and
// the bits of the final state.
std::vector<double> signature(const std::vector<hybrid::MoreauResult>& results) {
  std::vector<double> s;
  for (const auto& r : results) {
    const auto& arc = r.simulation.arc;
    s.push_back(static_cast<double>(arc.size()));
    for (double v : arc.x(arc.size() - 1)) s.push_back(v);
  }
  return s;
}

// The one-thread signature, kept from the 1-thread benchmark (or computed
// once, untimed, when only the all-cores one runs).
std::vector<double>& reference() {
  static std::vector<double> s;
  return s;
}

// CPU seconds used by this process (all threads).
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// threads = 0: all cores (std::thread::hardware_concurrency()).
void EnsembleResetPidCoulomb(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const hybrid::models::ResetPidLoop loop;
  const auto relay = hybrid::erase_relay(loop);
  const auto x0 = grid(100);
  long steps = 0, jumps = 0;
  std::vector<double> sig;
  double cpu = 0.0, wall = 0.0;
  for (auto _ : state) {
    const double cpu0 = process_cpu_seconds();
    const auto wall0 = std::chrono::steady_clock::now();
    auto r = hybrid::simulate_moreau_ensemble(relay, x0, kHorizon, kOptions, threads);
    cpu += process_cpu_seconds() - cpu0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    state.PauseTiming();
    steps = jumps = 0;
    for (const auto& run : r) {
      steps += run.simulation.stats.steps;
      jumps += static_cast<long>(run.simulation.events.size());
    }
    sig = signature(r);
    state.ResumeTiming();
  }
  if (threads == 1) {
    reference() = sig;
  } else {
    if (reference().empty())
      reference() = signature(hybrid::simulate_moreau_ensemble(relay, x0, kHorizon, kOptions, 1));
    // Compared with ==, NaN-free (every final state is finite).
    if (sig != reference()) state.SkipWithError("results on several threads differ from one thread");
  }
  state.counters["threads"] = threads == 0 ? static_cast<double>(std::thread::hardware_concurrency()) : threads;
  state.counters["jumps"] = static_cast<double>(jumps);
  // Cores this process actually got: ≈ threads on an idle machine; less when
  // other processes compete for the cores (then the speed-up is capped too).
  state.counters["cores_used"] = wall > 0.0 ? cpu / wall : 0.0;
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(steps) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// Real time, not CPU time of the main thread: the workers' time is the point.
BENCHMARK(EnsembleResetPidCoulomb)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
