#include "hybrid/verification/region_prover.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "hybrid/errors.hpp"
#include "outward_interval.hpp"

namespace hybrid::verification {

namespace {

using detail::Interval;
using Kind = LinearConstraint::Kind;

Interval iv(const Bounds& b) { return Interval(b.lo, b.hi); }

// Added to Q's affine part: −Σ λ_k (a_k·x − β_k).
struct Shift {
  std::vector<Interval> lin;
  Interval con;
};

struct Cell {
  std::vector<double> lo, hi;
  std::vector<char> active;  // constraints not yet known to hold on the whole cell
};

// sup over y ∈ [0, r] of g·y + H·y² for the worst coefficients g ∈ [g], H ∈
// [H] (the sup is at g = sup g for y ≥ 0, at H = sup H). Rounded up.
double one_sided_max(double g, double H, double r) {
  if (r == 0.0) return 0.0;
  const Interval R(r), G(g), HH(H);
  const double at_r = (G * R + HH * R * R).upper();
  if (H >= 0.0) return std::max(0.0, at_r);  // convex: at an end (0 gives 0)
  if (g <= 0.0) return 0.0;                  // concave, decreasing from y = 0
  const Interval y_star = G / (-2.0 * HH);
  if (y_star.lower() >= r) return std::max(0.0, at_r);  // still rising at r
  return (-(G * G) / (4.0 * HH)).upper();               // the vertex, an upper bound wherever it is
}

class Bounder {
 public:
  explicit Bounder(const ConditionOnRegion& c) : c_(c), n_(c.value.dim), H_mid_(n_, n_), H_rad_(n_, n_) {
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        const Bounds& b = c.value.H[static_cast<std::size_t>(i * n_ + j)];
        H_mid_(i, j) = 0.5 * (b.lo + b.hi);
        H_rad_(i, j) = (Interval(b.hi) - Interval(H_mid_(i, j))).upper();
      }
    }
    H_mid_ = 0.5 * (H_mid_ + H_mid_.transpose()).eval();
  }

