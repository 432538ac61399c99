// A plugin model whose flow map reads hybrid time, f(x, t, j) = (j + 1) cos t,
// with one jump x⁺ = x at t ≥ π (D = {t ≥ π, j ≤ 0}). Closed form from
// x0 = 0: x = sin t before the jump, x = sin π + 2 (sin t − sin π) = 2 sin t
// after it (j = 1).
#include <cmath>
#include <numbers>

#include "hybrid/models/plugin.hpp"

struct HybridClock {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  hybrid::Vec<1> flow(const hybrid::Vec<1>&, double t, long j) const {
    return hybrid::Vec<1>{static_cast<double>(j + 1) * std::cos(t)};
  }
  hybrid::Vec<1> jump(const hybrid::Vec<1>& x) const { return x; }
  hybrid::Set<1> flow_set() const { return hybrid::everywhere(); }
  hybrid::Set<1> jump_set() const {
    return hybrid::time_at_least<dim>(std::numbers::pi) && hybrid::jump_count_at_most<dim>(0.0);
  }
};

HYBRID_REGISTER_MODEL(HybridClock, "test-hybrid-clock", "x' = (j + 1) cos t, one jump at t = pi", {}, {0.0})
