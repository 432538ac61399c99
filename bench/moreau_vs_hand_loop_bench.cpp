// What the library's Moreau solver costs against the loop one would write by
// hand: pid-coulomb (17) from x0 = (2, 0, 0) and reset-pid-coulomb (30) from
// (2, 0, 0, 0), h = 1e-4 on [0, 20] (2e5 steps), one sample in 1000 kept.
//
// The hand loops use no library type: constants, doubles, a std::vector for
// the decimated samples (t, j, x, λ, as the library's arc and multiplier
// keep them). They repeat the library's arithmetic operation for operation
// (moreau_solver.cpp: step_physical, step_theta) so that both compute the
// same numbers; each checks its final state against the library once,
// outside the timed region, and the benchmark is skipped with an error if
// they differ by more than 1e-12 (a race between different computations
// would be worthless). Run:
//   build/release/bench/hybrid_bench --benchmark_filter=MoreauVsHand
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace {

// ---------------------------------------------------------------------------
// The hand-written side: Table 1 gains, m = 1, setpoint r = 0, Coulomb
// friction (ψ ≡ 0), α = 1, δ = 0.01 (the defaults of FrictionPidParameters;
// check_parameters() below makes sure they still are).
namespace hand {

constexpr double kp = 3.0, ki = 4.0, kd = 6.4, Fs = 1.0, m = 1.0, r = 0.0;
constexpr double alpha = 1.0, delta = 0.01;
constexpr double dt = 1e-4, t_end = 20.0;
constexpr long every = 1000;
constexpr double set_tol = 1e-9;  // MoreauOptions::set_tolerance
constexpr double fp_tol = 1e-12;  // MoreauOptions::fixed_point_tolerance
constexpr long fp_max = 100000;   // MoreauOptions::max_fixed_point_iterations
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The library's step count: N steps of exactly h.
long step_count() {
  const long n = static_cast<long>(std::ceil(t_end / dt - 1e-9));
  return n < 1 ? 1 : n;
}

// prox of a|·|: s = sat(w / a).
inline double relay_sign(double w, double a) {
  if (std::abs(w) <= a) return w / a;
  return w > 0.0 ? 1.0 : -1.0;
}

struct Output {
  int dim = 0;
  std::vector<double> samples;  // per sample: t, j, x[0..dim), λ
  long jumps = 0;
  long fp_iterations = 0;
  bool failed = false;  // algorithm1's fixed point did not converge
  void push(double t, long j, const double* x, double lambda) {
    samples.push_back(t);
    samples.push_back(static_cast<double>(j));
    samples.insert(samples.end(), x, x + dim);
    samples.push_back(lambda);
  }
  const double* last_state() const { return samples.data() + samples.size() - 1 - dim; }
};

// Algorithm 1 in physical coordinates (s, v, x_c), from and back to
// x = (σ, φ, v[, τ]): step_physical of moreau_solver.cpp, line by line.
template <bool FixedPoint, bool Timer>
inline double physical_step(const double* x, double* xn, bool& first, Output& out) {
  constexpr double kp_bar = m * kp, ki_bar = m * ki, kd_bar = m * kd, Fs_bar = m * Fs;
  const double sA = r - x[0] / ki;
  const double vA = x[2];
  double xc = ((kp / ki) * x[0] - x[1]) / ki;
  if (first) {  // line 1: s_A[0] = s_A[1] = s_0, so line 5 at k = 1 adds Δt (s_0 − r)
    xc += 0.5 * dt * ((sA - r) + (sA - r));
    first = false;
  }
  const double hv = 0.0;  // Coulomb: ψ ≡ 0
  const double free_v = vA + dt / m * (hv - kp_bar * (sA - r) - kd_bar * vA - ki_bar * xc);
  double lambda;
  if constexpr (FixedPoint) {
    constexpr double mu = m / (2.0 * dt);
    double lam = 0.0;
    for (long i = 1;; ++i) {
      const double v_iter = free_v + dt / m * lam;
      const double next = std::min(std::max(-Fs_bar, lam - mu * v_iter), Fs_bar);
      const double err = std::abs(next - lam);
      lam = next;
      ++out.fp_iterations;
      if (err < fp_tol) break;
      if (i >= fp_max) {
        out.failed = true;
        break;
      }
    }
    lambda = lam;
  } else {
    lambda = -Fs_bar * relay_sign(free_v, dt / m * Fs_bar);
  }
  const double vE = std::abs(lambda) < Fs_bar ? 0.0 : free_v + dt / m * lambda;
  const double sM = sA + 0.5 * dt * vA;
  const double sE = sM + 0.5 * dt * vE;
  const double xc_next = xc + 0.5 * dt * ((sA - r) + (sE - r));
  xn[0] = -ki * (sE - r);
  xn[1] = -kp * (sE - r) - ki * xc_next;
  xn[2] = vE;
  if constexpr (Timer) xn[3] = x[3] + dt * (1.0 - std::max(0.0, x[3] / delta - 1.0));  // τ' = 1 − dz₁(τ/δ)
  return lambda / m;
}

// pid-coulomb with the prox or Algorithm 1 step (D = ∅: no resets).
template <bool FixedPoint>
Output pid_physical() {
  const long steps = step_count();
  Output out;
  out.dim = 3;
  out.samples.reserve(static_cast<std::size_t>((steps / every + 16) * 6));
  double x[3] = {2.0, 0.0, 0.0}, xn[3];
  out.push(0.0, 0, x, nan);
  bool first = true;
  for (long k = 0; k < steps; ++k) {
    const double lambda = physical_step<FixedPoint, false>(x, xn, first, out);
    if (out.failed) return out;
    std::copy(xn, xn + 3, x);
    if ((k + 1) % every == 0 || k + 1 >= steps) out.push(static_cast<double>(k + 1) * dt, 0, x, lambda);
  }
  return out;
}

// The inverse of a 3×3 matrix the way Eigen's dynamic-size inverse() (the
// library's MatrixXd) computes it: LU with partial pivoting, then a unit
// lower and an upper triangular solve against P·I, column-oriented, dividing
// the pivot column and multiplying by reciprocals of U's diagonal exactly
// where Eigen does. A cofactor formula is just as correct but rounds M
// differently, and in stick phases (σ frozen, no contraction) that 1e-16
// difference accumulates over 2e5 steps to ~2e-11, past the 1e-12 check.
void invert3(const double a[3][3], double inv[3][3]) {
  double lu[3][3];
  int perm[3] = {0, 1, 2};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) lu[i][j] = a[i][j];
  }
  for (int k = 0; k < 3; ++k) {
    int p = k;
    for (int i = k + 1; i < 3; ++i) {
      if (std::abs(lu[i][k]) > std::abs(lu[p][k])) p = i;
    }
    if (lu[p][k] != 0.0) {
      if (p != k) {
        for (int j = 0; j < 3; ++j) std::swap(lu[k][j], lu[p][j]);
        std::swap(perm[k], perm[p]);
      }
      for (int i = k + 1; i < 3; ++i) lu[i][k] /= lu[k][k];
    }
    for (int i = k + 1; i < 3; ++i) {
      for (int j = k + 1; j < 3; ++j) lu[i][j] -= lu[i][k] * lu[k][j];
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) inv[i][j] = perm[i] == j ? 1.0 : 0.0;  // P·I
  }
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) {  // L y = P e_j, unit diagonal
      for (int i = k + 1; i < 3; ++i) inv[i][j] -= inv[k][j] * lu[i][k];
    }
    for (int k = 2; k >= 0; --k) {  // U x = y
      inv[k][j] *= 1.0 / lu[k][k];
      for (int i = 0; i < k; ++i) inv[i][j] -= inv[k][j] * lu[i][k];
    }
  }
}

