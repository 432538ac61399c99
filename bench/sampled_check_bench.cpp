// The sampled certificate checks of `hybridsim check`, whole (sampling C and
// D, the flow and jump conditions, the counterexample refinement, the JSON),
// 100 000 samples per set, for the paper's pairings; and the same with
// --no-refine, so the refinement's own cost is the ratio of the two rows;
// and `check --prove` (the declaration compared on 20 000 samples per set,
// then the branch and bound on the whole box) for the paper's proved
// pairings, next to the sampled rows.
// Run:
//   build/release/bench/hybrid_bench --benchmark_filter=SampledCheck
#include <benchmark/benchmark.h>

#include <sstream>
#include <string>
#include <vector>

#include "hybridsim/check_command.hpp"

namespace {

void check(benchmark::State& state, const char* model, const char* certificate, bool refine) {
  hybridsim::CheckArguments a;
  a.model = model;
  a.lyapunov = certificate;
  a.samples = 100000;
  a.no_refine = !refine;
  for (auto _ : state) {
    std::ostringstream out;
    const int status = hybridsim::run_check(a, out);
    benchmark::DoNotOptimize(status);
    if (out.str().empty()) state.SkipWithError("no report");
  }
  state.counters["samples_per_set"] = static_cast<double>(a.samples);
}

void BM_SampledCheck_Vbar27_hdelta_coulomb(benchmark::State& s) { check(s, "hdelta-coulomb", "Vbar27", true); }
void BM_SampledCheck_Vbar27_hdelta_coulomb_NoRefine(benchmark::State& s) {
  check(s, "hdelta-coulomb", "Vbar27", false);
}
void BM_SampledCheck_Ve47_hdelta_reset_stribeck(benchmark::State& s) {
  check(s, "hdelta-reset-stribeck", "Ve47", true);
}
void BM_SampledCheck_Ve47_hdelta_reset_stribeck_NoRefine(benchmark::State& s) {
  check(s, "hdelta-reset-stribeck", "Ve47", false);
}
void BM_SampledCheck_V25_reset_pid_coulomb(benchmark::State& s) { check(s, "reset-pid-coulomb", "V25", true); }
void BM_SampledCheck_V25_reset_pid_coulomb_NoRefine(benchmark::State& s) {
  check(s, "reset-pid-coulomb", "V25", false);
}

void prove(benchmark::State& state, const char* model, const char* certificate) {
  hybridsim::CheckArguments a;
  a.model = model;
  a.lyapunov = certificate;
  a.samples = 20000;
  a.prove = true;
  for (auto _ : state) {
    std::ostringstream out;
    const int status = hybridsim::run_check(a, out);
    benchmark::DoNotOptimize(status);
    if (status != 0) state.SkipWithError("not proved");
  }
}

void BM_Prove_Vbar27_hdelta_coulomb(benchmark::State& s) { prove(s, "hdelta-coulomb", "Vbar27"); }
void BM_Prove_Ve47_hdelta_reset_stribeck(benchmark::State& s) { prove(s, "hdelta-reset-stribeck", "Ve47"); }
void BM_Prove_V25_reset_pid_coulomb(benchmark::State& s) { prove(s, "reset-pid-coulomb", "V25"); }

}  // namespace

BENCHMARK(BM_Prove_Vbar27_hdelta_coulomb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Prove_Ve47_hdelta_reset_stribeck)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Prove_V25_reset_pid_coulomb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampledCheck_Vbar27_hdelta_coulomb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampledCheck_Vbar27_hdelta_coulomb_NoRefine)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampledCheck_Ve47_hdelta_reset_stribeck)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampledCheck_Ve47_hdelta_reset_stribeck_NoRefine)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampledCheck_V25_reset_pid_coulomb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampledCheck_V25_reset_pid_coulomb_NoRefine)->Unit(benchmark::kMillisecond);
