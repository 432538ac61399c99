#pragma once
// The simulation engine of simulate_with.hpp, compiled once for all models.
// Its parts, one file each:
//   hybrid_loop.cpp    the hybrid loop: flow or jump, termination causes, Zeno
//   priority.cpp       the choices: priority on C ∩ D, successor of a
//                      set-valued G, the progress callback
//   flow_segment.cpp   one flow segment: steps, checkpoints, stops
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
  bool jump_from_here(bool flow_blocked, long& zeno_run, double& last_jump_t);
  void end_without_flow(bool in_c, bool flow_blocked);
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

  // flow_segment.cpp
  SegmentEnd flow_segment();
  bool step_failed(const StepReport& rep, double prev_t, SegmentEnd& why);
  bool scan_step(const StepReport& rep, double prev_t, SegmentEnd& why);
  void collect_changes(double s_prev, double s);
  bool stop_at(const Change& ch, const double* xs, double s, SegmentEnd& why);
  bool finish_step(const StepReport& rep, SegmentEnd& why);
  Bracket locate(int i, double lo, double hi, bool before);
  // Samples at the requested output times strictly before t (dense output of
  // the current step; times at or before the last stored sample are skipped).
  void emit_outputs_before(double t);
  // Where C and D are evaluated for the state x at time t (of the current
  // j_): x itself, or, when the model's sets read hybrid time, the extended
  // point (x, t, j) in point_ (valid until the next call).
  const double* set_point(const double* x, double t) {
    if (!m_.sets_read_hybrid_time) return x;
    std::copy(x, x + n_, point_.begin());
    point_[n_] = t;
    point_[n_ + 1] = static_cast<double>(j_);
    return point_.data();
  }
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
  std::vector<Change> changes_;  // of one checkpoint interval (reused: no allocation per step)
  std::vector<double> xs_, xhi_;
  std::vector<double> point_;  // set_point's (x, t, j)
  std::vector<double> successors_;
  std::size_t next_output_ = 0;

  SimulationResult r_;
  double t_ = 0.0;
  double t_segment_start_ = 0.0;
  long j_ = 0;
  std::vector<double> x_;
  // Set by the segment that stopped: guard, bracket.
  int stop_guard_ = -1;
  double stop_lo_ = 0.0, stop_hi_ = 0.0;
  std::string failure_;
};

}  // namespace hybrid::engine
