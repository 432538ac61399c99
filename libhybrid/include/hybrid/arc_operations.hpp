#pragma once
// Operations on hybrid arcs that return new arcs or summaries of the domain:
// resampling on a time grid, restriction in t or j, component selection,
// pointwise transforms, and flow-interval lengths.
//
// Every function takes a valid arc (t and j nondecreasing; each step either
// flows, t increasing with j constant, or jumps, t equal with j + 1 — see
// invariants 1-2 of hybrid/verification/arc_invariants.hpp) and never
// modifies it. Bad arguments throw hybrid::InvalidArgument naming the value.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"

namespace hybrid {

// What interpolate_on_grid returns at a grid time where the arc jumps (one or
// several jumps at that instant, i.e. several samples with that t).
enum class JumpPolicy {
  before,  // the first sample at that t (smallest j): the value before the jumps
  after,   // the last sample at that t (largest j): the value after the jumps
  both,    // every sample at that t, one output sample per j
  mean,    // componentwise mean of the first and last values, with the largest j
  nan,     // quiet NaN in every component, with the largest j
};

// The arc's state at each grid time, linearly interpolated inside flow
// intervals. Output j: the arc's j at that time; at a jump instant the
// smallest j for `before`, every j for `both`, the largest j otherwise.
// The grid must be nondecreasing and inside [t_first, t_last].
// With `both` and a strictly increasing grid that contains every jump time,
// the result is again a valid hybrid arc; otherwise a step between two grid
// points that straddle a jump increases t and j together, and a repeated grid
// time repeats its output samples.
HybridArc interpolate_on_grid(const HybridArc& arc, std::span<const double> times, JumpPolicy policy);

// The part of the arc with t_lo <= t <= t_hi. When t_lo (t_hi) falls strictly
// inside a flow step, a sample interpolated at t_lo (t_hi) is added so that
// the result starts (ends) exactly there; a bound outside the arc's time span
// simply keeps the arc's own end. Throws if t_lo > t_hi or nothing is left.
HybridArc restrict_t(const HybridArc& arc, double t_lo, double t_hi);

// The samples with j_lo <= j <= j_hi. Throws if nothing is left.
HybridArc restrict_j(const HybridArc& arc, long j_lo, long j_hi);

// The listed components, in the listed order, with their names. Indices are
// 0-based; a repeated index or name repeats the component. Throws for an
// empty list or an unknown index or name (the first component of that name
// is taken if names repeat).
HybridArc select_components(const HybridArc& arc, std::span<const int> indices);
HybridArc select_components(const HybridArc& arc, std::span<const std::string> names);

// y = f(x) at every sample, same t and j. f must write all out_dim components
// of y; a component it leaves unwritten reads NaN (y is reset before each
// call so that a stale value from the previous sample cannot leak through).
HybridArc transform(const HybridArc& arc, int out_dim, std::vector<std::string> out_names,
                    const std::function<void(std::span<const double> x, std::span<double> y)>& f);

// Length t_{j+1} - t_j of the flow interval of every j of the domain, in
// order of j (from the arc's first j to its last). A length is zero when the
// arc flows for no time at that j:
//  - an instant with several jumps (the j strictly between the first and
//    the last jump at that instant),
//  - a jump at the first sample (the arc's first j lives only at t_0),
//  - a jump at the last sample (the arc's last j lives only at T),
//  - a single-sample arc.
// An arc with no jumps has one interval, [t_0, T]. An empty arc gives {}.
std::vector<double> flow_lengths(const HybridArc& arc);

// T - t_0, the sum of flow_lengths (0 for an empty arc).
double total_flow_time(const HybridArc& arc);

// The smallest flow_lengths entry; with ignore_zero_length, the smallest
// positive one (so a burst of jumps at one instant does not mask the real
// dwell time between jumps). For an arc with no jumps: its single interval.
// Throws for an empty arc, and with ignore_zero_length when every interval
// has zero length.
double shortest_flow_interval(const HybridArc& arc, bool ignore_zero_length = false);

}  // namespace hybrid
