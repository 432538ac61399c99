#include "hybrid/verification/arc_invariants.hpp"

#include <cmath>
#include <sstream>

namespace hybrid::verification {

std::string ArcInvariantReport::summary() const {
  std::ostringstream os;
  const std::size_t shown = std::min<std::size_t>(violations.size(), 5);
  for (std::size_t i = 0; i < shown; ++i) os << violations[i] << "\n";
  if (violations.size() > shown) os << "... and " << violations.size() - shown << " more\n";
  return os.str();
}

ArcInvariantReport check_arc_invariants(const HybridArc& arc, const ErasedModel& m, const ArcInvariantOptions& o) {
  ArcInvariantReport r;
  auto fail = [&r](std::size_t k, const std::string& what) {
    std::ostringstream os;
    os.precision(17);
    os << "sample " << k << ": " << what;
    r.violations.push_back(os.str());
  };
  const std::size_t n = arc.size();
  const int dim = arc.dim();
  if (n == 0) {
    r.violations.push_back("empty arc: a solution has at least its initial point");
    return r;
  }
  std::vector<double> successors, point;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double dt = arc.t(k + 1) - arc.t(k);
    const long dj = arc.j(k + 1) - arc.j(k);
    if (dt < 0.0) fail(k, "t decreases to the next sample");
    if (dj < 0) fail(k, "j decreases to the next sample");
    if (!((dt > 0.0 && dj == 0) || (dt == 0.0 && dj == 1))) {
      std::ostringstream os;
      os << "step to the next sample has dt = " << dt << ", dj = " << dj << " (exactly one of t, j must increase)";
      fail(k, os.str());
    }
    if (dj == 1 && dt == 0.0) {
      successors.clear();
      m.jump(m.context, arc.t(k), arc.j(k), arc.x(k).data(), successors);
      bool matched = false;
      for (std::size_t s = 0; s + dim <= successors.size(); s += dim) {
        double err = 0.0;
        for (int i = 0; i < dim; ++i) err = std::max(err, std::abs(successors[s + i] - arc.x(k + 1)[i]));
        if (err <= o.jump_tolerance) matched = true;
      }
      if (!matched) fail(k + 1, "the state after the jump is not G of the state before it");
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const bool flow_before = k > 0 && arc.t(k) > arc.t(k - 1);
    const bool flow_after = k + 1 < n && arc.t(k + 1) > arc.t(k);
    if (!(flow_before || flow_after)) continue;
    // Sets of hybrid time are evaluated at (x, t, j) (state_set.hpp).
    point.assign(arc.x(k).begin(), arc.x(k).end());
    point.push_back(arc.t(k));
    point.push_back(static_cast<double>(arc.j(k)));
    const double* x = point.data();
    if (!m.flow_set.contains(x, o.set_tolerance)) {
      std::ostringstream os;
      os << "flow sample outside C (tolerance " << o.set_tolerance << ")";
      fail(k, os.str());
    }
    // The last sample of a flow interval is the located event (or the end).
    const bool last_of_flow = flow_before && !flow_after;
    if (o.priority == Priority::jump && !last_of_flow && m.jump_set.contains(x, 0.0)) {
      fail(k, "flow sample inside D under jump priority");
    }
  }
  return r;
}

}  // namespace hybrid::verification
