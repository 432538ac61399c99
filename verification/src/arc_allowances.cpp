#include "hybrid/verification/arc_allowances.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybrid::verification {

StepAllowance integration_error_allowance(const Certificate& V, double rtol, double atol, double kappa) {
  const auto finite_nonnegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!finite_nonnegative(rtol) || !finite_nonnegative(atol) || rtol + atol == 0.0 || !std::isfinite(kappa) ||
      kappa < 1.0) {
    std::ostringstream os;
    os << "integration_error_allowance: rtol = " << rtol << ", atol = " << atol << ", kappa = " << kappa
       << " (need rtol, atol finite and >= 0, not both 0, and kappa finite and >= 1)";
    throw InvalidArgument(os.str());
  }
  if (!V.V) throw InvalidArgument("integration_error_allowance: certificate '" + V.name + "' has no V");
  // One scratch per allowance function; the function is called from one
  // check at a time (check_along_arcs is sequential).
  struct State {
    GradientFunction magnitudes;
    int dim = 0;
    std::vector<double> dV, g;
  };
  auto state = std::make_shared<State>();
  return [state, V, rtol, atol, kappa](const HybridArc& arc, std::size_t k) {
    if (k + 1 >= arc.size()) throw InvalidArgument("integration_error_allowance: step beyond the arc");
    const int n = arc.dim();
    const auto size = static_cast<std::size_t>(n);
    if (!state->magnitudes || state->dim != n) {
      state->magnitudes = gradient_magnitudes(V, n);
      state->dim = n;
      state->dV.resize(size);
      state->g.resize(size);
    }
    const auto x0 = arc.x(k), x1 = arc.x(k + 1);
    // |∂V| at both ends (for a jump step, at x_k only: x_{k+1} is g's
    // value, exact given x_k).
    const bool jump = arc.is_jump(k);
    auto& dV = state->dV;
    std::fill(dV.begin(), dV.end(), 0.0);
    for (const auto x : {x0, x1}) {
      state->magnitudes(x, state->g);
      for (std::size_t i = 0; i < size; ++i) dV[i] = std::max(dV[i], state->g[i]);
      if (jump) break;
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < size; ++i) {
      const double scale = jump ? std::abs(x0[i]) : std::max(std::abs(x0[i]), std::abs(x1[i]));
      sum += dV[i] * (rtol * scale + atol);
    }
    return kappa * std::sqrt(static_cast<double>(n)) * sum;
  };
}

}  // namespace hybrid::verification
