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

// One run of the loop. The state lives in two fixed-size buffers swapped by
// pointer, so the object is built in place and never copied or moved. The
// member functions are defined in the class (inline): the compiler sees the
// whole step, as it saw the one function they were split from.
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
        buf_a_(Eigen::Map<const VecN>(x0.data(), n_)),
        buf_b_(n_),
        x_(buf_a_.data()),
        xn_(buf_b_.data()),
        j_(horizon.j0),
        t_(horizon.t0),
        until_sample_(options.sample_every),
        has_progress_(static_cast<bool>(options.progress)) {
    // N steps of exactly h; t_k = t0 + k h is computed, never accumulated.
    steps_ = static_cast<long>(std::ceil((horizon.t - horizon.t0) / options.h - 1e-9));
    if (steps_ < 1) steps_ = 1;
    const double reserve = std::min<double>(static_cast<double>(steps_ / options.sample_every) + 16.0, 5e7);
    r_.arc = HybridArc(n_, model.component_names);
    r_.arc.reserve(static_cast<std::size_t>(reserve));
    out_.multiplier.reserve(static_cast<std::size_t>(reserve));
    successors_.reserve(4 * static_cast<std::size_t>(n_));
  }
  MoreauRun(const MoreauRun&) = delete;
  MoreauRun& operator=(const MoreauRun&) = delete;

  MoreauResult run() {
    r_.arc.push_back(horizon_.t0, j_, x_);
    out_.multiplier.push_back(kNaN);
    stepper_.start();
    r_.cause = TerminationCause::t_reached;
    r_.message = "reached the end of TSPAN";
    for (long k = 0;; ++k) {
      // The test inline, the resets out of line: most steps start outside D.
      if (in_D_.contains(x_) && apply_resets(k)) break;
      if (k >= steps_) {
        t_ = time_of(k);
        break;
      }
      if (take_step(k)) break;
      keep_sample(k);
      if (has_progress_ && --until_progress_ == 0 && cancelled(k)) break;
    }
    if (!stored_) keep(t_, last_lambda_);  // ended between two kept samples (j_reached, zeno, not finite)
    r_.stats.segments = static_cast<long>(r_.events.size()) + 1;
    return std::move(out_);
  }

 private:
  using VecN = Eigen::Matrix<double, N, 1>;
  // The dimension: a compile-time constant for the fixed sizes, so the
  // loops over components unroll.
  int n() const { return N == Eigen::Dynamic ? n_ : N; }
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  // t_k = t0 + k h is formed only where it is used (jumps, the end, a
  // sample): the same expression, so the same double.
  double time_of(long k) const { return horizon_.t0 + static_cast<double>(k) * options_.h; }
  void keep(double t, double lambda) {
    r_.arc.push_back(t, j_, x_);
    out_.multiplier.push_back(lambda);
    stored_ = true;
  }
  void end(TerminationCause cause, std::string message) {
    r_.cause = cause;
    r_.message = std::move(message);
  }

  // Remark 5: resets at the start of step k, while x ∈ D (the caller found
  // x ∈ D). True when the solution ends here (JSPAN, no successor, Zeno).
  bool apply_resets(long k) {
    long jumps_here = 0;
    do {
      t_ = time_of(k);
      if (j_ >= horizon_.j) {
        end(TerminationCause::j_reached, "a jump was due at t = " + std::to_string(t_) + " but j is the end of JSPAN");
        return true;
      }
      if (!stored_) {
        // Not marked stored: a jump map without successor ends the run with
        // this sample once more (as before the loop was split).
        r_.arc.push_back(t_, j_, x_);
        out_.multiplier.push_back(last_lambda_);
      }
      if (!jump()) return true;
      if (++jumps_here >= options_.zeno_jumps) {
        end(TerminationCause::zeno_suspected,
            std::to_string(jumps_here) + " jumps at t = " + std::to_string(t_) + " without a step between");
        return true;
      }
    } while (in_D_.contains(x_));
    return false;
  }
  // x ← the first element of G(x), logged; false when G(x) is empty.
  bool jump() {
    successors_.clear();
    model_.jump(model_.context, x_, successors_);
    if (successors_.size() < static_cast<std::size_t>(n())) {
      end(TerminationCause::left_C_and_D, "x is in D but the jump map returned no successor");
      return false;
    }
    EventRecord ev;
    ev.t = ev.bracket_lo = ev.bracket_hi = t_;
    ev.j = j_;
    ev.successor_count = static_cast<int>(successors_.size() / n());
    ev.x_before.assign(x_, x_ + n());
    ev.x_after.assign(successors_.begin(), successors_.begin() + n());
    std::copy(ev.x_after.begin(), ev.x_after.end(), x_);
    r_.events.push_back(std::move(ev));
    ++j_;
    keep(t_, kNaN);
    return true;
  }
  // One Moreau step from t_k; true when its state is not finite.
  bool take_step(long k) {
    if (!in_C_.contains(x_)) ++out_.steps_outside_C;
    last_lambda_ = stepper_.step(x_, xn_, out_.fixed_point_iterations);
    ++r_.stats.steps;
    // x·0 is ±0 for a finite x and NaN for ±∞ or NaN, and NaN survives the
    // sum: one branch per step instead of one per component.
    double poison = 0.0;
    for (int i = 0; i < n(); ++i) poison += xn_[i] * 0.0;
    if (poison != poison) {
      t_ = time_of(k);
      end(TerminationCause::state_not_finite, "state not finite after the step at t = " + std::to_string(t_));
      return true;
    }
    std::swap(x_, xn_);
    stored_ = false;
    return false;
  }
  // Every sample_every-th step, and the last one.
  void keep_sample(long k) {
    if (--until_sample_ == 0 || k + 1 >= steps_) {
      until_sample_ = options_.sample_every;
      keep(time_of(k + 1), last_lambda_);
    }
  }
  // Every kProgressEvery steps: the caller's callback; true when it cancels.
  bool cancelled(long k) {
    until_progress_ = kProgressEvery;
    const double t_next = time_of(k + 1);
    if (options_.progress(moreau_progress(horizon_, t_next, j_))) return false;
    // As the event-driven engine: the arc ends at the state reached.
    if (!stored_) keep(t_next, last_lambda_);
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
  VecN buf_a_, buf_b_;
  double* x_;   // the state at t_k
  double* xn_;  // the next state, written by the step
  std::vector<double> successors_;
  MoreauResult out_;
  SimulationResult& r_ = out_.simulation;
  long steps_ = 0;
  long j_;
  double t_;
  bool stored_ = true;  // the current state is the arc's last sample
  double last_lambda_ = kNaN;
  // Countdowns instead of k % every: no integer division per step.
  long until_sample_;
  long until_progress_ = kProgressEvery;
  const bool has_progress_;
};

template <int N>
MoreauResult run_moreau(const ErasedRelayModel& model, std::span<const double> x0, const Horizon& horizon,
                        const MoreauOptions& options) {
  MoreauRun<N> run(model, x0, horizon, options);
  return run.run();
}

}  // namespace hybrid::detail
