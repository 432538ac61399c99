// What hybrid::simulate costs over a program that drives CVODE by hand, on
// the automaton H_δ (23) (hdelta-coulomb, x̄ = (σ, φ, v, q, τ), Table 1
// gains, F = F_s = 1, δ = 0.01) from (2, 0, 0, 0, 2δ) over [0, 30]:
// BDF, dense linear solver, rtol 1e-8, atol 1e-10, the library's options
// with Priority::model (the automaton's own rule: flow on C ∩ D). From this
// state the loop sticks, slips, sticks, ... : 7 jumps in [0, 30] (g₁ at
// t = 0.5 exactly, then g₀, g₋₁, g₀, g₁, g₀, g₋₁).
//
// The raw program implements the automaton as a user of the CVODE C API
// would: the state is x̄ as (23) writes it (q included, q' = 0, so both
// sides integrate the same 5-vector and take the same CVODE steps), the mode
// is read from q, and CVODE's rootfinding watches the guards of the current
// mode only:
//   slip (q = ±1):  q v            falling   (C_slip: q v ≥ 0 ends; D₀: v = 0)
//   stick (q = 0):  φ − F_s        rising    (C_stick: φ ≤ F_s ends; D₁)
//                   φ + F_s        falling   (C_stick: φ ≥ −F_s ends; D₋₁)
// At a root it applies the jump map (23e) by hand — g₀: q ← 0 (after
// checking q φ ≤ F_s, D₀); g_{±1}: q ← sign φ, τ ← 0 (after checking the
// dwell τ ≥ δ of D_{±1}, with the library's relative slack 1e-9 and
// set_tolerance 1e-9) — and restarts CVODE there (CVodeReInit, CVodeRootInit
// for the new mode's guards, the stop time t = 30 again). A root that does
// not satisfy its jump set is a solution end the program does not expect: it
// fails (ok = false), and so does the check below.
//
// Two pairings, as for the bouncing ball (cvode_vs_raw_bench.cpp):
//   events_only  library with store_steps = false  vs raw CV_NORMAL
//   every_step   library defaults (every accepted step stored) vs raw
//                CV_ONE_STEP storing (t, x̄) after every step
// Before timing, the raw program's jump times and final state are checked
// against the library's (jump times within 1e-6, same count, final state
// within 1e-6); a mismatch skips the benchmark with an error. Run:
//   build/release/bench/hybrid_bench --benchmark_filter=HdeltaVsRaw
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/sundials_compat.hpp"