// pid-coulomb with the θ-method, θ = ½: x₊ = M (x + h(1−θ)A x) − h F s M B,
// M = (I − hθA)⁻¹, s = sat(w / (h F (M B)_v)), w = (M (x + h(1−θ)Ax))_v.
// The loop is linear (r(x) = f − A x = 0), so no explicit remainder term.
Output pid_theta() {
  constexpr double theta = 0.5;
  const double ht = dt * theta;
  // I − hθA with A = [[0, 0, −k_i], [1, 0, −k_p], [0, 1, −k_d]].
  const double a[3][3] = {{1.0, 0.0, ht * ki}, {-ht, 1.0, ht * kp}, {0.0, -ht, 1.0 + ht * kd}};
  double M[3][3];
  invert3(a, M);
  const double explicit_h = dt * (1.0 - theta);
  const double relay_scale = dt * Fs * M[2][2];  // h F cᵀ M B, with B = c = e_v

  const long steps = step_count();
  Output out;
  out.dim = 3;
  out.samples.reserve(static_cast<std::size_t>((steps / every + 16) * 6));
  double x[3] = {2.0, 0.0, 0.0};
  out.push(0.0, 0, x, nan);
  for (long k = 0; k < steps; ++k) {
    const double ax0 = -ki * x[2], ax1 = x[0] - kp * x[2], ax2 = x[1] - kd * x[2];
    const double q0 = x[0] + explicit_h * ax0, q1 = x[1] + explicit_h * ax1, q2 = x[2] + explicit_h * ax2;
    double y[3];
    for (int i = 0; i < 3; ++i) y[i] = M[i][0] * q0 + M[i][1] * q1 + M[i][2] * q2;
    const double s = relay_sign(y[2], relay_scale);  // w = cᵀ M q = y_v
    const double push = dt * Fs * s;
    for (int i = 0; i < 3; ++i) x[i] = y[i] - push * M[i][2];
    if (std::abs(s) < 1.0) x[2] = 0.0;  // stick: exactly on v = 0
    if ((k + 1) % every == 0 || k + 1 >= steps) out.push(static_cast<double>(k + 1) * dt, 0, x, -Fs * s);
  }
  return out;
}

