#pragma once
// The simulation engine of simulate_with.hpp, compiled once for all models.
// Its parts, one file each:
//   hybrid_loop.cpp    the hybrid loop: flow or jump, termination causes, Zeno
//   priority.cpp       the choices: priority on C ∩ D, successor of a
//                      set-valued G, the progress callback
//   flow_segment.cpp   one flow segment: steps, checkpoints, stops
//   output_samples.cpp the samples besides steps and events: output_times
//                      and the output grid
// with the guard bank (engine/guard_bank.hpp: the atoms of C and D as event
// functions) and the event locator (engine/event_locator.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "hybrid/engine/event_locator.hpp"
#include "hybrid/engine/guard_bank.hpp"
#include "hybrid/simulate_with.hpp"

namespace hybrid::engine {

inline bool finite_and_bounded(std::span<const double> x, double bound) {
  return std::all_of(x.begin(), x.end(), [bound](double v) { return std::isfinite(v) && std::abs(v) <= bound; });
}

inline double max_abs(std::span<const double> x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

class Engine {
 public:
  Engine(const ErasedModel& m, const Horizon& h, const SimulationOptions& o, FlowIntegrator& integ,
         detail::BranchPlan* plan);

  SimulationResult run(std::span<const double> x0);

 private:
  enum class SegmentEnd { reached_t, stopped, no_flow, failure, not_finite, cancelled };
  // A relevant change of one atom, located within one checkpoint interval.
  struct Change {
    int guard;
    double lo, hi;
    bool lo_moved;
  };

  // hybrid_loop.cpp
  void decide_and_advance();
  void end_by_model_error();
  bool jump_from_here(bool flow_blocked, long& zeno_run, double& last_jump_t);
  void end_without_flow(bool in_c, bool flow_blocked);
  bool ended_in_accumulation();
  bool ended_by(SegmentEnd seg);
  void add_segment_stats();
  void end(TerminationCause c, std::string msg) {
    r_.cause = c;
    r_.message = std::move(msg);
  }

  // priority.cpp
  bool jump_preferred_on_c_and_d();
  int default_priority_choice();
  int choose_successor(int count);
  bool report_progress();
  // Portable uniform draw in [0, 1): 53 random bits of a mt19937_64 (the
  // standard distributions differ between library implementations).
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

  // The tolerances of the current point x_ (guard_bank.hpp): ẋ = f(x_)
  // when needed, the pre-jump rates right after a jump.
  void measure_current_point();

  // flow_segment.cpp
  SegmentEnd flow_segment();
  bool step_failed(const StepReport& rep, double prev_t, SegmentEnd& why);
  bool step_usable(const StepReport& rep, double prev_t) const;
  bool stop_at_changes(const double* xs, double s, SegmentEnd& why);
  bool scan_step(const StepReport& rep, double prev_t, SegmentEnd& why);
  bool checkpoint(double s_prev, double s, const double* xs, const int* roots, SegmentEnd& why);
  void collect_changes(double s_prev, double s, const double* point, const int* roots);
  bool change_cannot_matter(int i, double s);
  void find_grazing(double s_prev, double s);
  double hermite_peak(int i, double s_prev, double s, double sign) const;
  const char* moving_components();
  bool monotone_rate_may_cross(int i, double sign) const;
  bool hermite_may_peak(int i, double sign) const;
  bool stop_at(const Change& ch, const double* xs, double s, SegmentEnd& why);
  bool finish_step(const StepReport& rep, SegmentEnd& why);
  Bracket locate(int i, double lo, double hi, bool before);

  // output_samples.cpp
  // Samples at the requested output times and on the output grid strictly
  // before t, in time order (dense output of the current step; times at or
  // before the last stored sample are skipped).
  void emit_outputs_before(double t);
  // The step ends at t: true when t is a requested output time or a grid
  // point (stored then even with store_steps = false), consumed once.
  bool output_due_at(double t);
  // t0 + k·output_step for the next grid index k; ∞ without a grid.
  double next_grid_time() const;
  // Output times or an output grid were asked for (emit_outputs_before and
  // output_due_at have something to do).
  bool outputs_listed_ = false;

  // Where C and D are evaluated for the state x at time t: x itself, or,
  // when the model's sets read hybrid time, the extended point (x, t, j)
  // in `buffer` (state_set.hpp); set_point(x, t) uses point_ and the
  // current j_. set_rate extends a rate ẋ the same way (ṫ = 1, j̇ = 0), for
  // the guard bank's rates.
  const double* set_point(const double* x, double t, std::vector<double>& buffer, long j) const {
    if (!m_.sets_read_hybrid_time) return x;
    std::copy(x, x + n_, buffer.begin());
    buffer[n_] = t;
    buffer[n_ + 1] = static_cast<double>(j);
    return buffer.data();
  }
  const double* set_point(const double* x, double t) { return set_point(x, t, point_, j_); }
  const double* set_rate(const double* xdot) {
    if (!m_.sets_read_hybrid_time) return xdot;
    std::copy(xdot, xdot + n_, rate_point_.begin());
    rate_point_[n_] = 1.0;
    rate_point_[n_ + 1] = 0.0;
    return rate_point_.data();
  }
  // CVODE's root functions: the guard bank's event values at (x, t, j).
  static void event_values(const void* engine, double t, const double* x, double* r);
  // Equal up to a few ulps per component: the flow has not moved x.
  bool same_state(const double* a, const double* b) const {
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    for (int i = 0; i < n_; ++i) {
      if (std::abs(a[i] - b[i]) > 8.0 * kEps * std::max(1.0, std::abs(b[i]))) return false;
    }
    return true;
  }

  const ErasedModel& m_;
  const Horizon& h_;
  const SimulationOptions& o_;
  FlowIntegrator& integ_;
  const int n_;
  detail::BranchPlan* plan_;
  std::mt19937_64 rng_;
  bool visit_flows_ = false;               // Priority::random: this visit of C ∩ D chose to flow
  const double* current_point_ = nullptr;  // the state the C ∩ D rule is asked about
  GuardBank guards_;
  std::vector<Change> changes_;        // of one checkpoint interval (reused: no allocation per step)
  std::vector<double> xs_, xhi_, xc_;  // interior checkpoint, located point, locator scratch
  // ẋ at the checkpoint and at other points; the atoms' rates ġ at the
  // last and the current checkpoint and at a point of the grazing search.
  std::vector<double> xdot_, xdot_pt_;
  std::vector<double> probe_x_;  // moving_components' Euler probes
  std::vector<char> moving_;     // per component of the point: the flow moves it (select_watched)
  std::vector<double> rates_pt_, relax_;
  bool have_start_rates_ = false;
  double step_width_ = 0.0;        // of the step that holds the current checkpoint
  double checkpoint_width_ = 0.0;  // s − s_prev of the current checkpoint
  // The current point's event-time resolution (0: no event made it) and,
  // right after a jump, the state before it and its atoms' rates.
  double point_res_ = 0.0;
  bool after_jump_ = false;
  std::vector<double> pre_jump_x_, pre_jump_rates_;
  // set_point's extended points: the current one, the pre-jump one, the
  // root functions' (called from inside the integrator), and set_rate's.
  std::vector<double> point_, pre_jump_point_, rate_point_;
  mutable std::vector<double> root_point_;
  std::vector<double> successors_;
  std::size_t next_output_ = 0;
  long long next_grid_ = 1;  // index k of the next grid point t0 + k·output_step (k = 0 is x0's sample)

  SimulationResult r_;
  double t_ = 0.0;
  double t_segment_start_ = 0.0;
  long j_ = 0;
  std::vector<double> x_;
  // Set by the segment that stopped: guard, bracket.
  int stop_guard_ = -1;
  double stop_lo_ = 0.0, stop_hi_ = 0.0;
  std::string failure_;
  bool segment_open_ = false;  // inside flow_segment(): its statistics are not yet added
};

// The step can be used: no failure, time moved, the state finite and
// within max_state_magnitude (step_failed says why not).
inline bool Engine::step_usable(const StepReport& rep, double prev_t) const {
  return rep.kind != StepReport::Kind::failure && rep.t > prev_t &&
         finite_and_bounded(std::span<const double>(rep.x, n_), o_.max_state_magnitude);
}

// Inline: find_grazing asks these of every watched atom at every checkpoint.
// A cheap bound before locating the extremum of an atom whose rate turns
// from towards the boundary to away from it. Between two checkpoints the
// rate u' is taken as monotone, falling from d0 > 0 to d1 < 0 (d = rate ·
// width; the checkpoints are a step apart, short against the rate's own
// variation, the assumption the one-root locator makes too): u then rises
// no faster than at the start and falls no faster than at the end, so its
// maximum is at most u0 + d0 and at most u1 − d1. Below 0 it cannot cross.
inline bool Engine::monotone_rate_may_cross(int i, double sign) const {
  const double u0 = sign * (guards_.previous_value(i) - guards_.threshold(i));
  const double u1 = sign * (guards_.value(i) - guards_.threshold(i));
  const double w = checkpoint_width_;
  const double d0 = sign * guards_.previous_rate(i) * w, d1 = sign * guards_.rate(i) * w;
  return std::min(u0 + d0, u1 - d1) >= 0.0;
}

// A cheap bound before hermite_peak: with Δ = u1 − u0, the Hermite cubic is
// the chord plus σ(1 − σ)[(d0 − Δ)(1 − σ) − (d1 − Δ)σ], so it stays below
// max(u0, u1) + max(|d0 − Δ|, |d1 − Δ|) / 4 (d = rate · width). Most
// checkpoints of most atoms end here.
inline bool Engine::hermite_may_peak(int i, double sign) const {
  const double u0 = sign * (guards_.previous_value(i) - guards_.threshold(i));
  const double u1 = sign * (guards_.value(i) - guards_.threshold(i));
  const double w = checkpoint_width_, delta = u1 - u0;
  const double d0 = sign * guards_.previous_rate(i) * w, d1 = sign * guards_.rate(i) * w;
  return std::max(u0, u1) + 0.25 * std::max(std::abs(d0 - delta), std::abs(d1 - delta)) >= 0.0;
}

}  // namespace hybrid::engine
