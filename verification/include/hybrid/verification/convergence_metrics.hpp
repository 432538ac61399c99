#pragma once
// Convergence metrics along a solution: the distance to an attractor
// evaluated on the samples, and the settling time.
#include <functional>
#include <span>

#include "hybrid/hybrid_arc.hpp"

namespace hybrid::verification {

using StateFunction = std::function<double(std::span<const double>)>;

// The first sample time after which `distance` stays at or below `threshold`
// at every later sample (the last time it was above, or t₀ if never).
// +∞ when the last sample is above the threshold (not settled within the
// horizon). Sample-based: between samples the arc is not examined, so the
// resolution is the sample spacing.
double settling_time(const HybridArc& arc, const StateFunction& distance, double threshold);

// The largest value of `f` over the samples at or after time t_from.
double max_after(const HybridArc& arc, const StateFunction& f, double t_from);

}  // namespace hybrid::verification
