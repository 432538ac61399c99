#pragma once
// Simulation horizon: TSPAN = [t0, t] and JSPAN = [j0, j], as in the HyEQ
// Toolbox. A solution ends with t_reached when t hits `t`; it may still flow
// at j == `j` but a jump that would make j exceed `j` ends it with j_reached.
#include <limits>

namespace hybrid {

struct Horizon {
  double t0 = 0.0;
  double t = std::numeric_limits<double>::infinity();
  long j0 = 0;
  long j = std::numeric_limits<long>::max();

  // Throws hybrid::InvalidArgument naming the field when the spans are
  // reversed, empty in t and j at once, or not finite where they must be.
  void validate() const;
};

}  // namespace hybrid
