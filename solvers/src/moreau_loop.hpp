#pragma once
// The time-stepping loop of simulate_moreau for a state of compile-time
// dimension N (moreau_solver.cpp instantiates it for the small dimensions
// and Eigen::Dynamic): resets at the start of each step (Remark 5), one
// Moreau step, the finiteness check, decimated samples, and every
// kProgressEvery steps the caller's progress callback.
//
// Per step it allocates nothing: the two state buffers are fixed-size (or,
// for N = Dynamic, sized once), the arc and multiplier vectors are reserved
// for the decimated samples, and constant sets cost one comparison
// (set_membership.hpp).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "moreau_stepper.hpp"
#include "set_membership.hpp"

namespace hybrid::detail {

// How often the progress callback is called: rare enough that its cost
// (a std::function call, a few divisions) vanishes per step, often enough
// for a prompt cancel (4096 steps are well under a millisecond).
inline constexpr long kProgressEvery = 4096;

inline SimulationProgress moreau_progress(const Horizon& horizon, double t, long j) {
  SimulationProgress p;
  p.t = t;
  p.j = j;
  // The last step may end up to one h past horizon.t (N = ⌈span / h⌉ steps):
  // clamp, so the fraction stays in [0, 1].
  p.t_fraction = std::clamp((t - horizon.t0) / (horizon.t - horizon.t0), 0.0, 1.0);
  if (horizon.j != std::numeric_limits<long>::max() && horizon.j > horizon.j0) {
    p.j_fraction = static_cast<double>(j - horizon.j0) / static_cast<double>(horizon.j - horizon.j0);
  }
  return p;
}

template <int N>
MoreauResult run_moreau(const ErasedRelayModel& model, std::span<const double> x0, const Horizon& horizon,
                        const MoreauOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  using VecN = Eigen::Matrix<double, N, 1>;
  const int n = N == Eigen::Dynamic ? model.dim : N;  // a constant for the fixed sizes: loops unroll
  MoreauStepper<N> stepper(model, options);
  MoreauResult out;
  SimulationResult& r = out.simulation;
  r.arc = HybridArc(n, model.component_names);
  const SetMembership in_D(model.jump_set, options.set_tolerance);
  const SetMembership in_C(model.flow_set, options.set_tolerance);

  // N steps of exactly h; t_k = t0 + k h is computed, never accumulated.
  const double span = horizon.t - horizon.t0;
  long steps = static_cast<long>(std::ceil(span / options.h - 1e-9));
  if (steps < 1) steps = 1;
  const double reserve = std::min<double>(static_cast<double>(steps / options.sample_every) + 16.0, 5e7);
  r.arc.reserve(static_cast<std::size_t>(reserve));
  out.multiplier.reserve(static_cast<std::size_t>(reserve));

  // Two buffers, swapped by pointer after each step.
  VecN buf_a = Eigen::Map<const VecN>(x0.data(), n), buf_b(n);
  double* x = buf_a.data();
  double* xn = buf_b.data();
  std::vector<double> successors;
  successors.reserve(4 * static_cast<std::size_t>(n));
  long j = horizon.j0;
  r.arc.push_back(horizon.t0, j, x);
  out.multiplier.push_back(kNaN);
  bool stored = true;  // the current state is the arc's last sample
  double last_lambda = kNaN;
  stepper.start();
  r.cause = TerminationCause::t_reached;
  r.message = "reached the end of TSPAN";
  // Countdowns instead of k % every: no integer division per step.
  long until_sample = options.sample_every;
  long until_progress = kProgressEvery;
  const bool has_progress = static_cast<bool>(options.progress);

  // t_k = t0 + k h is formed only where it is used (jumps, the end, a
  // sample): the same expression, so the same double.
  auto time_of = [&](long k) { return horizon.t0 + static_cast<double>(k) * options.h; };
  double t = horizon.t0;
  for (long k = 0;; ++k) {
    // Remark 5: resets at the start of the step.
    long jumps_here = 0;
    bool ended = false;
    while (in_D.contains(x)) {
      t = time_of(k);
      if (j >= horizon.j) {
        r.cause = TerminationCause::j_reached;
        r.message = "a jump was due at t = " + std::to_string(t) + " but j is the end of JSPAN";
        ended = true;
        break;
      }
      if (!stored) {
        r.arc.push_back(t, j, x);
        out.multiplier.push_back(last_lambda);
      }
      successors.clear();
      model.jump(model.context, x, successors);
      if (successors.size() < static_cast<std::size_t>(n)) {
        r.cause = TerminationCause::left_C_and_D;
        r.message = "x is in D but the jump map returned no successor";
        ended = true;
        break;
      }
      EventRecord ev;
      ev.t = ev.bracket_lo = ev.bracket_hi = t;
      ev.j = j;
      ev.successor_count = static_cast<int>(successors.size() / n);
      ev.x_before.assign(x, x + n);
      ev.x_after.assign(successors.begin(), successors.begin() + n);
      std::copy(ev.x_after.begin(), ev.x_after.end(), x);
      r.events.push_back(std::move(ev));
      ++j;
      r.arc.push_back(t, j, x);
      out.multiplier.push_back(kNaN);
      stored = true;
      if (++jumps_here >= options.zeno_jumps) {
        r.cause = TerminationCause::zeno_suspected;
        r.message = std::to_string(jumps_here) + " jumps at t = " + std::to_string(t) + " without a step between";
        ended = true;
        break;
      }
    }
    if (ended) break;
    if (k >= steps) {
      t = time_of(k);
      break;
    }
    if (!in_C.contains(x)) ++out.steps_outside_C;
    last_lambda = stepper.step(x, xn, out.fixed_point_iterations);
    ++r.stats.steps;
    // x·0 is ±0 for a finite x and NaN for ±∞ or NaN, and NaN survives the
    // sum: one branch per step instead of one per component.
    double poison = 0.0;
    for (int i = 0; i < n; ++i) poison += xn[i] * 0.0;
    if (poison != poison) {
      t = time_of(k);
      r.cause = TerminationCause::state_not_finite;
      r.message = "state not finite after the step at t = " + std::to_string(t);
      break;
    }
    std::swap(x, xn);
    const bool last = k + 1 >= steps;
    stored = false;
    if (--until_sample == 0 || last) {
      until_sample = options.sample_every;
      r.arc.push_back(time_of(k + 1), j, x);
      out.multiplier.push_back(last_lambda);
      stored = true;
    }
    if (has_progress && --until_progress == 0) {
      until_progress = kProgressEvery;
      const double t_next = time_of(k + 1);
      if (!options.progress(moreau_progress(horizon, t_next, j))) {
        // As the event-driven engine: the arc ends at the state reached.
        if (!stored) {
          r.arc.push_back(t_next, j, x);
          out.multiplier.push_back(last_lambda);
          stored = true;
        }
        std::ostringstream os;
        os << "cancelled by the progress callback at (t, j) = (" << t_next << ", " << j << ")";
        r.cause = TerminationCause::cancelled;
        r.message = os.str();
        break;
      }
    }
  }
  if (!stored) {  // ended between two kept samples (j_reached, zeno, not finite)
    r.arc.push_back(t, j, x);
    out.multiplier.push_back(last_lambda);
  }
  r.stats.segments = static_cast<long>(r.events.size()) + 1;
  return out;
}

}  // namespace hybrid::detail
