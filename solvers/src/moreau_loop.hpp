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
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hybrid/model_error.hpp"
#include "moreau_stepper.hpp"
#include "set_membership.hpp"

namespace hybrid::detail {

// How often the progress callback is called: rare enough that its cost
// (a std::function call, a few divisions) vanishes per step, often enough
// for a prompt cancel (4096 steps are well under a millisecond).
inline constexpr long kProgressEvery = 4096;

// The steps of a run on TSPAN [t0, T] with step h: N = ⌈(T − t0)/h⌉, at
// least 1, the first N − 1 of length h and the last one ending at T
// exactly (t_N = T, not t0 + N h): shortened when h does not divide the
// span. A quotient within 1e-9 of an integer counts as that integer (0.3 /
// 0.1 is 2.9999999999999996: three steps of h, the last one ending at 0.3
// itself). N must fit the step counter (long): a larger one is refused with
// the numbers, never wrapped around to one step.
struct MoreauSteps {
  long count = 1;
  bool last_shortened = false;
  double last_h = 0.0;  // the last step's length when shortened
};

inline MoreauSteps moreau_steps(const Horizon& horizon, double h) {
  const double quotient = (horizon.t - horizon.t0) / h;
  // 2^63 as a double: the first count a long cannot hold (NaN and ∞ fail too).
  constexpr double kLimit = 9223372036854775808.0;
  if (!(std::ceil(quotient - 1e-9) < kLimit)) {
    std::ostringstream os;
    os << "tspan [" << horizon.t0 << ", " << horizon.t << "] with h = " << h << " needs (T - t0)/h = " << quotient
       << " steps, more than the step counter holds (" << std::numeric_limits<long>::max()
       << "): give a larger h or a shorter tspan";
    throw InvalidArgument(os.str());
  }
  MoreauSteps s;
  s.count = std::max(1L, static_cast<long>(std::ceil(quotient - 1e-9)));
  // The same expression as MoreauRun::time_of, so the same double.
  const double last = horizon.t - (horizon.t0 + static_cast<double>(s.count - 1) * h);
  if (last < h * (1.0 - 1e-9) && last > 0.0) {
    s.last_shortened = true;
    s.last_h = last;
  } else if (!(last > 0.0) && s.count > 1) {
    // Only by rounding, for counts beyond ~1e6: t_{N−1} already is T.
    --s.count;
  }
  return s;
}

inline SimulationProgress moreau_progress(const Horizon& horizon, double t, long j) {
  SimulationProgress p;
  p.t = t;
  p.j = j;
  // The last step ends at horizon.t exactly; the clamp keeps rounding of
  // t0 + k h out of [0, 1].
  p.t_fraction = std::clamp((t - horizon.t0) / (horizon.t - horizon.t0), 0.0, 1.0);
  if (horizon.j != std::numeric_limits<long>::max() && horizon.j > horizon.j0) {
    p.j_fraction = static_cast<double>(j - horizon.j0) / static_cast<double>(horizon.j - horizon.j0);
  }
  return p;
}

// One run of the loop. The hot loop is run(), with the per-step state
// (the two state pointers, countdowns, the membership tests) in locals whose
// addresses never escape: they stay in registers across the stepper's call,
// where members of *this would be reloaded after it (measured: ~8
// instructions per step). The member functions are the cold paths (resets,
// the end, samples, the progress callback) and get that state as arguments.
// The object holds references and is built in place, never copied.
template <int N>
class MoreauRun {
 public:
  MoreauRun(const ErasedRelayModel& model, std::span<const double> x0, const Horizon& horizon,
            const MoreauOptions& options)
      : model_(model),
        horizon_(horizon),
        options_(options),
        n_(N == Eigen::Dynamic ? model.dim : N),
        stepper_(model, options),
        in_D_(model.jump_set, options.set_tolerance),
        in_C_(model.flow_set, options.set_tolerance),
        x0_(x0),
        steps_(moreau_steps(horizon, options.h)),
        j_(horizon.j0) {
    // Steps of exactly h, t_k = t0 + k h computed, never accumulated; a
    // shortened last step has a stepper of its own (its h is in the
    // stepper's constants), which takes over the running state of the first.
    if (steps_.last_shortened) {
      last_options_ = options;
      last_options_.h = steps_.last_h;
      last_stepper_.emplace(model, last_options_);
    }
    // (Only the flow intervals' ends are kept with flow_interval_ends: the
    // vectors grow with the jumps, not with the steps.)
    const bool every = options.recording == ArcRecording::every_sample;
    const double reserve =
        every ? std::min<double>(static_cast<double>(steps_.count / options.sample_every) + 16.0, 5e7) : 16.0;
    r_.arc = HybridArc(n_, model.component_names);
    r_.arc.set_recording(options.recording, options.recording_watch);
    r_.arc.reserve(static_cast<std::size_t>(reserve));
    out_.multiplier.reserve(static_cast<std::size_t>(reserve));
    successors_.reserve(4 * static_cast<std::size_t>(n_));
  }
  MoreauRun(const MoreauRun&) = delete;
  MoreauRun& operator=(const MoreauRun&) = delete;