  // λ_max of H's midpoint on the free components (bit i of `mask`), plus a
  // margin for the eigensolver's error (backward stable: the computed
  // eigenvalues are those of a matrix within ~n ε ‖H‖ of it; the margin is
  // 1e-12 ‖H‖_F, thousands of times that).
  double largest_eigenvalue(unsigned mask) const {
    const auto it = eigen_cache_.find(mask);
    if (it != eigen_cache_.end()) return it->second;
    std::vector<int> idx;
    for (int i = 0; i < n_; ++i) {
      if (mask & (1u << i)) idx.push_back(i);
    }
    Eigen::MatrixXd sub(idx.size(), idx.size());
    for (std::size_t a = 0; a < idx.size(); ++a) {
      for (std::size_t b = 0; b < idx.size(); ++b) sub(a, b) = H_mid_(idx[a], idx[b]);
    }
    double lambda = 0.0;
    if (!idx.empty()) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sub, Eigen::EigenvaluesOnly);
      lambda = es.eigenvalues().maxCoeff() + 1e-12 * (1.0 + sub.norm());
    }
    eigen_cache_.emplace(mask, lambda);
    return lambda;
  }

  // The corners of the inputs' enclosures on [lo, hi].
  // The inputs' enclosures on [lo, hi], checked.
  std::vector<std::pair<double, double>> enclosures(const std::vector<double>& lo,
                                                    const std::vector<double>& hi) const {
    std::vector<std::pair<double, double>> out;
    for (const BoundedInput* in : c_.inputs) {
      const auto [wl, wh] = in->enclosure(lo, hi);
      if (!(wl <= wh) || !std::isfinite(wl) || !std::isfinite(wh)) {
        throw InvalidArgument("input " + in->name + ": its enclosure is not a finite interval");
      }
      out.emplace_back(wl, wh);
    }
    return out;
  }
  // Their corners.
  static std::vector<std::vector<double>> corners(const std::vector<std::pair<double, double>>& ranges) {
    std::vector<std::vector<double>> out{{}};
    for (const auto& [wl, wh] : ranges) {
      std::vector<std::vector<double>> next;
      for (const auto& w : out) {
        for (double v : wl == wh ? std::vector<double>{wl} : std::vector<double>{wl, wh}) {
          next.push_back(w);
          next.back().push_back(v);
        }
      }
      out = std::move(next);
    }
    return out;
  }

  // Linear coefficients h + Σ_k w_k a_k and constant h0 + Σ_k w_k a0_k,
  // plus `shift` (a multiple of constraints, below).
  void affine_part(const std::vector<double>& w, const Shift* shift, std::vector<Interval>& lin, Interval& con) const {
    lin.assign(static_cast<std::size_t>(n_), Interval(0.0));
    for (int i = 0; i < n_; ++i) lin[i] = iv(c_.value.h[i]);
    con = iv(c_.value.h0);
    for (std::size_t k = 0; k < w.size(); ++k) {
      const Interval wk(w[k]);
      for (int i = 0; i < n_; ++i) lin[i] += wk * iv(c_.input_coefficients[k].a[i]);
      con += wk * iv(c_.input_coefficients[k].a0);
    }
    if (shift) {
      for (int i = 0; i < n_; ++i) lin[i] += shift->lin[i];
      con += shift->con;
    }
  }
  Interval H(int i, int j) const { return iv(c_.value.H[static_cast<std::size_t>(i * n_ + j)]); }

  // The second bound, for quadratic parts whose cross terms matter
  // (−(x − y)², zero along a diagonal): yᵀHy ≤ max(0, λ_max) |y|² plus the
  // coefficients' radii, the linear part by |g_i| r_i.
  double eigen_bound(const Interval& at_mid, const std::vector<Interval>& g, const std::vector<double>& r) const {
    unsigned mask = 0;
    Interval total = at_mid, r2(0.0);
    for (int i = 0; i < n_; ++i) {
      if (r[i] == 0.0) continue;
      mask |= 1u << i;
      total += Interval(std::max(std::abs(g[i].lower()), std::abs(g[i].upper()))) * Interval(r[i]);
      r2 += Interval(r[i]) * Interval(r[i]);
      for (int j = 0; j < n_; ++j) {
        if (r[j] != 0.0 && H_rad_(i, j) != 0.0) total += Interval(H_rad_(i, j)) * Interval(r[i]) * Interval(r[j]);
      }
    }
    const double lambda = largest_eigenvalue(mask);
    if (lambda > 0.0) total += Interval(lambda) * r2;
    return total.upper();
  }

  // Q at the point x for one corner w, and its gradient there.
  Interval at(const std::vector<double>& x, const std::vector<double>& w, const Shift* shift,
              std::vector<Interval>* gradient) const {
    std::vector<Interval> lin;
    Interval q;
    affine_part(w, shift, lin, q);
    if (gradient) gradient->assign(static_cast<std::size_t>(n_), Interval(0.0));
    for (int i = 0; i < n_; ++i) {
      if (x[i] == 0.0 && !gradient) continue;
      Interval Hx(0.0);
      for (int j = 0; j < n_; ++j) {
        if (x[j] != 0.0) Hx += H(i, j) * Interval(x[j]);
      }
      q += Interval(x[i]) * (Hx + lin[i]);
      if (gradient) (*gradient)[i] = 2.0 * Hx + lin[i];
    }
    return q;
  }

  // The centred-form bound on the cell (midpoint `mid`, radii r) for one
  // corner w; `score` gets the largest, per coordinate, of how much its
  // width adds to it.
  double centred_bound(const std::vector<double>& mid, const std::vector<double>& r, const std::vector<double>& w,
                       const Shift* shift, std::vector<Interval>& g, std::vector<double>& score) const {
    const Interval at_mid = at(mid, w, shift, &g);
    Interval total = at_mid;
    for (int i = 0; i < n_; ++i) {
      if (r[i] == 0.0) continue;
      const double Hii = H(i, i).upper();
      const double up = one_sided_max(g[i].upper(), Hii, r[i]);
      const double down = one_sided_max((-g[i]).upper(), Hii, r[i]);
      total += Interval(std::max(up, down));
      double cross = 0.0;
      for (int j = 0; j < n_; ++j) {
        if (j == i || r[j] == 0.0) continue;
        const double hij = std::max(std::abs(H(i, j).lower()), std::abs(H(i, j).upper()));
        cross = (Interval(cross) + Interval(hij) * Interval(r[i]) * Interval(r[j])).upper();
      }
      total += Interval(cross);
      score[i] = std::max(score[i], std::max(std::abs(g[i].lower()), std::abs(g[i].upper())) * r[i] + cross +
                                        std::max(0.0, Hii) * r[i] * r[i]);
    }
    return std::min(total.upper(), eigen_bound(at_mid, g, r));
  }

  // Upper bound of Q on the cell ∩ region. Where a constraint ℓ(x) ≤ 0 of
  // the region cuts the cell, Q ≤ Q − λ ℓ on the region for any λ ≥ 0 (any
  // λ for ℓ = 0): λ is chosen to cancel the component of ∇Q(mid) along ℓ's
  // normal, so a cell that straddles a slanted face on which Q = 0 (Q =
  // (kσ + F)² − (φ + F)² on φ ≤ kσ, a jump of (44)) is bounded by its
  // curvature (O(r²)) instead of its slope (O(r)). Both bounds are valid;
  // the smaller is kept.
  double upper(const Cell& cell, std::vector<double>& score, double tolerance) const {
    std::vector<double> mid(static_cast<std::size_t>(n_)), r(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      mid[i] = cell.lo[i] == cell.hi[i] ? cell.lo[i] : 0.5 * (cell.lo[i] + cell.hi[i]);
      r[i] = std::max((Interval(cell.hi[i]) - Interval(mid[i])).upper(),
                      (Interval(mid[i]) - Interval(cell.lo[i])).upper());
      if (cell.lo[i] == cell.hi[i]) r[i] = 0.0;
    }
    score.assign(static_cast<std::size_t>(n_), 0.0);
    const auto ranges = enclosures(cell.lo, cell.hi);
    const auto ws = corners(ranges);
    double best = -std::numeric_limits<double>::infinity();
    std::vector<Interval> g, g_shifted;
    std::vector<double> unused(static_cast<std::size_t>(n_), 0.0);
    for (const auto& w : ws) {
      double b = centred_bound(mid, r, w, nullptr, g, score);
      if (b > tolerance) {
        Shift shift{std::vector<Interval>(static_cast<std::size_t>(n_), Interval(0.0)), Interval(0.0)};
        std::vector<double> gm(static_cast<std::size_t>(n_));
        for (int i = 0; i < n_; ++i) gm[i] = r[i] == 0.0 ? 0.0 : median(g[i]);
        bool any = false;
        for (std::size_t k = 0; k < c_.region.size(); ++k) {
          if (!cell.active[k]) continue;
          const IntervalConstraint& con = c_.region[k];
          double ga = 0.0, aa = 0.0;
          for (int i = 0; i < n_; ++i) {
            if (r[i] == 0.0) continue;
            const double ai = 0.5 * (con.a[i].lo + con.a[i].hi);
            ga += gm[i] * ai;
            aa += ai * ai;
          }
          if (aa == 0.0) continue;
          double lambda = ga / aa;
          if (con.kind != Kind::equal) lambda = std::max(0.0, lambda);
          if (lambda == 0.0 || !std::isfinite(lambda)) continue;
          any = true;
          const Interval L(lambda);  // Q − λ (a·x − β)
          for (int i = 0; i < n_; ++i) {
            shift.lin[i] -= L * iv(con.a[i]);
            gm[i] -= lambda * 0.5 * (con.a[i].lo + con.a[i].hi);
          }
          shift.con += L * iv(con.beta);
        }
        if (any) b = std::min(b, centred_bound(mid, r, w, &shift, g_shifted, unused));
      }
      best = std::max(best, b);
    }
    // An input's width counts for the coordinates it reads.
    if (ws.size() > 1) {
      for (std::size_t k = 0; k < c_.inputs.size(); ++k) {
        const auto [wl, wh] = ranges[k];
        Interval coef = iv(c_.input_coefficients[k].a0);
        for (int i = 0; i < n_; ++i) coef += iv(c_.input_coefficients[k].a[i]) * Interval(mid[i]);
        const double spread = std::max(std::abs(coef.lower()), std::abs(coef.upper())) * (wh - wl);
        for (int i : c_.inputs[k]->components) {
          if (i >= 0 && i < n_ && r[i] > 0.0) score[i] += spread;
        }
      }
    }
    return best;
  }

  // Rigorous bounds of Q at a point.
  Bounds point(const std::vector<double>& x) const {
    Bounds b{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (const auto& w : corners(enclosures(x, x))) {
      const Interval q = at(x, w, nullptr, nullptr);
      b.lo = std::min(b.lo, q.lower());
      b.hi = std::max(b.hi, q.upper());
    }
    return b;
  }

 private:
  const ConditionOnRegion& c_;
  int n_;
  Eigen::MatrixXd H_mid_, H_rad_;
  mutable std::unordered_map<unsigned, double> eigen_cache_;
};

