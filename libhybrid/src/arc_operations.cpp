#include "hybrid/arc_operations.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybrid {
namespace {

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void require_nonempty(const HybridArc& arc, const char* function) {
  if (arc.empty()) throw InvalidArgument(std::string(function) + ": the arc is empty");
}

// x at time t strictly inside the flow step k0 -> k0 + 1 (t_{k0} < t < t_{k0+1}),
// written to out. Same formula as HybridArc::at, so both agree bit for bit.
void interpolate_step(const HybridArc& arc, std::size_t k0, double t, std::span<double> out) {
  const std::size_t k1 = k0 + 1;
  const double w = (t - arc.t(k0)) / (arc.t(k1) - arc.t(k0));
  const auto x0 = arc.x(k0);
  const auto x1 = arc.x(k1);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (1.0 - w) * x0[i] + w * x1[i];
}

// Rejects a grid before any output is produced, so that an error never
// leaves half a result behind.
void validate_grid(const HybridArc& arc, std::span<const double> grid) {
  const double t_first = arc.t(0);
  const double t_last = arc.t(arc.size() - 1);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    // Written as !(inside) so that a NaN grid time is rejected too.
    if (!(grid[i] >= t_first && grid[i] <= t_last)) {
      throw InvalidArgument("interpolate_on_grid: grid time t = " + number(grid[i]) + " (index " + std::to_string(i) +
                            ") is outside the arc's time span [" + number(t_first) + ", " + number(t_last) + "]");
    }
    if (i > 0 && grid[i] < grid[i - 1]) {
      throw InvalidArgument("interpolate_on_grid: the grid is not nondecreasing: times[" + std::to_string(i) + "] = " +
                            number(grid[i]) + " < times[" + std::to_string(i - 1) + "] = " + number(grid[i - 1]));
    }
  }
}

}  // namespace

HybridArc interpolate_on_grid(const HybridArc& arc, std::span<const double> grid, JumpPolicy policy) {
  require_nonempty(arc, "interpolate_on_grid");
  validate_grid(arc, grid);
  const std::vector<double>& t = arc.times();
  HybridArc out(arc.dim(), arc.component_names());
  out.reserve(grid.size());
  std::vector<double> value(static_cast<std::size_t>(arc.dim()));
  const auto push_sample = [&](std::size_t k) { out.push_back(arc.t(k), arc.j(k), arc.x(k).data()); };

  // The grid is nondecreasing, so each search starts where the previous one
  // ended: O(m log n) overall, never revisiting the arc's head.
  auto search_from = t.begin();
  for (const double g : grid) {
    const auto first = std::lower_bound(search_from, t.end(), g);  // != end: g <= t_last
    search_from = first;
    const std::size_t k_first = static_cast<std::size_t>(first - t.begin());
    if (*first != g) {
      // t_{k-1} < g < t_k (k >= 1 because g >= t_first): a flow step, one j.
      interpolate_step(arc, k_first - 1, g, value);
      out.push_back(g, arc.j(k_first), value.data());
      continue;
    }
    const std::size_t k_last = static_cast<std::size_t>(std::upper_bound(first, t.end(), g) - t.begin()) - 1;
    if (arc.j(k_first) == arc.j(k_last)) {  // no jump at g: the sample itself
      push_sample(k_first);
      continue;
    }
    switch (policy) {
      case JumpPolicy::before:
        push_sample(k_first);
        break;
      case JumpPolicy::after:
        push_sample(k_last);
        break;
      case JumpPolicy::both:
        for (std::size_t k = k_first; k <= k_last; ++k) push_sample(k);
        break;
      case JumpPolicy::mean: {
        const auto x0 = arc.x(k_first);
        const auto x1 = arc.x(k_last);
        for (std::size_t i = 0; i < value.size(); ++i) value[i] = 0.5 * (x0[i] + x1[i]);
        out.push_back(g, arc.j(k_last), value.data());
        break;
      }
      case JumpPolicy::nan:
        std::fill(value.begin(), value.end(), std::numeric_limits<double>::quiet_NaN());
        out.push_back(g, arc.j(k_last), value.data());
        break;
    }
  }
  return out;
}