namespace {

constexpr double kRtol = 1e-8, kAtol = 1e-10;
constexpr double kTEnd = 30.0;
constexpr double kX0[5] = {2.0, 0.0, 0.0, 0.0, 0.02};  // (σ, φ, v, q, τ): stick, τ = 2δ

// ---------------------------------------------------------------------------
// The raw program: the CVODE C API, the automaton written out by hand.
namespace raw {

constexpr double kp = 3.0, ki = 4.0, kd = 6.4, Fs = 1.0, delta = 0.01;
constexpr double kSetTol = 1e-9;      // SimulationOptions::set_tolerance
constexpr double kTimerSlack = 1e-9;  // the automata's relative slack on τ

enum { sigma, phi, v, q, tau };

int rhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
  const double* x = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(ydot);
  d[sigma] = -ki * x[v];
  d[phi] = x[sigma] - kp * x[v];
  d[v] = -kd * x[v] + std::abs(x[q]) * x[phi] - x[q] * Fs;
  d[q] = 0.0;
  d[tau] = 1.0 - std::max(0.0, x[tau] / delta - 1.0);  // 1 − dz₁(τ/δ)
  return 0;
}

int slip_guard(sunrealtype, N_Vector y, sunrealtype* g, void*) {
  const double* x = N_VGetArrayPointer(y);
  g[0] = x[q] * x[v];
  return 0;
}

int stick_guards(sunrealtype, N_Vector y, sunrealtype* g, void*) {
  const double* x = N_VGetArrayPointer(y);
  g[0] = x[phi] - Fs;
  g[1] = x[phi] + Fs;
  return 0;
}

struct Result {
  std::vector<double> jumps;    // jump times
  std::vector<double> samples;  // every_step: t, x̄ per step
  double x_end[5] = {};
  long steps = 0, rhs_evaluations = 0;  // summed over restarts (CVodeReInit resets them)
  bool ok = true;
};

Result hdelta_coulomb(bool every_step) {
  Result out;
  SUNContext ctx = nullptr;
  hybrid::sundials::create_context(&ctx);
  N_Vector y = N_VNew_Serial(5, ctx);
  double* x = N_VGetArrayPointer(y);
  std::copy(kX0, kX0 + 5, x);
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rhs, 0.0, y);
  CVodeSStolerances(mem, kRtol, kAtol);
  SUNMatrix A = SUNDenseMatrix(5, 5, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetMaxNumSteps(mem, 100000);
  CVodeSetNoInactiveRootWarn(mem);  // a guard is zero right after each restart
  if (every_step) out.samples.reserve(6 * 4096);

  int slip_direction[1] = {-1};
  int stick_directions[2] = {+1, -1};
  auto arm = [&] {  // the current mode's guards
    if (x[q] != 0.0) {
      CVodeRootInit(mem, 1, slip_guard);
      CVodeSetRootDirection(mem, slip_direction);
    } else {
      CVodeRootInit(mem, 2, stick_guards);
      CVodeSetRootDirection(mem, stick_directions);
    }
    CVodeSetStopTime(mem, kTEnd);
  };
  auto add_stats = [&] {
    long n = 0;
    CVodeGetNumSteps(mem, &n);
    out.steps += n;
    CVodeGetNumRhsEvals(mem, &n);
    out.rhs_evaluations += n;
    CVodeGetNumLinRhsEvals(mem, &n);
    out.rhs_evaluations += n;
  };

  arm();
  double t = 0.0;
  for (;;) {
    const int flag = CVode(mem, kTEnd, y, &t, every_step ? CV_ONE_STEP : CV_NORMAL);
    if (flag < 0) {
      out.ok = false;
      break;
    }
    if (every_step) {
      out.samples.push_back(t);
      out.samples.insert(out.samples.end(), x, x + 5);
    }
    if (flag == CV_ROOT_RETURN) {
      if (x[q] != 0.0) {  // slip ends at v = 0: D₀ needs q φ ≤ F_s
        if (!(Fs - x[q] * x[phi] >= -kSetTol)) {
          out.ok = false;
          break;
        }
        x[q] = 0.0;  // g₀
      } else {       // stick ends at |φ| = F_s: D_{±1} needs the dwell τ ≥ δ
        if (!(x[tau] - delta * (1.0 - kTimerSlack) >= -kSetTol)) {
          out.ok = false;
          break;
        }
        x[q] = x[phi] > 0.0 ? 1.0 : -1.0;  // g₁ / g₋₁
        x[tau] = 0.0;
      }
      out.jumps.push_back(t);
      add_stats();
      CVodeReInit(mem, t, y);
      arm();
    } else if (t >= kTEnd) {
      break;
    }
  }
  add_stats();
  std::copy(x, x + 5, out.x_end);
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
  const hybrid::models::HdeltaCoulomb h;
  hybrid::SimulationOptions o{
      .priority = hybrid::Priority::model, .method = hybrid::FlowMethod::bdf, .rtol = kRtol, .atol = kAtol};
  o.store_steps = every_step;
  const hybrid::Vec<5> x0{kX0[0], kX0[1], kX0[2], kX0[3], kX0[4]};
  return hybrid::simulate(h, x0, hybrid::Horizon{.t = kTEnd}, o);
}

bool check_parameters(const hybrid::models::HdeltaCoulomb& h) {
  return h.p.kp == raw::kp && h.p.ki == raw::ki && h.p.kd == raw::kd && h.p.Fs == raw::Fs && h.p.delta == raw::delta &&
         !h.slip_friction_is_Finf;
}

// Empty when both found the same jumps (count, times within 1e-6) and end
// in the same state (within 1e-6); else the reason.
std::string compare(const hybrid::SimulationResult& lib, const raw::Result& r, double& worst_t, double& worst_x) {
  if (!check_parameters(hybrid::models::HdeltaCoulomb{})) return "the raw program's constants are not the model's";
  if (!r.ok) return "the raw program failed (a CVode error or a root outside its jump set)";
  if (lib.cause != hybrid::TerminationCause::t_reached) return "the library run did not reach t = 30: " + lib.message;
  if (lib.events.size() != r.jumps.size()) {
    return "jump counts differ: library " + std::to_string(lib.events.size()) + ", raw " +
           std::to_string(r.jumps.size());
  }
  if (lib.events.size() < 4) return "fewer than 4 jumps: not the stick-slip run this benchmark is about";
  worst_t = 0.0;
  for (std::size_t k = 0; k < r.jumps.size(); ++k) worst_t = std::max(worst_t, std::abs(lib.events[k].t - r.jumps[k]));
  const auto xl = lib.arc.x(lib.arc.size() - 1);
  worst_x = 0.0;
  for (int i = 0; i < 5; ++i) worst_x = std::max(worst_x, std::abs(xl[i] - r.x_end[i]));
  if (!(worst_t <= 1e-6)) return "jump times differ by " + std::to_string(worst_t);
  if (!(worst_x <= 1e-6)) return "final states differ by " + std::to_string(worst_x);
  return {};
}

void HdeltaVsRawLibrary(benchmark::State& state, bool every_step) {
  long steps = 0, rhs = 0, samples = 0, jumps = 0;
  for (auto _ : state) {
    auto r = library_run(every_step);
    steps = r.stats.steps;
    rhs = r.stats.rhs_evaluations;
    samples = static_cast<long>(r.arc.size());
    jumps = static_cast<long>(r.events.size());
    benchmark::DoNotOptimize(r);
  }
  state.counters["cvode_steps"] = static_cast<double>(steps);
  state.counters["rhs_evals"] = static_cast<double>(rhs);
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["jumps"] = static_cast<double>(jumps);
}

void HdeltaVsRawRaw(benchmark::State& state, bool every_step) {
  double worst_t = 0.0, worst_x = 0.0;
  const std::string why = compare(library_run(every_step), raw::hdelta_coulomb(every_step), worst_t, worst_x);
  if (!why.empty()) {
    state.SkipWithError(("raw program and library disagree: " + why).c_str());
    return;
  }
  long steps = 0, rhs = 0, samples = 0, jumps = 0;
  for (auto _ : state) {
    auto r = raw::hdelta_coulomb(every_step);
    steps = r.steps;
    rhs = r.rhs_evaluations;
    samples = static_cast<long>(r.samples.size() / 6);
    jumps = static_cast<long>(r.jumps.size());
    benchmark::DoNotOptimize(r);
  }
  state.counters["cvode_steps"] = static_cast<double>(steps);
  state.counters["rhs_evals"] = static_cast<double>(rhs);
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["jumps"] = static_cast<double>(jumps);
  state.counters["jump_time_diff"] = worst_t;
  state.counters["final_diff"] = worst_x;
}

BENCHMARK_CAPTURE(HdeltaVsRawLibrary, events_only, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HdeltaVsRawRaw, events_only, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HdeltaVsRawLibrary, every_step, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(HdeltaVsRawRaw, every_step, true)->Unit(benchmark::kMicrosecond);

}  // namespace
