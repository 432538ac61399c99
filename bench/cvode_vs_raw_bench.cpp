// What hybrid::simulate costs over a program that drives CVODE by hand, on
// the bouncing ball from (1, 0) to 20 jumps (the run ends at the 21st
// impact with j_reached): BDF, dense linear solver, rtol 1e-8, atol 1e-10,
// rootfinding on h (falling), CVodeReInit after each impact with
// (h, v) → (0, −0.8 v). Every run creates its own SUNDIALS context and CVODE
// memory on both sides (hybrid::simulate builds a CvodeIntegrator per call).
//
// Two pairings, like for like:
//   events_only  library with store_steps = false  vs raw CV_NORMAL (returns
//                only at roots)
//   every_step   library with its defaults (store_steps = true: every
//                accepted step is a sample)  vs raw CV_ONE_STEP storing
//                (t, h, v) after every step
// Before timing, each raw program's impact times are checked against the
// library's (1e-6); a mismatch skips the benchmark with an error. Run:
//   build/release/bench/hybrid_bench --benchmark_filter=CvodeVsRaw
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <string>
#include <vector>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/sundials_compat.hpp"

namespace {

constexpr double kGravity = 9.81, kRestitution = 0.8;
constexpr double kRtol = 1e-8, kAtol = 1e-10;
constexpr double kTEnd = 10.0;  // beyond the Zeno time (≈ 4.06): the jump limit ends the run
constexpr long kJumps = 20;

// ---------------------------------------------------------------------------
// The raw program: the CVODE C API and nothing else.
namespace raw {

int rhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
  const double* x = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  d[0] = x[1];
  d[1] = -kGravity;
  return 0;
}

int guard(sunrealtype, N_Vector y, sunrealtype* g, void*) {
  g[0] = N_VGetArrayPointer(y)[0];  // height
  return 0;
}

struct Result {
  std::vector<double> impacts;  // all kJumps + 1 impact times (the last one is not applied)
  std::vector<double> samples;  // every_step: t, h, v per step
  long steps = 0, rhs_evaluations = 0, guard_evaluations = 0;  // summed over restarts (CVodeReInit resets them)
  bool ok = true;
};

Result bouncing_ball(bool every_step) {
  Result out;
  SUNContext ctx = nullptr;
  hybrid::sundials::create_context(&ctx);  // SUNContext_Create(NULL, &ctx) on 6.x
  N_Vector y = N_VNew_Serial(2, ctx);
  double* x = N_VGetArrayPointer(y);
  x[0] = 1.0;
  x[1] = 0.0;
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rhs, 0.0, y);
  CVodeSStolerances(mem, kRtol, kAtol);
  SUNMatrix A = SUNDenseMatrix(2, 2, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeRootInit(mem, 1, guard);
  int direction = -1;  // only falling crossings: the restart at h = 0 moving up is none
  CVodeSetRootDirection(mem, &direction);
  CVodeSetNoInactiveRootWarn(mem);  // h = 0 exactly after each restart
  CVodeSetMaxNumSteps(mem, 100000);
  if (every_step) out.samples.reserve(4096);

  double t = 0.0;
  auto add_stats = [&] {
    long v = 0;
    CVodeGetNumSteps(mem, &v);
    out.steps += v;
    CVodeGetNumRhsEvals(mem, &v);
    out.rhs_evaluations += v;
    CVodeGetNumLinRhsEvals(mem, &v);
    out.rhs_evaluations += v;
    CVodeGetNumGEvals(mem, &v);
    out.guard_evaluations += v;
  };
  for (;;) {
    const int flag = CVode(mem, kTEnd, y, &t, every_step ? CV_ONE_STEP : CV_NORMAL);
    if (flag < 0) {
      out.ok = false;
      break;
    }
    if (every_step) {
      out.samples.push_back(t);
      out.samples.push_back(x[0]);
      out.samples.push_back(x[1]);
    }
    if (flag == CV_ROOT_RETURN) {
      out.impacts.push_back(t);
      if (static_cast<long>(out.impacts.size()) > kJumps) break;  // the jump limit
      x[0] = 0.0;
      x[1] = -kRestitution * x[1];
      add_stats();
      CVodeReInit(mem, t, y);
    } else if (t >= kTEnd) {
      break;
    }
  }
  add_stats();
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  CVodeFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

}  // namespace raw

// ---------------------------------------------------------------------------
// The library.

hybrid::SimulationResult library_run(bool every_step) {
  const hybrid::models::BouncingBall ball;
  hybrid::SimulationOptions o{.method = hybrid::FlowMethod::bdf, .rtol = kRtol, .atol = kAtol};
  o.store_steps = every_step;
  return hybrid::simulate(ball, hybrid::Vec<2>{1.0, 0.0}, hybrid::Horizon{.t = kTEnd, .j = kJumps}, o);
}

// Empty when both found the same impacts within 1e-6; else the reason.
std::string compare(const hybrid::SimulationResult& lib, const raw::Result& r, double& worst) {
  if (!r.ok) return "the raw program's CVode call failed";
  if (lib.cause != hybrid::TerminationCause::j_reached) return "the library run did not end at the jump limit";
  std::vector<double> lib_impacts;
  for (const auto& e : lib.events) lib_impacts.push_back(e.t);
  lib_impacts.push_back(lib.arc.end_time().t);  // the impact that found j at its limit
  if (lib_impacts.size() != r.impacts.size()) {
    return "impact counts differ: library " + std::to_string(lib_impacts.size()) + ", raw " +
           std::to_string(r.impacts.size());
  }
  worst = 0.0;
  for (std::size_t k = 0; k < r.impacts.size(); ++k) worst = std::max(worst, std::abs(lib_impacts[k] - r.impacts[k]));
  if (!(worst <= 1e-6)) return "impact times differ by " + std::to_string(worst);
  return {};
}

void impacts_counter(benchmark::State& state) {
  state.counters["impacts_per_s"] = benchmark::Counter(
      static_cast<double>(kJumps + 1) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The work of one run, the same counters on both sides.
void work_counters(benchmark::State& state, long steps, long rhs, long guards, long samples) {
  impacts_counter(state);
  state.counters["cvode_steps"] = static_cast<double>(steps);
  state.counters["rhs_evals"] = static_cast<double>(rhs);
  state.counters["g_evals"] = static_cast<double>(guards);  // calls of the guard function (CVODE's count)
  state.counters["samples"] = static_cast<double>(samples);
}

void CvodeVsRawLibrary(benchmark::State& state, bool every_step) {
  long steps = 0, rhs = 0, guards = 0, samples = 0;
  for (auto _ : state) {
    auto r = library_run(every_step);
    steps = r.stats.steps;
    rhs = r.stats.rhs_evaluations;
    guards = r.stats.guard_evaluations;
    samples = static_cast<long>(r.arc.size());
    benchmark::DoNotOptimize(r);
  }
  work_counters(state, steps, rhs, guards, samples);
}

void CvodeVsRawRaw(benchmark::State& state, bool every_step) {
  double worst = 0.0;
  const std::string why = compare(library_run(every_step), raw::bouncing_ball(every_step), worst);
  if (!why.empty()) {
    state.SkipWithError(("raw program and library disagree: " + why).c_str());
    return;
  }
  long steps = 0, rhs = 0, guards = 0, samples = 0;
  for (auto _ : state) {
    auto r = raw::bouncing_ball(every_step);
    steps = r.steps;
    rhs = r.rhs_evaluations;
    guards = r.guard_evaluations;
    samples = static_cast<long>(r.samples.size() / 3);
    benchmark::DoNotOptimize(r);
  }
  work_counters(state, steps, rhs, guards, samples);
  state.counters["impact_time_diff"] = worst;
}

BENCHMARK_CAPTURE(CvodeVsRawLibrary, events_only, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(CvodeVsRawRaw, events_only, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(CvodeVsRawLibrary, every_step, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(CvodeVsRawRaw, every_step, true)->Unit(benchmark::kMicrosecond);

}  // namespace