HybridArc restrict_t(const HybridArc& arc, double t_lo, double t_hi) {
  require_nonempty(arc, "restrict_t");
  if (!(t_lo <= t_hi)) {
    throw InvalidArgument("restrict_t: t_lo = " + number(t_lo) + " must not exceed t_hi = " + number(t_hi));
  }
  HybridArc out(arc.dim(), arc.component_names());
  std::vector<double> value(static_cast<std::size_t>(arc.dim()));
  for (std::size_t k = 0; k < arc.size(); ++k) {
    // A bound strictly inside the flow step k-1 -> k gets its own sample.
    // (Inside a step means t_{k-1} < bound < t_k, so jumps never qualify.)
    const bool lo_inside = k > 0 && arc.t(k - 1) < t_lo && t_lo < arc.t(k);
    const bool hi_inside = k > 0 && arc.t(k - 1) < t_hi && t_hi < arc.t(k);
    if (lo_inside) {
      interpolate_step(arc, k - 1, t_lo, value);
      out.push_back(t_lo, arc.j(k), value.data());
    }
    if (hi_inside && t_hi != t_lo) {  // t_lo == t_hi: the one sample above suffices
      interpolate_step(arc, k - 1, t_hi, value);
      out.push_back(t_hi, arc.j(k), value.data());
    }
    if (arc.t(k) > t_hi) break;
    if (arc.t(k) >= t_lo) out.push_back(arc.t(k), arc.j(k), arc.x(k).data());
  }
  if (out.empty()) {
    throw InvalidArgument("restrict_t: no part of the arc lies in [" + number(t_lo) + ", " + number(t_hi) +
                          "] (the arc spans [" + number(arc.t(0)) + ", " + number(arc.t(arc.size() - 1)) + "])");
  }
  return out;
}

HybridArc restrict_j(const HybridArc& arc, long j_lo, long j_hi) {
  require_nonempty(arc, "restrict_j");
  HybridArc out(arc.dim(), arc.component_names());
  for (std::size_t k = 0; k < arc.size(); ++k) {
    if (arc.j(k) >= j_lo && arc.j(k) <= j_hi) out.push_back(arc.t(k), arc.j(k), arc.x(k).data());
  }
  if (out.empty()) {
    throw InvalidArgument("restrict_j: no sample with j in [" + std::to_string(j_lo) + ", " + std::to_string(j_hi) +
                          "] (the arc has j from " + std::to_string(arc.j(0)) + " to " +
                          std::to_string(arc.j(arc.size() - 1)) + ")");
  }
  return out;
}

HybridArc select_components(const HybridArc& arc, std::span<const int> indices) {
  if (indices.empty()) throw InvalidArgument("select_components: no component selected");
  std::vector<std::string> names;
  names.reserve(indices.size());
  for (const int i : indices) {
    if (i < 0 || i >= arc.dim()) {
      throw InvalidArgument("select_components: component index " + std::to_string(i) + " is out of range [0, " +
                            std::to_string(arc.dim()) + ")");
    }
    names.push_back(arc.component_names()[static_cast<std::size_t>(i)]);
  }
  HybridArc out(static_cast<int>(indices.size()), std::move(names));
  out.reserve(arc.size());
  std::vector<double> y(indices.size());
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const auto x = arc.x(k);
    for (std::size_t c = 0; c < indices.size(); ++c) y[c] = x[static_cast<std::size_t>(indices[c])];
    out.push_back(arc.t(k), arc.j(k), y.data());
  }
  return out;
}

HybridArc select_components(const HybridArc& arc, std::span<const std::string> names) {
  const std::vector<std::string>& known = arc.component_names();
  std::vector<int> indices;
  indices.reserve(names.size());
  for (const std::string& name : names) {
    const auto it = std::find(known.begin(), known.end(), name);
    if (it == known.end()) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      throw InvalidArgument("select_components: unknown component name '" + name + "' (the arc has: " + list + ")");
    }
    indices.push_back(static_cast<int>(it - known.begin()));
  }
  return select_components(arc, std::span<const int>(indices));
}

HybridArc transform(const HybridArc& arc, int out_dim, std::vector<std::string> out_names,
                    const std::function<void(std::span<const double> x, std::span<double> y)>& f) {
  HybridArc out(out_dim, std::move(out_names));  // validates out_dim and the names
  out.reserve(arc.size());
  std::vector<double> y(static_cast<std::size_t>(out_dim));
  for (std::size_t k = 0; k < arc.size(); ++k) {
    std::fill(y.begin(), y.end(), std::numeric_limits<double>::quiet_NaN());
    f(arc.x(k), y);
    out.push_back(arc.t(k), arc.j(k), y.data());
  }
  return out;
}

std::vector<double> flow_lengths(const HybridArc& arc) {
  std::vector<double> lengths;
  for (const FlowInterval& iv : arc.flow_intervals()) lengths.push_back(iv.length());
  return lengths;
}

double total_flow_time(const HybridArc& arc) {
  // T - t_0 directly rather than the sum of the lengths: no accumulated
  // rounding, and equal to the sum in exact arithmetic.
  return arc.empty() ? 0.0 : arc.t(arc.size() - 1) - arc.t(0);
}

double shortest_flow_interval(const HybridArc& arc, bool ignore_zero_length) {
  require_nonempty(arc, "shortest_flow_interval");
  double shortest = std::numeric_limits<double>::infinity();
  for (const double length : flow_lengths(arc)) {
    if (ignore_zero_length && length == 0.0) continue;
    shortest = std::min(shortest, length);
  }
  if (shortest == std::numeric_limits<double>::infinity()) {
    throw InvalidArgument("shortest_flow_interval: every flow interval has zero length (the arc never flows)");
  }
  return shortest;
}

}  // namespace hybrid
