#include "hybrid/verification/counterexample_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hybrid/errors.hpp"
#include "hybrid/model_error.hpp"

namespace hybrid::verification {

namespace {

bool in_box(const Box& box, std::span<const double> x) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= box.lo[i] && x[i] <= box.hi[i])) return false;
  }
  return true;
}

void require_box(const Box& box, std::size_t n, const char* what) {
  if (box.lo.size() != n || box.hi.size() != n) {
    throw InvalidArgument(std::string(what) + ": the box has " + std::to_string(box.lo.size()) +
                          " components, the state " + std::to_string(n));
  }
}

}  // namespace

std::vector<int> held_components(const StateSet& set, const Box& box, std::span<const double> x,
                                 const std::vector<int>& discrete) {
  require_box(box, x.size(), "held_components");
  std::vector<int> held = discrete;
  const auto thin = thin_values_of(set, box, discrete);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool fixed = !(box.lo[i] < box.hi[i]);
    const bool on_thin = std::find(thin[i].begin(), thin[i].end(), x[i]) != thin[i].end();
    if ((fixed || on_thin) && std::find(held.begin(), held.end(), static_cast<int>(i)) == held.end()) {
      held.push_back(static_cast<int>(i));
    }
  }
  std::sort(held.begin(), held.end());
  return held;
}

RefinedCounterexample refine_counterexample(const ViolationFunction& violation, const StateSet& set, const Box& box,
                                            std::span<const double> start, const std::vector<int>& held,
                                            const RefineOptions& o) {
  if (!violation) throw InvalidArgument("refine_counterexample: no violation function");
  require_box(box, start.size(), "refine_counterexample");
  if (!(o.initial_step > 0.0 && o.final_step > 0.0 && o.final_step <= o.initial_step && o.max_evaluations > 0)) {
    throw InvalidArgument("refine_counterexample: need 0 < final_step <= initial_step and max_evaluations > 0");
  }
  if (!in_box(box, start) || !set.contains(start.data(), 0.0)) {
    throw InvalidArgument("refine_counterexample: the start is not in box ∩ set");
  }
  RefinedCounterexample r;
  r.start.assign(start.begin(), start.end());
  r.x = r.start;
  r.held = held;
  const std::size_t n = start.size();
  std::vector<std::size_t> free;
  std::vector<double> step(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::find(held.begin(), held.end(), static_cast<int>(i)) != held.end()) continue;
    if (!(box.lo[i] < box.hi[i])) continue;
    free.push_back(i);
    step[i] = o.initial_step * (box.hi[i] - box.lo[i]);
  }
  const auto evaluate = [&](std::span<const double> x) {
    ++r.evaluations;
    const double v = violation(x);
    return std::isnan(v) ? std::numeric_limits<double>::infinity() : v;
  };
  try {
    r.start_value = r.value = evaluate(r.x);
    double fraction = o.initial_step;
    std::vector<double> trial(n);
    while (!free.empty() && fraction >= o.final_step && r.evaluations < o.max_evaluations && std::isfinite(r.value)) {
      bool moved = false;
      for (const std::size_t i : free) {
        for (const double sign : {1.0, -1.0}) {
          if (r.evaluations >= o.max_evaluations) break;
          trial = r.x;
          trial[i] += sign * step[i];
          if (!in_box(box, trial) || !set.contains(trial.data(), 0.0)) continue;
          const double v = evaluate(trial);
          if (v > r.value) {
            r.value = v;
            r.x = trial;
            moved = true;
            break;
          }
        }
      }
      if (!moved) {
        fraction *= 0.5;
        for (const std::size_t i : free) step[i] *= 0.5;
      }
    }
  } catch (const ModelError& e) {
    r.model_error = e.what();
  }
  return r;
}

RefinedCounterexample refine_counterexample(const ViolationFunction& violation, const StateSet& set, const Box& box,
                                            const std::vector<std::vector<double>>& starts,
                                            const std::vector<int>& discrete, const RefineOptions& options) {
  if (starts.empty()) throw InvalidArgument("refine_counterexample: no start");
  RefinedCounterexample best;
  bool first = true;
  for (const auto& x : starts) {
    RefinedCounterexample r =
        refine_counterexample(violation, set, box, x, held_components(set, box, x, discrete), options);
    if (first || r.value > best.value || (!r.model_error.empty() && best.model_error.empty())) {
      best = std::move(r);
      first = false;
    }
    if (!best.model_error.empty()) break;
  }
  return best;
}

std::vector<AtomAt> atoms_at(const StateSet& set, std::span<const double> x, const std::vector<std::string>& components,
                             double active_tolerance) {
  double size = 0.0;
  for (const double v : x) size = std::max(size, std::abs(v));
  std::vector<AtomAt> out;
  for (int i = 0; i < set.atom_count(); ++i) {
    AtomAt a;
    a.name = components.empty() ? set.atom_name(i) : set.atom_name(i, components);
    a.value = set.atom_value(i, x.data());
    a.holds = a.value >= 0.0;
    a.active = std::abs(a.value) <= active_tolerance * (1.0 + size);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace hybrid::verification
