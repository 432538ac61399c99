#include "hybrid/solvers/moreau_error_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybrid {

namespace {

// A sample with only jumps before it is the run's start (Algorithm 1's
// initialization applies to its first step); any later one continues it.
bool before_first_step(const HybridArc& arc, std::size_t k) {
  for (std::size_t i = 0; i < k; ++i) {
    if (!arc.is_jump(i)) return false;
  }
  return true;
}

// The steps from x0 over [t0, t1], every state kept; j0 = j1 makes a jump
// end the run (j_reached) instead of happening.
SimulationResult run_interval(const ErasedRelayModel& m, std::span<const double> x0, double t0, double t1, long j,
                              MoreauOptions o, bool at_start) {
  o.continues_run = !at_start;
  return simulate_moreau(m, x0, Horizon{.t0 = t0, .t = t1, .j0 = j, .j = j}, o).simulation;
}

// The run made every step without a jump. A state in D at the end stops it
// there with j_reached (the arc's next sample is that jump): the end too.
bool reached_end(const SimulationResult& r, double t1) {
  if (r.arc.empty() || r.arc.jump_count() != 0) return false;
  if (r.cause == TerminationCause::t_reached) return true;
  return r.cause == TerminationCause::j_reached && r.arc.t(r.arc.size() - 1) == t1;
}

}  // namespace

MoreauRefinement::MoreauRefinement(const ErasedRelayModel& model, const MoreauOptions& options)
    : model_(model), options_(options) {
  options.validate();
  options_.sample_every = 1;
  options_.progress = {};
  options_.recording = ArcRecording::every_sample;
}

SimulationResult MoreauRefinement::recompute(const HybridArc& arc, std::size_t k) const {
  if (k + 1 >= arc.size()) {
    throw InvalidArgument("MoreauRefinement: step " + std::to_string(k) + " -> " + std::to_string(k + 1) +
                          " is beyond the arc's " + std::to_string(arc.size()) + " samples");
  }
  if (arc.is_jump(k)) throw InvalidArgument("MoreauRefinement: step " + std::to_string(k) + " is a jump");
  if (arc.dim() != model_.dim) throw InvalidArgument("MoreauRefinement: the arc's dimension is not the model's");
  const double t0 = arc.t(k), t1 = arc.t(k + 1);
  SimulationResult run = run_interval(model_, arc.x(k), t0, t1, arc.j(k), options_, before_first_step(arc, k));
  const auto next = arc.x(k + 1);
  double diff = reached_end(run, t1) ? 0.0 : std::numeric_limits<double>::infinity(), size = 0.0;
  for (std::size_t i = 0; i < next.size() && std::isfinite(diff); ++i) {
    diff = std::max(diff, std::abs(run.arc.x(run.arc.size() - 1)[i] - next[i]));
    size = std::max(size, std::abs(next[i]));
  }
  if (!(diff <= 1e-12 * (1.0 + size))) {
    std::ostringstream os;
    os.precision(17);
    os << "MoreauRefinement: recomputing step " << k << " (t = " << t0 << " to " << t1 << ") with h = " << options_.h
       << " does not reproduce the arc's sample (largest difference " << diff
       << "): the arc is not the output of this model with these Moreau options";
    throw InvalidArgument(os.str());
  }
  return run;
}

MoreauStepWindow MoreauRefinement::interval(const HybridArc& arc, std::size_t k) const {
  const SimulationResult run = recompute(arc, k);
  MoreauStepWindow w;
  w.dim = arc.dim();
  w.steps = static_cast<long>(run.arc.size()) - 1;
  const auto append = [&w](std::span<const double> y) { w.states.insert(w.states.end(), y.begin(), y.end()); };
  // A single step has no second difference of its own: the state a step
  // before it, the second-to-last of the flow interval ending at x_k.
  if (w.steps == 1 && k >= 1 && !arc.is_jump(k - 1)) {
    const SimulationResult previous = recompute(arc, k - 1);
    append(previous.arc.x(previous.arc.size() - 2));
    w.before = 1;
  }
  for (std::size_t i = 0; i < run.arc.size(); ++i) append(run.arc.x(i));
  // One step beyond, where the arc flows on from x_{k+1} (a step of h, or
  // the shorter last one of tspan).
  if (k + 2 < arc.size() && !arc.is_jump(k + 1)) {
    const double t1 = arc.t(k + 1), t2 = std::min(arc.t(k + 2), t1 + options_.h);
    const SimulationResult after = run_interval(model_, arc.x(k + 1), t1, t2, arc.j(k + 1), options_, false);
    if (reached_end(after, t2) && after.arc.size() >= 2) append(after.arc.x(1));
  }
  return w;
}

std::vector<double> moreau_local_errors(const MoreauStepWindow& w) {
  const long first = -w.before, last = w.size() - 1 - w.before;  // the window's states y_first ... y_last
  if (last - first < 2) return {};
  const auto n = static_cast<std::size_t>(w.dim);
  std::vector<double> e(static_cast<std::size_t>(w.steps) * n, 0.0);
  // |Δ²y_m| for each inner state m, taken by the steps m − 1 → m and m → m + 1.
  for (long m = first + 1; m < last; ++m) {
    const auto a = w.y(m - 1), b = w.y(m), c = w.y(m + 1);
    for (long step : {m - 1, m}) {
      if (step < 0 || step >= w.steps) continue;
      for (std::size_t j = 0; j < n; ++j) {
        double& s = e[static_cast<std::size_t>(step) * n + j];
        s = std::max(s, std::abs(c[j] - 2.0 * b[j] + a[j]));
      }
    }
  }
  return e;
}

MoreauAllowance moreau_error_allowance(const ErasedRelayModel& model, const MoreauOptions& options,
                                       StateGradient gradient, double kappa) {
  if (!gradient) throw InvalidArgument("moreau_error_allowance: the certificate's gradient is required");
  if (!std::isfinite(kappa) || kappa < 1.0) {
    throw InvalidArgument("moreau_error_allowance: kappa = " + std::to_string(kappa) + " must be finite and >= 1");
  }
  MoreauAllowance a;
  auto refinement = std::make_shared<MoreauRefinement>(model, options);
  a.flow_allowance = [refinement, gradient = std::move(gradient), kappa, count = a.without_estimate](
                         const HybridArc& arc, std::size_t k) {
    const MoreauStepWindow w = refinement->interval(arc, k);
    const std::vector<double> e = moreau_local_errors(w);
    if (e.empty()) {
      ++*count;
      return 0.0;
    }
    const auto n = static_cast<std::size_t>(w.dim);
    std::vector<double> g0(n), g1(n);
    double sum = 0.0;
    gradient(w.y(0), g0);
    for (long i = 0; i < w.steps; ++i) {
      gradient(w.y(i + 1), g1);
      for (std::size_t j = 0; j < n; ++j) {
        sum += std::max(std::abs(g0[j]), std::abs(g1[j])) * e[static_cast<std::size_t>(i) * n + j];
      }
      std::swap(g0, g1);
    }
    return kappa * sum;
  };
  return a;
}

}  // namespace hybrid
