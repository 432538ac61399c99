#include "hybrid/verification/representation_check.hpp"

#include <cmath>

#include "hybrid/errors.hpp"

namespace hybrid::verification {

HybridArc project_arc(const HybridArc& automaton, const Projection& projection, const std::vector<std::string>& names,
                      bool drop_identity_jumps) {
  const int n = static_cast<int>(names.size());
  HybridArc out(n, names);
  out.reserve(automaton.size());
  std::vector<double> y(n), prev(n);
  long dropped = 0;
  for (std::size_t k = 0; k < automaton.size(); ++k) {
    projection(automaton.x(k), y);
    if (k > 0 && automaton.is_jump(k - 1) && drop_identity_jumps) {
      double diff = 0.0, scale = 1.0;
      for (int i = 0; i < n; ++i) {
        diff = std::max(diff, std::abs(y[i] - prev[i]));
        scale = std::max(scale, std::abs(prev[i]));
      }
      if (diff <= 1e-12 * scale) {  // identity on the projected state: not a jump of the inclusion
        ++dropped;
        prev = y;
        continue;
      }
    }
    out.push_back(automaton.t(k), automaton.j(k) - dropped, y.data());
    prev = y;
  }
  return out;
}

double sup_distance_at_samples(const HybridArc& a, const HybridArc& b) {
  if (a.dim() != b.dim()) throw InvalidArgument("sup_distance_at_samples: dimensions differ");
  double worst = 0.0;
  const double t_end = b.end_time().t;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double t = std::min(a.t(k), t_end);
    const Eigen::VectorXd xb = b.at(t, b.J(t));
    double d2 = 0.0;
    for (int i = 0; i < a.dim(); ++i) d2 += (a.x(k)[i] - xb[i]) * (a.x(k)[i] - xb[i]);
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst;
}

RepresentationReport compare_representation(const HybridArc& inclusion,
                                            const std::vector<AutomatonCandidate>& candidates,
                                            const Projection& projection, double T, double tau) {
  RepresentationReport rep;
  rep.candidates = static_cast<long>(candidates.size());
  const double t_tol = 1e-9 * (1.0 + std::abs(T));
  for (const auto& c : candidates) {
    for (const auto& s : c.solutions) {
      ++rep.solutions;
      const bool complete = s.arc.end_time().t >= T - t_tol &&
                            (s.cause == TerminationCause::t_reached || s.cause == TerminationCause::j_reached);
      if (!complete) {
        ++rep.ended_early;
        continue;
      }
      ++rep.complete;
      HybridArc projected = project_arc(s.arc, projection, inclusion.component_names());
      const double d = sup_distance_at_samples(projected, inclusion);
      if (d < rep.sup_distance) {
        rep.sup_distance = d;
        rep.matched = c.initial_state;
        rep.matched_arc = std::move(projected);
      }
    }
  }
  if (rep.complete == 0) {
    rep.message =
        "no candidate gave a complete automaton solution (" + std::to_string(rep.ended_early) + " ended early)";
    return rep;
  }
  rep.closeness = tau_epsilon_closeness(rep.matched_arc, inclusion, tau);
  rep.message = "best of " + std::to_string(rep.complete) + " complete automaton solutions";
  return rep;
}

}  // namespace hybrid::verification