  // run() was left by an exception from the model (model_error.hpp): the
  // samples kept until then, model_error and the exception's message.
  // Call inside the catch block.
  MoreauResult ended_by_model_error() {
    end(TerminationCause::model_error, current_exception_message());
    r_.stats.segments = static_cast<long>(r_.events.size()) + 1;
    return std::move(out_);
  }

  MoreauResult run() {
    const SetMembership in_D = in_D_, in_C = in_C_;
    // Two buffers, swapped by pointer after each step. Locals, not members:
    // a store through x into *this could alias the stepper's own doubles,
    // which the compiler would then reload (theta: 30% slower, measured).
    VecN buf_a = Eigen::Map<const VecN>(x0_.data(), n()), buf_b(n());
    double* x = buf_a.data();
    double* xn = buf_b.data();
    const long steps = steps_.count;
    const long full_steps = steps_.last_shortened ? steps - 1 : steps;
    const bool has_progress = static_cast<bool>(options_.progress);
    // Countdowns instead of k % every: no integer division per step.
    long until_sample = options_.sample_every;
    long until_progress = kProgressEvery;
    bool stored = true;  // the current state is the arc's last sample
    double last_lambda = kNaN;
    double t = horizon_.t0;
    keep(t, x, kNaN);
    if (options_.continues_run) {
      stepper_.continue_run();
    } else {
      stepper_.start();
    }
    end(TerminationCause::t_reached, "reached the end of TSPAN");
    for (long k = 0;; ++k) {
      // The test inline, the resets out of line: most steps start outside D.
      if (in_D.contains(x)) {
        const Resets res = apply_resets(k, x, stored, last_lambda);
        stored = res.stored;
        t = res.t;
        if (res.ended) break;
      }
      if (k >= full_steps) {
        if (k >= steps) {
          t = time_of(k);
          break;
        }
        if (!in_C.contains(x)) ++out_.steps_outside_C;
        last_lambda = shortened_step(k, x, xn);
      } else {
        if (!in_C.contains(x)) ++out_.steps_outside_C;
        last_lambda = stepper_.step(x, xn, out_.fixed_point_iterations);
      }
      ++r_.stats.steps;
      if (!finite(xn)) {
        t = time_of(k);
        end(TerminationCause::state_not_finite, "state not finite after the step at t = " + std::to_string(t));
        break;
      }
      std::swap(x, xn);
      stored = false;
      if (--until_sample == 0 || k + 1 >= steps) {  // every sample_every-th step, and the last one
        until_sample = options_.sample_every;
        keep(time_of(k + 1), x, last_lambda);
        stored = true;
      }
      if (has_progress && --until_progress == 0) {
        until_progress = kProgressEvery;
        if (cancelled(time_of(k + 1), x, stored, last_lambda)) {
          stored = true;
          break;
        }
      }
    }
    if (!stored) keep(t, x, last_lambda);  // ended between two kept samples (j_reached, zeno, not finite)
    r_.stats.segments = static_cast<long>(r_.events.size()) + 1;
    return std::move(out_);
  }

 private:
  using VecN = Eigen::Matrix<double, N, 1>;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  struct Resets {
    bool ended;
    bool stored;
    double t;
  };