Interval constraint_value(const IntervalConstraint& k, const std::vector<double>& lo, const std::vector<double>& hi) {
  Interval s = -iv(k.beta);
  for (std::size_t i = 0; i < k.a.size(); ++i) {
    if (k.a[i].lo == 0.0 && k.a[i].hi == 0.0) continue;
    s += iv(k.a[i]) * Interval(lo[i], hi[i]);
  }
  return s;
}

enum class Status { empty, holds, unknown };

Status status(const IntervalConstraint& k, const std::vector<double>& lo, const std::vector<double>& hi) {
  const Interval s = constraint_value(k, lo, hi);
  switch (k.kind) {
    case Kind::at_most:
      if (s.lower() > 0.0) return Status::empty;
      return s.upper() <= 0.0 ? Status::holds : Status::unknown;
    case Kind::below:
      if (s.lower() >= 0.0) return Status::empty;
      return s.upper() < 0.0 ? Status::holds : Status::unknown;
    case Kind::equal:
      if (s.lower() > 0.0 || s.upper() < 0.0) return Status::empty;
      return s.lower() == 0.0 && s.upper() == 0.0 ? Status::holds : Status::unknown;
  }
  return Status::unknown;
}

double free_volume(const std::vector<double>& lo, const std::vector<double>& hi) {
  double v = 1.0;
  for (std::size_t i = 0; i < lo.size(); ++i) {
    if (hi[i] > lo[i]) v *= hi[i] - lo[i];
  }
  return v;
}

