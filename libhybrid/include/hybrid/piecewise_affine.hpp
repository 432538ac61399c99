#pragma once
// Piecewise-affine data and piecewise-quadratic certificates, declared by a
// model or a certificate so that `hybridsim check --prove` can decide the
// Lyapunov conditions on whole regions (verification/certificate_proof.hpp):
//
//   flow   f(x) = A_i x + b_i + B_i w(x)   on region P_i   (AffineFlowPiece)
//   jump   g(x) = R_k x + s_k              on region D_k   (AffineJumpPiece)
//   V      V(x) = xᵀ H_j x + h_jᵀ x + h0_j  on region V_j  (QuadraticPiece)
//
// A region is a polyhedron: constraints a·x ≤ β, a·x < β or a·x = β.
// Discrete components (modes q, a, b) are fixed by equalities, so every
// region lives in one mode. w(x) are the nonlinear terms the proof cannot
// expand (Stribeck's ψ(v)): each comes with guaranteed bounds over a box,
// and the proof treats it as an unknown within them.
//
// What a declaration promises, and what `--prove` checks on samples before
// it proves anything (the proof is about the declared data):
//  - the flow pieces cover the flow set C (more is allowed: proving on a
//    larger set is sound), and on each, f is the velocity of the solution
//    through x (for a relay inclusion on its switching surface: stick, or
//    the side the solution leaves to, as SurfaceVelocities::solutions);
//  - the jump pieces cover D, with g on each;
//  - the V pieces cover C ∪ D, with V's value there; where several pieces
//    contain x, the condition is proved for each (on a V with kinks, as
//    V̄ₑ (47) at σ = 0, these are the extreme points of Clarke's gradient).
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace hybrid {

struct LinearConstraint {
  enum class Kind { at_most, below, equal };  // a·x ≤ β, a·x < β, a·x = β
  std::vector<double> a{};
  double beta = 0.0;
  Kind kind = Kind::at_most;

  // In floating point, with `slack` on the non-strict kinds.
  bool holds(std::span<const double> x, double slack = 0.0) const;
};

// The conjunction of linear constraints over `dim` components, built with
// the component shorthands (x_i ≤ c, x_i ≥ c, x_i = c, strict x_i > c, ...).
struct Region {
  int dim = 0;
  std::vector<LinearConstraint> constraints{};

  explicit Region(int n = 0) : dim(n) {}
  Region& at_most(int i, double c) { return add(unit(i, 1.0), c, LinearConstraint::Kind::at_most); }
  Region& at_least(int i, double c) { return add(unit(i, -1.0), -c, LinearConstraint::Kind::at_most); }
  Region& below(int i, double c) { return add(unit(i, 1.0), c, LinearConstraint::Kind::below); }
  Region& above(int i, double c) { return add(unit(i, -1.0), -c, LinearConstraint::Kind::below); }
  Region& equal(int i, double c) { return add(unit(i, 1.0), c, LinearConstraint::Kind::equal); }
  // s x_i ≥ 0: x_i ≥ 0 for s > 0, x_i ≤ 0 for s < 0, x_i = 0 for s = 0
  // (q v ≥ 0 with the mode q fixed).
  Region& with_sign(int i, double s) { return s > 0 ? at_least(i, 0.0) : s < 0 ? at_most(i, 0.0) : equal(i, 0.0); }
  // a·x ≤ β (a·x ≥ β as (−a)·x ≤ −β).
  Region& linear_at_most(std::vector<double> a, double beta) {
    return add(std::move(a), beta, LinearConstraint::Kind::at_most);
  }
  Region& linear_at_least(std::vector<double> a, double beta) {
    for (double& v : a) v = -v;
    return add(std::move(a), -beta, LinearConstraint::Kind::at_most);
  }
  // Both regions at once.
  Region& and_also(const Region& other);
  bool contains(std::span<const double> x, double slack = 0.0) const;

 private:
  std::vector<double> unit(int i, double s) const;
  Region& add(std::vector<double> a, double beta, LinearConstraint::Kind kind) {
    constraints.push_back({std::move(a), beta, kind});
    return *this;
  }
};

// A term w(x) of the flow the proof takes as unknown within guaranteed
// bounds: `enclosure(lo, hi)` returns [w_min, w_max] ⊇ {w(x) : lo ≤ x ≤ hi}
// (rounded outward); `value` is w at a point, for the sampled checks of the
// declaration; `components` are the ones it reads (where the proof splits
// to tighten it).
struct BoundedInput {
  std::string name;
  std::vector<int> components{};
  std::function<double(std::span<const double> x)> value{};
  std::function<std::pair<double, double>(std::span<const double> lo, std::span<const double> hi)> enclosure{};
};

struct AffineFlowPiece {
  std::string name;
  Region region;
  Eigen::MatrixXd A;    // dim × dim
  Eigen::VectorXd b;    // dim
  Eigen::MatrixXd B{};  // dim × inputs (empty: no inputs)
};

struct AffineJumpPiece {
  std::string name;
  Region region;
  Eigen::MatrixXd R;  // dim × dim
  Eigen::VectorXd s;  // dim
};

// xᵀ H x + hᵀ x + h0, H symmetric.
struct QuadraticForm {
  Eigen::MatrixXd H;
  Eigen::VectorXd h;
  double h0 = 0.0;

  static QuadraticForm zero(int dim);
  double operator()(std::span<const double> x) const;
};

struct QuadraticPiece {
  std::string name;
  Region region;
  QuadraticForm form;
};

struct PiecewiseQuadratic {
  int dim = 0;
  std::vector<QuadraticPiece> pieces{};
};

// What `hybridsim certify` searches a certificate in (certificate_synthesis.hpp):
// V a quadratic in `components` on each region of `partition`, V ≥ 0,
// decreasing at the rate ⟨∇V, f⟩ ≤ −decay(x), not increasing at jumps, 0
// on the attractor; the proof of what it finds is on the box [lo, hi].
struct CertificateSearch {
  std::vector<int> components{};
  std::vector<std::pair<std::string, Region>> partition{};
  QuadraticForm decay{};
  std::vector<double> lo{}, hi{};
  // The attractor: V ≤ 0 asked on each of these regions (with V ≥ 0 on
  // the partition, V = 0 there), so what is found vanishes where the
  // solutions converge to, as (25), (27), (47) do.
  std::vector<std::pair<std::string, Region>> attractor{};
};

struct PiecewiseAffine {
  int dim = 0;
  std::vector<AffineFlowPiece> flows{};
  std::vector<AffineJumpPiece> jumps{};
  std::vector<BoundedInput> inputs{};
  std::optional<CertificateSearch> search{};  // empty: certify refuses the model
};

// The pieces of a V of the first q.dim components, on states of `dim`
// components (V (25) on the loops that add a timer): zero rows and columns.
PiecewiseQuadratic on_leading_components(const PiecewiseQuadratic& q, int dim);

}  // namespace hybrid
