#include "hybrid/verification/state_samplers.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybrid::verification {

int Random::index(int n) {
  if (n < 1) throw InvalidArgument("Random::index: n = " + std::to_string(n) + " must be >= 1");
  const int k = static_cast<int>(uniform() * n);
  return std::min(k, n - 1);
}

Projector fix(int component, double value) {
  return [component, value](std::span<double> x, Random&) { x[component] = value; };
}

Projector choose(int component, std::vector<double> values) {
  if (values.empty()) throw InvalidArgument("choose: component " + std::to_string(component) + " has no values");
  return [component, values = std::move(values)](std::span<double> x, Random& rng) {
    x[component] = values[static_cast<std::size_t>(rng.index(static_cast<int>(values.size())))];
  };
}

Projector fold(int component, std::vector<int> by) {
  return [component, by = std::move(by)](std::span<double> x, Random&) {
    double product = 1.0;
    for (int k : by) product *= x[k];
    const double s = product > 0.0 ? 1.0 : (product < 0.0 ? -1.0 : 0.0);
    x[component] = s * std::abs(x[component]);
  };
}

Projector all_of(std::vector<Projector> projectors) {
  return [projectors = std::move(projectors)](std::span<double> x, Random& rng) {
    for (const auto& p : projectors) {
      if (p) p(x, rng);
    }
  };
}

std::vector<std::vector<double>> thin_values_of(const StateSet& set, const Box& box, const std::vector<int>& skip) {
  const auto n = static_cast<int>(box.lo.size());
  std::vector<std::vector<double>> candidates(static_cast<std::size_t>(n));
  for (int a = 0; a < set.atom_count(); ++a) {
    StateSet::BoundForm b;
    if (!set.bound_form(a, b) || b.factor >= 0 || b.negated || b.component >= n) continue;
    const auto i = static_cast<std::size_t>(b.component);
    if (std::find(skip.begin(), skip.end(), b.component) != skip.end() || !(box.lo[i] < box.hi[i])) continue;
    if (b.bound < box.lo[i] || b.bound > box.hi[i]) continue;
    const bool at_edge = b.upper ? b.bound == box.lo[i] : b.bound == box.hi[i];
    if (!set.atom_is_thin(a) && !at_edge) continue;
    auto& c = candidates[i];
    if (std::find(c.begin(), c.end(), b.bound) == c.end()) c.push_back(b.bound);
  }
  return candidates;
}

Projector thin_parts_of(const StateSet& set, const Box& box, const std::vector<int>& skip) {
  const auto n = static_cast<int>(box.lo.size());
  const auto candidates = thin_values_of(set, box, skip);
  std::vector<std::pair<int, std::vector<double>>> thin;
  for (int i = 0; i < n; ++i) {
    if (!candidates[static_cast<std::size_t>(i)].empty()) thin.emplace_back(i, candidates[static_cast<std::size_t>(i)]);
  }
  if (thin.empty()) return {};
  return [thin = std::move(thin)](std::span<double> x, Random& rng) {
    for (const auto& [i, values] : thin) {
      const double u = rng.uniform();
      if (u < 0.5) x[static_cast<std::size_t>(i)] = values[static_cast<std::size_t>(2.0 * u * values.size())];
    }
  };
}

StateSamples sample_in_set(const StateSet& set, const Box& box, const SamplerOptions& o, const Projector& projector) {
  const std::size_t n = box.lo.size();
  if (n == 0 || box.hi.size() != n) {
    throw InvalidArgument("sample_in_set: box has " + std::to_string(box.lo.size()) + " lower and " +
                          std::to_string(box.hi.size()) + " upper bounds (need the same number, at least 1)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(box.lo[i] <= box.hi[i])) {
      throw InvalidArgument("sample_in_set: box side " + std::to_string(i) + " has lo > hi (or NaN)");
    }
  }
  if (o.count < 1) throw InvalidArgument("sample_in_set: count = " + std::to_string(o.count) + " must be >= 1");
  if (set.reads_hybrid_time()) {
    throw InvalidArgument("sample_in_set: the set depends on hybrid time (t, j); states alone do not sample it");
  }
  const long cap = o.max_attempts > 0 ? o.max_attempts : 1000 * o.count;

  StateSamples s;
  s.dim = static_cast<int>(n);
  s.x.reserve(static_cast<std::size_t>(o.count) * n);
  Random rng(o.seed);
  std::vector<double> x(n);
  long accepted = 0;
  while (accepted < o.count && s.attempts < cap) {
    for (std::size_t i = 0; i < n; ++i) x[i] = rng.uniform(box.lo[i], box.hi[i]);
    if (projector) projector(std::span<double>(x), rng);
    ++s.attempts;
    if (!set.contains(x.data(), o.membership_tolerance)) continue;
    s.x.insert(s.x.end(), x.begin(), x.end());
    ++accepted;
  }
  std::ostringstream os;
  os << "uniform in box ∩ {" << set.describe() << "}" << (projector ? " (projected)" : "") << ", seed " << o.seed
     << ", " << accepted << " of " << s.attempts << " candidates accepted";
  s.source = os.str();
  if (accepted == 0) {
    throw InvalidArgument("sample_in_set: acceptance rate 0 (" + s.source +
                          "); a thin set (an equality atom) needs a projector that sets its fixed components");
  }
  if (accepted < o.count && !o.allow_fewer) {
    throw InvalidArgument("sample_in_set: attempt cap " + std::to_string(cap) + " reached with " +
                          std::to_string(accepted) + " of " + std::to_string(o.count) + " samples (" + s.source + ")");
  }
  return s;
}

StateSamples samples_from_arcs(std::span<const HybridArc> arcs, const StateSet& filter, double tolerance, long stride) {
  if (stride < 1) throw InvalidArgument("samples_from_arcs: stride = " + std::to_string(stride) + " must be >= 1");
  StateSamples s;
  for (const HybridArc& a : arcs) {
    if (a.empty()) continue;
    if (s.dim == 0) s.dim = a.dim();
    if (filter.reads_hybrid_time()) {
      throw InvalidArgument("samples_from_arcs: the filter set depends on hybrid time (t, j)");
    }
    if (a.dim() != s.dim) {
      throw InvalidArgument("samples_from_arcs: arcs of dimensions " + std::to_string(s.dim) + " and " +
                            std::to_string(a.dim()));
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (k % static_cast<std::size_t>(stride) != 0 && k + 1 != a.size()) continue;
      ++s.attempts;
      const auto x = a.x(k);
      if (!filter.contains(x.data(), tolerance)) continue;
      s.x.insert(s.x.end(), x.begin(), x.end());
    }
  }
  std::ostringstream os;
  os << "states of " << arcs.size() << " arc(s) in {" << filter.describe() << "} (tolerance " << tolerance
     << ", stride " << stride << "): " << s.size() << " of " << s.attempts;
  s.source = os.str();
  return s;
}

}  // namespace hybrid::verification
