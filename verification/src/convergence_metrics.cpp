#include "hybrid/verification/convergence_metrics.hpp"

#include <cmath>
#include <limits>

#include "hybrid/errors.hpp"

namespace hybrid::verification {

double settling_time(const HybridArc& arc, const StateFunction& distance, double threshold) {
  if (arc.empty()) throw InvalidArgument("settling_time: empty arc");
  if (!(threshold >= 0.0)) throw InvalidArgument("settling_time: threshold must be >= 0");
  // Scan backwards for the last sample above the threshold.
  for (std::size_t k = arc.size(); k-- > 0;) {
    const double d = distance(arc.x(k));
    if (!(d <= threshold)) {  // NaN counts as not settled
      if (k + 1 == arc.size()) return std::numeric_limits<double>::infinity();
      return arc.t(k + 1);
    }
  }
  return arc.t(0);
}

double max_after(const HybridArc& arc, const StateFunction& f, double t_from) {
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < arc.size(); ++k) {
    if (arc.t(k) >= t_from) m = std::max(m, f(arc.x(k)));
  }
  return m;
}

}  // namespace hybrid::verification