// (30c): φσ ≤ 0, φv ≤ 0, τ ∈ [δ, 2δ], each atom relaxed by the set tolerance.
inline bool in_jump_set(const double* x) {
  return -x[1] * x[0] >= -set_tol && -x[1] * x[2] >= -set_tol && x[3] - delta >= -set_tol &&
         2.0 * delta - x[3] >= -set_tol;
}

// reset-pid-coulomb with the prox step: resets at the start of each step
// (Remark 5), (30b) φ → −αφ, τ → 0; the pre-jump state is kept as a sample
// when it is not one already (as the library's arc does).
Output reset_prox() {
  const long steps = step_count();
  Output out;
  out.dim = 4;
  out.samples.reserve(static_cast<std::size_t>((steps / every + 16) * 7));
  double x[4] = {2.0, 0.0, 0.0, 0.0}, xn[4];
  long j = 0;
  out.push(0.0, j, x, nan);
  bool stored = true, first = true;
  double lambda = nan;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    while (in_jump_set(x)) {  // one pass at most: τ = 0 after a reset
      if (!stored) out.push(t, j, x, lambda);
      x[1] = -alpha * x[1];
      x[3] = 0.0;
      ++j;
      ++out.jumps;
      out.push(t, j, x, nan);
      stored = true;
    }
    if (k >= steps) break;
    lambda = physical_step<false, true>(x, xn, first, out);
    std::copy(xn, xn + 4, x);
    stored = false;
    if ((k + 1) % every == 0 || k + 1 >= steps) {
      out.push(static_cast<double>(k + 1) * dt, j, x, lambda);
      stored = true;
    }
  }
  return out;
}

}  // namespace hand

// ---------------------------------------------------------------------------
// The library side and the check.

hybrid::MoreauOptions library_options(hybrid::MoreauVariant v) {
  return {.h = hand::dt, .variant = v, .sample_every = hand::every};
}

template <class Model>
hybrid::MoreauResult library_run(const Model& model, const std::vector<double>& x0, hybrid::MoreauVariant v) {
  return hybrid::simulate_moreau(hybrid::erase_relay(model), x0, hybrid::Horizon{.t = hand::t_end}, library_options(v));
}

bool check_parameters(const hybrid::models::FrictionPidParameters& p) {
  return p.kp == hand::kp && p.ki == hand::ki && p.kd == hand::kd && p.Fs == hand::Fs && p.m == hand::m &&
         p.alpha == hand::alpha && p.delta == hand::delta;
}

