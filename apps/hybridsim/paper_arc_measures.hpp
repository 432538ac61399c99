#pragma once
// What `hybridsim paper` measures on solutions: |x|_A of (19), derived arcs
// (V along a solution, physical coordinates), reset counts and gaps, and
// the fitted decay rate of ln V.
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/models/friction_pid.hpp"

namespace hybridsim::paper {

using hybrid::HybridArc;
using nlohmann::json;

double sgn(double x);

template <int N>
std::vector<double> to_std(const hybrid::Vec<N>& x) {
  return {x.data(), x.data() + N};
}

// |x|_A of (19) on the first three components (σ, φ, v), F_s = 1 (Table 1).
double dist_A(std::span<const double> x);
// |x|_A at time t (after the jumps at t).
double dist_at(const HybridArc& arc, double t);
// Jumps at times <= t (a settled (30) keeps toggling phi on A every delta).
long resets_before(const HybridArc& arc, double t);

// A derived arc: y = f(x) at every sample (same t, j), e.g. V along a solution.
HybridArc derived(const HybridArc& arc, std::vector<std::string> names,
                  const std::function<void(std::span<const double>, std::span<double>)>& f);
// (σ, φ, v) → (s − r, v, u_PID) of Figs. 4 and 5.
HybridArc physical(const HybridArc& arc, const hybrid::models::FrictionPidParameters& p);

// The reset instants of an arc as a plot-able arc (t, gap since the previous one).
HybridArc inter_reset_arc(const std::vector<double>& times);
// The gaps between consecutive reset times.
json inter_reset_json(const std::vector<double>& jt);

// The samples k0, k0 + 1, ... of an arc, with j counted from sample k0 (so
// that two arcs starting at the same t can be compared by (τ, ε)-closeness).
HybridArc tail_from(const HybridArc& arc, std::size_t k0);

// Least-squares slope of log V against t over the samples with V > floor
// and t >= t_from (the "fitted decay rate": V ≈ C e^{slope t}); NaN with
// fewer than 3 such samples. t_from/t_to: the window actually fitted.
struct LogFit {
  double slope = NAN, t_from = NAN, t_to = NAN;
  long samples = 0;
};
LogFit fit_log_decay(const HybridArc& arc, const std::function<double(std::span<const double>)>& V, double t_from,
                     double floor);

}  // namespace hybridsim::paper
