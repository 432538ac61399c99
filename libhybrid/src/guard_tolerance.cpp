// The guard bank's per-atom scales: the magnitude of an atom's terms (its
// rounding tolerance) and its rate along the flow (guard_bank.hpp states
// the tolerance these make).
#include <cmath>
#include <limits>

#include "hybrid/engine/guard_bank.hpp"

namespace hybrid::engine {

double GuardBank::rounding_tolerance(int i, const double* x) const {
  StateSet::BoundForm f;
  const bool bound = i < nc_ ? flow_set_.bound_form(i, f) : jump_set_.bound_form(i - nc_, f);
  if (!bound) return kRoundingRelative * general_terms(i, x);
  const double y = f.factor >= 0 ? x[f.component] * x[f.factor] : x[f.component];
  return kRoundingRelative * (std::abs(y) + std::abs(f.bound));
}

double GuardBank::rate(int i, const double* x, const double* xdot) const {
  const int u = source_[i];
  return u < 0 ? general_rate(i, x, xdot) : form_rate(forms_[u], x, xdot);
}

// Once per distinct bound, then copied to its atoms.
void GuardBank::rates(const double* x, const double* xdot, std::vector<double>& out) const {
  out.resize(ng_);
  const std::size_t nf = forms_.size();
  for (std::size_t u = 0; u < nf; ++u) form_rates_[u] = form_rate(forms_[u], x, xdot);
  for (int i = 0; i < ng_; ++i) out[i] = source_[i] >= 0 ? form_rates_[source_[i]] : general_rate(i, x, xdot);
}

// Central difference of g along ẋ: (g(x + δẋ) − g(x − δẋ)) / 2δ, with δ
// the cube root of ε relative to the state's and the rate's size (the
// usual balance of truncation O(δ²) and cancellation O(ε/δ)).
double GuardBank::general_rate(int i, const double* x, const double* xdot) const {
  double xs = 0.0, vs = 0.0;
  for (int k = 0; k < dim_; ++k) {
    xs = std::max(xs, std::abs(x[k]));
    vs = std::max(vs, std::abs(xdot[k]));
  }
  if (vs == 0.0) return 0.0;
  const double delta = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(xs, 1e-300) / vs;
  if (!(delta > 0.0) || !std::isfinite(delta)) return 0.0;
  for (int k = 0; k < dim_; ++k) probe_[k] = x[k] + delta * xdot[k];
  const double up = atom_value(i, probe_.data());
  for (int k = 0; k < dim_; ++k) probe_[k] = x[k] - delta * xdot[k];
  const double down = atom_value(i, probe_.data());
  const double rate = (up - down) / (2.0 * delta);
  return std::isfinite(rate) ? rate : 0.0;
}

// Σ_k |∂g/∂x_k| |x_k| by one-sided differences: what g's value is made of,
// when the atom is a general function (its constant, if any, is not seen).
double GuardBank::general_terms(int i, const double* x) const {
  const double g0 = atom_value(i, x);
  double terms = 0.0;
  for (int k = 0; k < dim_; ++k) probe_[k] = x[k];
  for (int k = 0; k < dim_; ++k) {
    if (x[k] == 0.0) continue;
    const double delta = std::sqrt(std::numeric_limits<double>::epsilon()) * std::abs(x[k]);
    probe_[k] = x[k] + delta;
    const double slope = (atom_value(i, probe_.data()) - g0) / delta;
    probe_[k] = x[k];
    if (std::isfinite(slope)) terms += std::abs(slope) * std::abs(x[k]);
  }
  return terms;
}

}  // namespace hybrid::engine
