#pragma once
// Deciding Q(x) ≤ tolerance on a whole polyhedron ∩ box, for a quadratic Q
// with interval coefficients plus bounded nonlinear terms:
//
//   Q(x) = xᵀ H x + hᵀ x + h0 + Σ_k w_k(x) (a_kᵀ x + a0_k),   w_k(x) ∈ enclosure_k(cell)
//
// by branch and bound with rigorous (outward-rounded) arithmetic. On each
// cell the bound is the centred form around the cell's midpoint c, with
// y = x − c ∈ [−r, r]:
//
//   Q(c + y) = Q(c) + Σ_i (g_i y_i + H_ii y_i²) + Σ_{i≠j} H_ij y_i y_j,   g = ∇Q(c),
//
// each one-dimensional part g_i y + H_ii y² maximised exactly on [−r_i, r_i]
// (so −c v² is bounded by 0 on a cell that touches v = 0, where a plain
// centred form leaves c r² > 0), and the cross terms by |H_ij| r_i r_j; or,
// whichever is smaller, Q(c) + Σ |g_i| r_i + max(0, λ_max(H)) |r|² (for
// −(x − y)², zero along a diagonal, where the cross terms dominate).
// Where a constraint ℓ ≤ 0 of the region cuts the cell, Q − λℓ (λ ≥ 0,
// cancelling ∇Q's component along ℓ's normal) bounds Q on the region: a
// cell on a slanted face where Q vanishes is then bounded by O(r²).
// Q is affine in w, so its maximum over the w-box is at one of its corners:
// the bound is the largest over the corners of the enclosures on the cell.
// Coefficients that cancel exactly in the condition (the identity
// AᵀP + PA = −c e₃e₃ᵀ) are intervals of width ~1e-16 around 0 here, which
// is why the conditions are formed as quadratic forms first
// (certificate_proof.cpp) instead of bounding V's gradient and f apart.
//
// A cell is dropped when a constraint is certainly violated on it, proved
// when its bound is ≤ tolerance, split (at the midpoint of the coordinate
// whose width most inflates the bound) otherwise. Its midpoint, when it is
// certainly in the region, is tried as a counterexample: Q's lower bound
// there > tolerance is a proof that the condition fails.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hybrid/piecewise_affine.hpp"

namespace hybrid::verification {

struct Bounds {
  double lo = 0.0, hi = 0.0;
};

// Q with interval coefficients, H row-major dim × dim and symmetric.
struct IntervalQuadratic {
  int dim = 0;
  std::vector<Bounds> H{}, h{};
  Bounds h0{};
};

// a·x + a0 with interval coefficients.
struct IntervalAffine {
  std::vector<Bounds> a{};
  Bounds a0{};
};

// a·x (≤ | < | =) β with interval coefficients (the pull-back of a region
// through a jump map is computed, not given): a cell is dropped only when
// the constraint fails for every coefficient in the intervals.
struct IntervalConstraint {
  std::vector<Bounds> a{};
  Bounds beta{};
  LinearConstraint::Kind kind = LinearConstraint::Kind::at_most;
};

IntervalConstraint exact_constraint(const LinearConstraint& c);

// Narrows [lo, hi] by the constraints on one component with exact
// coefficients (x_i ≤ β/a_i, ≥, =; rounded outward). False: empty.
bool tighten_box(std::vector<double>& lo, std::vector<double>& hi, const std::vector<IntervalConstraint>& region);

struct ConditionOnRegion {
  std::vector<double> lo{}, hi{};  // the box; lo_i == hi_i fixes component i
  std::vector<IntervalConstraint> region{};
  IntervalQuadratic value{};
  // One per input: Q += w_k(x) · (a_kᵀ x + a0_k).
  std::vector<IntervalAffine> input_coefficients{};
  std::vector<const BoundedInput*> inputs{};
  // A point whose lower bound exceeds the tolerance is a counterexample
  // only when this agrees (empty: always); else the search goes on.
  std::function<bool(std::span<const double> x)> confirm{};
};

struct RegionProofOptions {
  double tolerance = 1e-9;  // absolute, in Q's units
  long max_boxes = 400000;  // cells examined before the rest is left undecided
  // A coordinate is not split below this fraction of its width in the box.
  double min_relative_width = 1e-9;
};

struct RegionProofResult {
  enum class Verdict { proved, fails, undecided };
  Verdict verdict = Verdict::undecided;
  bool empty = false;  // the region ∩ box is empty (proved, vacuously)
  std::vector<double> counterexample{};
  Bounds value{};  // rigorous bounds of Q at the counterexample
  long boxes = 0;  // cells examined
  long undecided_boxes = 0;
  // In the components that are not fixed: the cells left, and the box's.
  double undecided_volume = 0.0, volume = 0.0;
  // Up to 4 of the cells left, as (lo, hi).
  std::vector<std::pair<std::vector<double>, std::vector<double>>> undecided_examples{};
};

RegionProofResult prove_at_most(const ConditionOnRegion& condition, const RegionProofOptions& options = {});

// Rigorous bounds of Q at a point (the inputs' enclosures at the point).
Bounds value_at(const ConditionOnRegion& condition, std::span<const double> x);

}  // namespace hybrid::verification