void validate(const ConditionOnRegion& c) {
  const auto n = static_cast<std::size_t>(c.value.dim);
  if (c.lo.size() != n || c.hi.size() != n || c.value.H.size() != n * n || c.value.h.size() != n) {
    throw InvalidArgument("region proof: the box and the quadratic disagree in dimension");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(c.lo[i]) || !std::isfinite(c.hi[i]) || c.lo[i] > c.hi[i]) {
      throw InvalidArgument("region proof: the box needs finite lo <= hi in every component");
    }
  }
  if (c.input_coefficients.size() != c.inputs.size()) {
    throw InvalidArgument("region proof: one coefficient row per input");
  }
  if (c.inputs.size() > 8) throw InvalidArgument("region proof: at most 8 bounded inputs");
  if (n > 30) throw InvalidArgument("region proof: at most 30 components");
  for (const auto& k : c.region) {
    if (k.a.size() != n) throw InvalidArgument("region proof: a constraint of another dimension");
  }
}

}  // namespace

// Constraints on one component with exact coefficients narrow the box:
// x_i ≤ β/a_i, x_i ≥ β/a_i, x_i = β/a_i (rounded outward). False: empty.
bool tighten_box(std::vector<double>& lo, std::vector<double>& hi, const std::vector<IntervalConstraint>& region) {
  for (const auto& k : region) {
    int idx = -1, nonzero = 0;
    for (std::size_t i = 0; i < k.a.size(); ++i) {
      if (k.a[i].lo != 0.0 || k.a[i].hi != 0.0) {
        idx = static_cast<int>(i);
        ++nonzero;
      }
    }
    if (nonzero != 1 || k.a[idx].lo != k.a[idx].hi) continue;
    const Interval bound = iv(k.beta) / Interval(k.a[idx].lo);
    const bool upper_side = k.a[idx].lo > 0.0;  // a x ≤ β ⇔ x ≤ β/a for a > 0
    if (k.kind == Kind::equal || upper_side) hi[idx] = std::min(hi[idx], bound.upper());
    if (k.kind == Kind::equal || !upper_side) lo[idx] = std::max(lo[idx], bound.lower());
    if (lo[idx] > hi[idx]) return false;
  }
  return true;
}

IntervalConstraint exact_constraint(const LinearConstraint& c) {
  IntervalConstraint k;
  for (double v : c.a) k.a.push_back({v, v});
  k.beta = {c.beta, c.beta};
  k.kind = c.kind;
  return k;
}