// Empty when the hand loop computed what the library computed (final state
// within 1e-12, same number of samples and jumps); otherwise the reason.
std::string compare(const hybrid::MoreauResult& lib, const hand::Output& h, double& final_difference) {
  if (h.failed) return "the hand loop's fixed point did not converge";
  const auto& arc = lib.simulation.arc;
  const std::size_t per_sample = static_cast<std::size_t>(h.dim) + 3;
  if (arc.size() * per_sample != h.samples.size()) {
    return "sample counts differ: library " + std::to_string(arc.size()) + ", hand " +
           std::to_string(h.samples.size() / per_sample);
  }
  if (static_cast<long>(lib.simulation.events.size()) != h.jumps) {
    return "jump counts differ: library " + std::to_string(lib.simulation.events.size()) + ", hand " +
           std::to_string(h.jumps);
  }
  const auto xl = arc.x(arc.size() - 1);
  const double* xh = h.last_state();
  final_difference = 0.0;
  for (int i = 0; i < h.dim; ++i) final_difference = std::max(final_difference, std::abs(xl[i] - xh[i]));
  if (!(final_difference <= 1e-12)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", final_difference);
    return std::string("final states differ by ") + buf;
  }
  return {};
}

void report(benchmark::State& state, long steps) {
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(steps) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

enum class Case { pid_prox, pid_algorithm1, pid_theta, reset_prox };

hybrid::MoreauVariant variant_of(Case c) {
  switch (c) {
    case Case::pid_algorithm1:
      return hybrid::MoreauVariant::algorithm1;
    case Case::pid_theta:
      return hybrid::MoreauVariant::theta;
    default:
      return hybrid::MoreauVariant::prox;
  }
}

hand::Output hand_run(Case c) {
  switch (c) {
    case Case::pid_prox:
      return hand::pid_physical<false>();
    case Case::pid_algorithm1:
      return hand::pid_physical<true>();
    case Case::pid_theta:
      return hand::pid_theta();
    case Case::reset_prox:
      return hand::reset_prox();
  }
  return {};
}

hybrid::MoreauResult library_reference(Case c) {
  if (c == Case::reset_prox) return library_run(hybrid::models::ResetPidLoop{}, {2.0, 0.0, 0.0, 0.0}, variant_of(c));
  return library_run(hybrid::models::PidLoop{}, {2.0, 0.0, 0.0}, variant_of(c));
}

void MoreauVsHandLibrary(benchmark::State& state, Case c) {
  const hybrid::models::PidLoop pid;
  const hybrid::models::ResetPidLoop reset;
  // Erased once, as a program would: the timed part is the simulation.
  const auto relay = c == Case::reset_prox ? hybrid::erase_relay(reset) : hybrid::erase_relay(pid);
  const std::vector<double> x0 =
      c == Case::reset_prox ? std::vector<double>{2.0, 0.0, 0.0, 0.0} : std::vector<double>{2.0, 0.0, 0.0};
  const auto o = library_options(variant_of(c));
  long steps = 0, jumps = 0;
  for (auto _ : state) {
    auto r = hybrid::simulate_moreau(relay, x0, hybrid::Horizon{.t = hand::t_end}, o);
    steps = r.simulation.stats.steps;
    jumps = static_cast<long>(r.simulation.events.size());
    benchmark::DoNotOptimize(r);
  }
  report(state, steps);
  state.counters["jumps"] = static_cast<double>(jumps);
}

void MoreauVsHandHand(benchmark::State& state, Case c) {
  if (!check_parameters(hybrid::models::ResetPidLoop{}.p)) {
    state.SkipWithError("the hand loop's constants are not the models' defaults any more");
    return;
  }
  // The check, outside the timed region.
  double diff = 0.0;
  const std::string why = compare(library_reference(c), hand_run(c), diff);
  if (!why.empty()) {
    state.SkipWithError(("hand loop and library disagree: " + why).c_str());
    return;
  }
  long jumps = 0;
  for (auto _ : state) {
    auto out = hand_run(c);
    jumps = out.jumps;
    benchmark::DoNotOptimize(out.samples.data());
    benchmark::ClobberMemory();
  }
  report(state, hand::step_count());
  state.counters["jumps"] = static_cast<double>(jumps);
  state.counters["final_diff"] = diff;  // |x_library − x_hand|_∞ at t = 20
}

#define MOREAU_VS_HAND(name, c)                                                   \
  BENCHMARK_CAPTURE(MoreauVsHandLibrary, name, c)->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(MoreauVsHandHand, name, c)->Unit(benchmark::kMillisecond)

MOREAU_VS_HAND(pid_coulomb_prox, Case::pid_prox);
MOREAU_VS_HAND(pid_coulomb_algorithm1, Case::pid_algorithm1);
MOREAU_VS_HAND(pid_coulomb_theta, Case::pid_theta);
MOREAU_VS_HAND(reset_pid_coulomb_prox, Case::reset_prox);

}  // namespace