  // The dimension: a compile-time constant for the fixed sizes, so the
  // loops over components unroll.
  int n() const { return N == Eigen::Dynamic ? n_ : N; }
  // t_k = t0 + k h is formed only where it is used (jumps, the end, a
  // sample): the same expression, so the same double; t_N is T itself.
  double time_of(long k) const {
    return k >= steps_.count ? horizon_.t : horizon_.t0 + static_cast<double>(k) * options_.h;
  }
  // The last step, shortened to end at T (cold: once per run).
  [[gnu::noinline]] double shortened_step(long k, const double* x, double* xn) {
    if (k == 0) {
      last_stepper_->start();  // the only step: Algorithm 1's first-step rule
    } else {
      last_stepper_->continue_run();
    }
    return last_stepper_->step(x, xn, out_.fixed_point_iterations);
  }
  // x·0 is ±0 for a finite x and NaN for ±∞ or NaN, and NaN survives the
  // sum: one branch per step instead of one per component.
  bool finite(const double* x) const {
    double poison = 0.0;
    for (int i = 0; i < n(); ++i) poison += x[i] * 0.0;
    return poison == poison;
  }
  void keep(double t, const double* x, double lambda) {
    const std::size_t before = r_.arc.size();
    r_.arc.push_back(t, j_, x);
    if (r_.arc.size() > before) {
      out_.multiplier.push_back(lambda);
    } else {
      out_.multiplier.back() = lambda;  // the arc replaced its latest sample (flow_interval_ends)
    }
  }
  void end(TerminationCause cause, std::string message) {
    r_.cause = cause;
    r_.message = std::move(message);
  }

  // Remark 5: resets at the start of step k, while x ∈ D (the caller found
  // x ∈ D). Ends the solution at JSPAN's end, without a successor, or on
  // Zeno suspicion.
  Resets apply_resets(long k, double* x, bool stored, double last_lambda) {
    long jumps_here = 0;
    Resets res{false, stored, time_of(k)};
    do {
      if (j_ >= horizon_.j) {
        end(TerminationCause::j_reached,
            "a jump was due at t = " + std::to_string(res.t) + " but j is the end of JSPAN");
        res.ended = true;
        return res;
      }
      // Not marked stored: a jump map without successor ends the run with
      // this sample once more (as before the loop was split).
      if (!res.stored) keep(res.t, x, last_lambda);
      if (!jump(res.t, x)) {
        res.ended = true;
        return res;
      }
      res.stored = true;
      if (++jumps_here >= options_.zeno_jumps) {
        end(TerminationCause::zeno_suspected,
            std::to_string(jumps_here) + " jumps at t = " + std::to_string(res.t) + " without a step between");
        res.ended = true;
        return res;
      }
    } while (in_D_.contains(x));
    return res;
  }
  // x ← the first element of G(x), logged; false when G(x) is empty.
  bool jump(double t, double* x) {
    successors_.clear();
    model_.jump(model_.context, t, j_, x, successors_);
    if (successors_.size() < static_cast<std::size_t>(n())) {
      end(TerminationCause::left_C_and_D, "x is in D but the jump map returned no successor");
      return false;
    }
    EventRecord ev;
    ev.t = ev.bracket_lo = ev.bracket_hi = t;
    ev.j = j_;
    ev.successor_count = static_cast<int>(successors_.size() / n());
    ev.x_before.assign(x, x + n());
    ev.x_after.assign(successors_.begin(), successors_.begin() + n());
    std::copy(ev.x_after.begin(), ev.x_after.end(), x);
    r_.events.push_back(std::move(ev));
    ++j_;
    keep(t, x, kNaN);
    return true;
  }
  // The caller's progress callback at t_next; true when it cancels (the arc
  // then ends at the state reached, as in the event-driven engine).
  bool cancelled(double t_next, const double* x, bool stored, double last_lambda) {
    if (options_.progress(moreau_progress(horizon_, t_next, j_))) return false;
    if (!stored) keep(t_next, x, last_lambda);
    std::ostringstream os;
    os << "cancelled by the progress callback at (t, j) = (" << t_next << ", " << j_ << ")";
    end(TerminationCause::cancelled, os.str());
    return true;
  }

  const ErasedRelayModel& model_;
  const Horizon& horizon_;
  const MoreauOptions& options_;
  const int n_;
  MoreauStepper<N> stepper_;
  const SetMembership in_D_, in_C_;
  std::span<const double> x0_;
  std::vector<double> successors_;
  MoreauResult out_;
  SimulationResult& r_ = out_.simulation;
  const MoreauSteps steps_;
  MoreauOptions last_options_{};                    // options_ with the shortened step's h
  std::optional<MoreauStepper<N>> last_stepper_{};  // set when the last step is shortened
  long j_;
};

template <int N>
MoreauResult run_moreau(const ErasedRelayModel& model, std::span<const double> x0, const Horizon& horizon,
                        const MoreauOptions& options) {
  MoreauRun<N> run(model, x0, horizon, options);
  // Outside run(): its hot loop keeps its state in registers, and a fault
  // ends only this solution (an ensemble's others go on).
  try {
    return run.run();
  } catch (const FixedPointNotConverged&) {
    throw;  // the solver's own failure for these options: bad input
  } catch (...) {
    return run.ended_by_model_error();
  }
}

}  // namespace hybrid::detail
