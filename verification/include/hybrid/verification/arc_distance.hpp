#pragma once
// How far apart two hybrid arcs are, for comparing solutions that jump at
// slightly different times (see "Comparing solutions" in docs/numerics.md).
//
// (τ, ε)-closeness (Goebel, Sanfelice, Teel 2012, Def. 5.23, in its t + j ≤ τ
// form): φ1 and φ2 are (τ, ε)-close if for every (t, j) ∈ dom φ1 with
// t + j ≤ τ there is s with (s, j) ∈ dom φ2, |t − s| < ε and
// |φ1(t, j) − φ2(s, j)| < ε, and vice versa.
//
// Conventions used by both functions below:
//  - state distance: the Euclidean norm ‖·‖₂; time and state combine as
//    d((t, x), (s, y)) = max(|t − s|, ‖x − y‖₂), a norm on R^(1+n);
//  - between samples, an arc is the linear interpolant of its samples (the
//    same as HybridArc::at), so each flow interval is a polyline in (t, x).
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"

namespace hybrid::verification {

struct ClosenessReport {
  // The infimum of the ε for which the arcs are (τ, ε)-close. The infimum
  // is not attained: the definition asks for strict inequalities and the
  // largest point-to-arc distance is attained (compact domains), so every
  // ε > epsilon is valid and epsilon itself is not. Infinity when no ε will
  // do (see reason).
  double epsilon = 0.0;
  // epsilon_per_j[i] is the part of epsilon due to jump index j = j_0 + i
  // (j_0 the arcs' common first j): the largest distance from a point (t, j)
  // with t + j ≤ τ of either arc to the other arc's flow interval j.
  // epsilon == max(epsilon_per_j) (0 if empty). Empty when epsilon is infinite.
  std::vector<double> epsilon_per_j;
  // Jumps inside the window: the largest j with t + j ≤ τ in either arc,
  // minus j_0 (0 when τ ends before the first jump of both arcs).
  long jumps_compared = 0;
  // Why epsilon is infinite ("jump counts differ: ..."); empty otherwise.
  std::string reason;
};

// The infimum ε of (τ, ε)-closeness of a and b, computed per jump index.
//
// The window t + j ≤ τ restricts the points that must be matched, not their
// matches: as in the definition, a point (t, j) of a in the window may be
// matched by any (s, j) of b's whole flow interval j, even one with s + j > τ.
// So the result is infinite exactly when one arc reaches, inside the window,
// a jump index that the other arc's domain does not have at all ("jump counts
// differ") or when the arcs start at different j. When the window contains
// the whole of both arcs this is the same as "different jump counts".
//
// Accuracy (details in arc_distance.cpp): distances from a sample to the
// other polyline are computed in closed form, so when the supremum sits at a
// sample — the usual case: ends of flow intervals, jump instants — epsilon is
// exact up to rounding of the sample differences. A supremum inside a flow
// step is found by a rigorous branch and bound, to a relative tolerance of
// 1e-13 (or the rounding level of the coordinates, if larger).
//
// Cost: O((n + m) · w), n and m the sample counts and w the number of
// samples of the other arc within a time window of ± the local distance
// (about ε) around each sample: w = O(1) when ε is a few step sizes, but
// w ≈ 2ε/Δt when ε ≫ Δt. Measured (Release, one core, two 2-D arcs of 1e5
// samples, Δt = 1e-4): ε = 1e-3 → 0.05 s, ε = 1e-2 → 0.2 s, ε = 0.1 → 2 s.
//
// Throws InvalidArgument for an empty arc, different dimensions, a NaN τ, or
// an arc whose t or j decrease or whose j steps by more than 1.
ClosenessReport tau_epsilon_closeness(const HybridArc& a, const HybridArc& b, double tau);

// The Hausdorff distance between the graphs {(t, x)} of a and b, ignoring j:
// the larger of sup over points of a of the distance to b's graph and vice
// versa, with the norm max(|Δt|, ‖Δx‖₂). A time-tolerant sup norm for arcs
// without jumps (or to compare a jumping arc with a differential-inclusion
// solution that re-indexes j). The graph of an arc is its flow steps (the
// segments between consecutive samples with increasing t) plus any sample
// that touches no flow step; a jump adds the two end points, never the
// vertical segment between them. Interior points of flow steps count too, not
// only samples; accuracy and cost as for tau_epsilon_closeness.
// Throws InvalidArgument for an empty arc, different dimensions, or t that
// decreases.
double graph_sup_distance(const HybridArc& a, const HybridArc& b);

}  // namespace hybrid::verification