Bounds value_at(const ConditionOnRegion& condition, std::span<const double> x) {
  validate(condition);
  return Bounder(condition).point(std::vector<double>(x.begin(), x.end()));
}

RegionProofResult prove_at_most(const ConditionOnRegion& condition, const RegionProofOptions& options) {
  validate(condition);
  if (!std::isfinite(options.tolerance) || options.tolerance < 0.0) {
    throw InvalidArgument("region proof: the tolerance must be finite and >= 0");
  }
  if (options.max_boxes <= 0) throw InvalidArgument("region proof: max_boxes must be > 0");
  RegionProofResult out;
  const int n = condition.value.dim;
  Cell root{condition.lo, condition.hi, std::vector<char>(condition.region.size(), 1)};
  if (!tighten_box(root.lo, root.hi, condition.region)) {
    out.verdict = RegionProofResult::Verdict::proved;
    out.empty = true;
    return out;
  }
  out.volume = free_volume(root.lo, root.hi);
  const std::vector<double> width = [&] {
    std::vector<double> w(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) w[i] = root.hi[i] - root.lo[i];
    return w;
  }();
  const Bounder bounder(condition);
  std::vector<Cell> stack{std::move(root)};
  bool any_nonempty = false;
  std::vector<double> score;
  while (!stack.empty()) {
    if (out.boxes >= options.max_boxes) break;
    Cell cell = std::move(stack.back());
    stack.pop_back();
    ++out.boxes;
    bool empty = false;
    for (std::size_t k = 0; k < condition.region.size() && !empty; ++k) {
      if (!cell.active[k]) continue;
      const Status s = status(condition.region[k], cell.lo, cell.hi);
      if (s == Status::empty) empty = true;
      if (s == Status::holds) cell.active[k] = 0;
    }
    if (empty) continue;
    any_nonempty = true;
    const double bound = bounder.upper(cell, score, options.tolerance);
    if (bound <= options.tolerance) continue;
    // The midpoint as a counterexample, when it is certainly in the region.
    std::vector<double> mid(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) mid[i] = cell.lo[i] == cell.hi[i] ? cell.lo[i] : 0.5 * (cell.lo[i] + cell.hi[i]);
    bool inside = true;
    for (std::size_t k = 0; k < condition.region.size() && inside; ++k) {
      if (cell.active[k]) inside = status(condition.region[k], mid, mid) == Status::holds;
    }
    if (inside) {
      const Bounds q = bounder.point(mid);
      if (q.lo > options.tolerance && (!condition.confirm || condition.confirm(mid))) {
        out.verdict = RegionProofResult::Verdict::fails;
        out.counterexample = mid;
        out.value = q;
        return out;
      }
    }
    int split = -1;
    double best = -1.0;
    for (int i = 0; i < n; ++i) {
      const double w = cell.hi[i] - cell.lo[i];
      if (w <= options.min_relative_width * width[i]) continue;
      // A coordinate Q does not depend on (score 0, the timer of most
      // conditions) is never split: it cannot tighten the bound.
      const double s = score[i];
      if (!(s > 0.0)) continue;
      if (s > best) {
        best = s;
        split = i;
      }
    }
    if (split < 0) {  // too small to split: left undecided
      ++out.undecided_boxes;
      out.undecided_volume += free_volume(cell.lo, cell.hi);
      if (out.undecided_examples.size() < 4) out.undecided_examples.emplace_back(cell.lo, cell.hi);
      continue;
    }
    const double m = 0.5 * (cell.lo[split] + cell.hi[split]);
    Cell upper_half = cell;
    upper_half.lo[split] = m;
    cell.hi[split] = m;
    stack.push_back(std::move(upper_half));
    stack.push_back(std::move(cell));
  }
  for (const Cell& c : stack) {  // the budget ran out
    ++out.undecided_boxes;
    out.undecided_volume += free_volume(c.lo, c.hi);
    if (out.undecided_examples.size() < 4) out.undecided_examples.emplace_back(c.lo, c.hi);
  }
  if (out.undecided_boxes > 0) {
    out.verdict = RegionProofResult::Verdict::undecided;
  } else {
    out.verdict = RegionProofResult::Verdict::proved;
    out.empty = !any_nonempty;
  }
  return out;
}

}  // namespace hybrid::verification
