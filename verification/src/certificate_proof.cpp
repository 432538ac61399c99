#include "hybrid/verification/certificate_proof.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "hybrid/errors.hpp"
#include "outward_interval.hpp"

namespace hybrid::verification {

namespace {

using detail::Interval;
using Verdict = RegionProofResult::Verdict;

Bounds bounds(const Interval& v) { return {v.lower(), v.upper()}; }

// The membership slack of the sampled declaration checks: samples on a
// thin part are exact (the projection sets the component), the others are
// off any boundary by far more.
constexpr double kSlack = 1e-9;

std::string point_text(std::span<const double> x) {
  std::ostringstream s;
  s.precision(17);
  s << "(";
  for (std::size_t i = 0; i < x.size(); ++i) s << (i ? ", " : "") << x[i];
  s << ")";
  return s.str();
}

void require_finite(const Eigen::MatrixXd& m, const std::string& what) {
  if (!m.allFinite()) throw InvalidArgument(what + " has an entry that is not finite");
}

void validate_region(const Region& r, int n, const std::string& what) {
  if (r.dim != n)
    throw InvalidArgument(what + ": its region is over " + std::to_string(r.dim) + " components, not " +
                          std::to_string(n));
  for (const auto& c : r.constraints) {
    if (static_cast<int>(c.a.size()) != n) throw InvalidArgument(what + ": a constraint of the wrong length");
    if (!std::isfinite(c.beta) || !std::all_of(c.a.begin(), c.a.end(), [](double v) { return std::isfinite(v); })) {
      throw InvalidArgument(what + ": a constraint with an entry that is not finite");
    }
  }
}

std::vector<IntervalConstraint> exact_constraints(const Region& r) {
  std::vector<IntervalConstraint> out;
  for (const auto& c : r.constraints) out.push_back(exact_constraint(c));
  return out;
}

// a·(Rx + s) (kind) β as (Rᵀa)·x (kind) β − a·s, with interval coefficients.
IntervalConstraint pulled_back(const LinearConstraint& c, const Eigen::MatrixXd& R, const Eigen::VectorXd& s) {
  const auto n = static_cast<int>(R.cols());
  IntervalConstraint k;
  k.kind = c.kind;
  for (int i = 0; i < n; ++i) {
    Interval v(0.0);
    for (int m = 0; m < n; ++m) {
      if (c.a[m] != 0.0 && R(m, i) != 0.0) v += Interval(c.a[m]) * Interval(R(m, i));
    }
    k.a.push_back(bounds(v));
  }
  Interval beta(c.beta);
  for (int m = 0; m < n; ++m) {
    if (c.a[m] != 0.0 && s(m) != 0.0) beta -= Interval(c.a[m]) * Interval(s(m));
  }
  k.beta = bounds(beta);
  return k;
}

struct FormBuilder {
  explicit FormBuilder(int n) : n(n), H(static_cast<std::size_t>(n * n), Interval(0.0)), h(n, Interval(0.0)) {}
  int n;
  std::vector<Interval> H, h;
  Interval h0{0.0};

  void add_form(const QuadraticForm& f, double scale) {
    const Interval c(scale);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (f.H(i, j) != 0.0) H[i * n + j] += c * Interval(f.H(i, j));
      }
      if (f.h(i) != 0.0) h[i] += c * Interval(f.h(i));
    }
    if (f.h0 != 0.0) h0 += c * Interval(f.h0);
  }
  IntervalQuadratic result() const {
    IntervalQuadratic q{n, {}, {}, bounds(h0)};
    // Symmetric: (H + Hᵀ)/2, which is the same quadratic form.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) q.H.push_back(bounds((H[i * n + j] + H[j * n + i]) / 2.0));
      q.h.push_back(bounds(h[i]));
    }
    return q;
  }
};

// (2Hx + h)ᵀ(Ax + b + Bw) + W(x) + c V(x).
void flow_form(const AffineFlowPiece& F, const QuadraticPiece& P, const ProofRate& rate, ConditionOnRegion& out) {
  const int n = static_cast<int>(F.A.rows());
  const Eigen::MatrixXd& H = P.form.H;
  const Eigen::VectorXd& h = P.form.h;
  FormBuilder q(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Interval s(0.0);  // (H A + Aᵀ H)_ij, the symmetric form of 2 xᵀ H A x
      for (int k = 0; k < n; ++k) {
        if (H(i, k) != 0.0 && F.A(k, j) != 0.0) s += Interval(H(i, k)) * Interval(F.A(k, j));
        if (F.A(k, i) != 0.0 && H(k, j) != 0.0) s += Interval(F.A(k, i)) * Interval(H(k, j));
      }
      q.H[i * n + j] += s;
    }
    Interval lin(0.0);  // 2 (H b)_i + (Aᵀ h)_i
    for (int k = 0; k < n; ++k) {
      if (H(i, k) != 0.0 && F.b(k) != 0.0) lin += 2.0 * Interval(H(i, k)) * Interval(F.b(k));
      if (F.A(k, i) != 0.0 && h(k) != 0.0) lin += Interval(F.A(k, i)) * Interval(h(k));
    }
    q.h[i] += lin;
    if (h(i) != 0.0 && F.b(i) != 0.0) q.h0 += Interval(h(i)) * Interval(F.b(i));
  }
  if (rate.form) q.add_form(*rate.form, 1.0);
  if (rate.times_V != 0.0) q.add_form(P.form, rate.times_V);
  out.value = q.result();
  out.input_coefficients.clear();
  for (Eigen::Index k = 0; k < F.B.cols(); ++k) {  // w_k (2Hx + h)ᵀ B_k
    IntervalAffine a;
    for (int i = 0; i < n; ++i) {
      Interval v(0.0);
      for (int m = 0; m < n; ++m) {
        if (H(i, m) != 0.0 && F.B(m, k) != 0.0) v += 2.0 * Interval(H(i, m)) * Interval(F.B(m, k));
      }
      a.a.push_back(bounds(v));
    }
    Interval c(0.0);
    for (int m = 0; m < n; ++m) {
      if (h(m) != 0.0 && F.B(m, k) != 0.0) c += Interval(h(m)) * Interval(F.B(m, k));
    }
    a.a0 = bounds(c);
    out.input_coefficients.push_back(std::move(a));
  }
}

// V_l(Rx + s) − V_j(x).
IntervalQuadratic jump_form(const AffineJumpPiece& J, const QuadraticPiece& before, const QuadraticPiece& after) {
  const int n = static_cast<int>(J.R.rows());
  const Eigen::MatrixXd& Hl = after.form.H;
  FormBuilder q(n);
  // RᵀH_l R, 2 RᵀH_l s + Rᵀh_l, sᵀH_l s + h_lᵀs + h0_l.
  std::vector<Interval> HlR(static_cast<std::size_t>(n * n), Interval(0.0)), Hls(n, Interval(0.0));
  for (int a = 0; a < n; ++a) {
    for (int j = 0; j < n; ++j) {
      for (int b = 0; b < n; ++b) {
        if (Hl(a, b) != 0.0 && J.R(b, j) != 0.0) HlR[a * n + j] += Interval(Hl(a, b)) * Interval(J.R(b, j));
      }
    }
    for (int b = 0; b < n; ++b) {
      if (Hl(a, b) != 0.0 && J.s(b) != 0.0) Hls[a] += Interval(Hl(a, b)) * Interval(J.s(b));
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int a = 0; a < n; ++a) {
        if (J.R(a, i) != 0.0) q.H[i * n + j] += Interval(J.R(a, i)) * HlR[a * n + j];
      }
    }
    for (int a = 0; a < n; ++a) {
      if (J.R(a, i) == 0.0) continue;
      q.h[i] += 2.0 * Interval(J.R(a, i)) * Hls[a];
      if (after.form.h(a) != 0.0) q.h[i] += Interval(J.R(a, i)) * Interval(after.form.h(a));
    }
  }
  for (int a = 0; a < n; ++a) {
    if (J.s(a) == 0.0) continue;
    q.h0 += Interval(J.s(a)) * Hls[a];
    if (after.form.h(a) != 0.0) q.h0 += Interval(after.form.h(a)) * Interval(J.s(a));
  }
  q.h0 += Interval(after.form.h0);
  q.add_form(before.form, -1.0);
  return q.result();
}

// Folds one region's proof into the condition's.
bool record(ConditionProof& out, RegionProof proof) {
  ++out.regions;
  if (proof.result.empty) {
    ++out.empty_regions;
    return true;
  }
  out.boxes += proof.result.boxes;
  out.undecided_boxes += proof.result.undecided_boxes;
  out.undecided_volume += proof.result.undecided_volume;
  const bool failed = proof.result.verdict == Verdict::fails;
  out.proofs.push_back(std::move(proof));
  return !failed;
}

void conclude(ConditionProof& out) {
  if (!out.proofs.empty() && out.proofs.back().result.verdict == Verdict::fails) {
    out.verdict = Verdict::fails;
  } else if (out.undecided_boxes > 0 || out.proofs.empty()) {
    out.verdict = Verdict::undecided;  // nothing proved on an empty set
  } else {
    out.verdict = Verdict::proved;
  }
}

ConditionOnRegion base_condition(const Box& box, const Confirmation& confirm, ConditionProof& out) {
  ConditionOnRegion c;
  c.lo = box.lo;
  c.hi = box.hi;
  if (confirm) {
    c.confirm = [confirm, &out](std::span<const double> x) { return confirm(x, out.checked_value); };
  }
  return c;
}

void check_box(const Box& box, int n) {
  if (static_cast<int>(box.lo.size()) != n || static_cast<int>(box.hi.size()) != n) {
    throw InvalidArgument("proof: the box has " + std::to_string(box.lo.size()) + " components, the model " +
                          std::to_string(n));
  }
}

double declared_V(const PiecewiseQuadratic& V, std::span<const double> x, const QuadraticPiece*& piece) {
  piece = nullptr;
  for (const auto& p : V.pieces) {
    if (p.region.contains(x, kSlack)) {
      piece = &p;
      return p.form(x);
    }
  }
  return 0.0;
}

// One sample's declared condition against the model's: the mismatch
// relative to the terms' size, recorded; false (and `problem`) beyond 1e-7.
bool compared(DeclarationCheck& out, const char* condition, std::span<const double> x, double declared, double model,
              double scale) {
  const double mismatch = std::abs(declared - model) / scale;
  ++out.samples;
  out.worst_mismatch = std::max(out.worst_mismatch, mismatch);
  if (mismatch <= 1e-7) return true;
  out.problem = "at " + point_text(x) + " the declared " + condition + " condition is " + std::to_string(declared) +
                ", the model's " + std::to_string(model);
  return false;
}

}  // namespace

Certificate certificate_of_pieces(const PiecewiseQuadratic& V, std::string name) {
  Certificate c;
  c.name = std::move(name);
  c.V = [V](std::span<const double> x) {
    const QuadraticPiece* p = nullptr;
    const double v = declared_V(V, x, p);
    return p ? v : std::numeric_limits<double>::quiet_NaN();
  };
  c.generalized_gradient = [V](std::span<const double> x, std::vector<double>& out) {
    const Eigen::Map<const Eigen::VectorXd> v(x.data(), static_cast<Eigen::Index>(x.size()));
    bool any = false;
    for (const auto& p : V.pieces) {
      if (!p.region.contains(x, kSlack)) continue;
      const Eigen::VectorXd g = 2.0 * p.form.H * v + p.form.h;
      out.insert(out.end(), g.data(), g.data() + g.size());
      any = true;
    }
    if (!any) out.insert(out.end(), x.size(), std::numeric_limits<double>::quiet_NaN());
  };
  return c;
}

void validate_declaration(const PiecewiseAffine& model, const PiecewiseQuadratic& V) {
  const int n = model.dim;
  if (n <= 0) throw InvalidArgument("piecewise-affine data of dimension " + std::to_string(n));
  if (V.dim != n) {
    throw InvalidArgument("the certificate's pieces are over " + std::to_string(V.dim) + " components, the model's " +
                          std::to_string(n));
  }
  const auto m = static_cast<Eigen::Index>(model.inputs.size());
  for (const auto& in : model.inputs) {
    if (!in.value || !in.enclosure) throw InvalidArgument("input " + in.name + " needs a value and an enclosure");
  }
  for (const auto& F : model.flows) {
    const std::string what = "flow piece '" + F.name + "'";
    if (F.A.rows() != n || F.A.cols() != n || F.b.size() != n) throw InvalidArgument(what + ": A, b of the wrong size");
    if (F.B.size() != 0 && (F.B.rows() != n || F.B.cols() != m)) {
      throw InvalidArgument(what + ": B needs one column per input (" + std::to_string(m) + ")");
    }
    require_finite(F.A, what + ": A");
    require_finite(F.b, what + ": b");
    require_finite(F.B, what + ": B");
    validate_region(F.region, n, what);
  }
  for (const auto& J : model.jumps) {
    const std::string what = "jump piece '" + J.name + "'";
    if (J.R.rows() != n || J.R.cols() != n || J.s.size() != n) throw InvalidArgument(what + ": R, s of the wrong size");
    require_finite(J.R, what + ": R");
    require_finite(J.s, what + ": s");
    validate_region(J.region, n, what);
  }
  for (const auto& P : V.pieces) {
    const std::string what = "piece '" + P.name + "' of V";
    if (P.form.H.rows() != n || P.form.H.cols() != n || P.form.h.size() != n) {
      throw InvalidArgument(what + ": H, h of the wrong size");
    }
    require_finite(P.form.H, what + ": H");
    require_finite(P.form.h, what + ": h");
    if (!std::isfinite(P.form.h0)) throw InvalidArgument(what + ": h0 is not finite");
    validate_region(P.region, n, what);
  }
}

ConditionProof prove_flow_condition(const PiecewiseAffine& model, const PiecewiseQuadratic& V, const ProofRate& rate,
                                    const Box& box, const Confirmation& confirm, const RegionProofOptions& options) {
  validate_declaration(model, V);
  check_box(box, model.dim);
  ConditionProof out;
  std::vector<const BoundedInput*> inputs;
  for (const auto& in : model.inputs) inputs.push_back(&in);
  for (const auto& F : model.flows) {
    for (const auto& P : V.pieces) {
      ConditionOnRegion c = base_condition(box, confirm, out);
      c.region = exact_constraints(F.region);
      for (auto& k : exact_constraints(P.region)) c.region.push_back(std::move(k));
      flow_form(F, P, rate, c);
      if (F.B.size() != 0)
        c.inputs = inputs;
      else
        c.input_coefficients.clear();
      if (!record(out, {F.name, P.name, "", prove_at_most(c, options)})) {
        conclude(out);
        return out;
      }
    }
  }
  conclude(out);
  return out;
}

ConditionProof prove_jump_condition(const PiecewiseAffine& model, const PiecewiseQuadratic& V, const Box& box,
                                    const Confirmation& confirm, const RegionProofOptions& options) {
  validate_declaration(model, V);
  check_box(box, model.dim);
  ConditionProof out;
  for (const auto& J : model.jumps) {
    for (const auto& before : V.pieces) {
      for (const auto& after : V.pieces) {
        ConditionOnRegion c = base_condition(box, confirm, out);
        c.region = exact_constraints(J.region);
        for (auto& k : exact_constraints(before.region)) c.region.push_back(std::move(k));
        for (const auto& k : after.region.constraints) c.region.push_back(pulled_back(k, J.R, J.s));
        c.value = jump_form(J, before, after);
        if (!record(out, {J.name, before.name, after.name, prove_at_most(c, options)})) {
          conclude(out);
          return out;
        }
      }
    }
  }
  conclude(out);
  return out;
}

DeclarationCheck check_flow_declaration(const PiecewiseAffine& model, const PiecewiseQuadratic& V,
                                        const ProofRate& rate, const StateFunction& value, const StateSamples& samples,
                                        const ViolationFunction& violation) {
  validate_declaration(model, V);
  DeclarationCheck out;
  const int n = model.dim;
  Eigen::VectorXd x(n), grad(n), f(n);
  Eigen::VectorXd w(static_cast<Eigen::Index>(model.inputs.size()));
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::span<const double> xs = samples[k];
    for (int i = 0; i < n; ++i) x(i) = xs[i];
    const QuadraticPiece* any = nullptr;
    declared_V(V, xs, any);
    if (!any) {
      out.problem = "the state " + point_text(xs) + " of C is in no piece of V";
      return out;
    }
    const double v_model = value(xs);
    double worst = -std::numeric_limits<double>::infinity(), scale = 1.0;
    bool covered = false;
    for (const auto& F : model.flows) {
      if (!F.region.contains(xs, kSlack)) continue;
      covered = true;
      for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = model.inputs[static_cast<std::size_t>(i)].value(xs);
      f = F.A * x + F.b;
      if (F.B.size() != 0) f += F.B * w;
      for (const auto& P : V.pieces) {
        if (!P.region.contains(xs, kSlack)) continue;
        if (std::abs(P.form(xs) - v_model) > 1e-7 * (1.0 + std::abs(v_model))) {
          out.problem = "piece '" + P.name + "' of V gives " + std::to_string(P.form(xs)) + " at " + point_text(xs) +
                        ", V gives " + std::to_string(v_model);
          return out;
        }
        grad = 2.0 * P.form.H * x + P.form.h;
        double W = rate.form ? (*rate.form)(xs) : 0.0;
        W += rate.times_V * P.form(xs);
        worst = std::max(worst, grad.dot(f) + W);
        scale = std::max(scale, 1.0 + grad.cwiseAbs().dot(f.cwiseAbs()) + std::abs(W));
      }
    }
    if (!covered) {
      out.problem = "the state " + point_text(xs) + " of C is in no declared flow piece";
      return out;
    }
    if (!compared(out, "flow", xs, worst, violation(xs), scale)) return out;
  }
  return out;
}

DeclarationCheck check_jump_declaration(const PiecewiseAffine& model, const PiecewiseQuadratic& V,
                                        const StateFunction& value, const StateSamples& samples,
                                        const ViolationFunction& violation) {
  validate_declaration(model, V);
  DeclarationCheck out;
  const int n = model.dim;
  Eigen::VectorXd x(n), y(n);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::span<const double> xs = samples[k];
    for (int i = 0; i < n; ++i) x(i) = xs[i];
    const double v_model = value(xs);
    double worst = -std::numeric_limits<double>::infinity(), scale = 1.0 + std::abs(v_model);
    bool covered = false;
    for (const auto& J : model.jumps) {
      if (!J.region.contains(xs, kSlack)) continue;
      covered = true;
      y = J.R * x + J.s;
      const std::span<const double> ys(y.data(), static_cast<std::size_t>(n));
      for (const auto& before : V.pieces) {
        if (!before.region.contains(xs, kSlack)) continue;
        for (const auto& after : V.pieces) {
          if (!after.region.contains(ys, kSlack)) continue;
          worst = std::max(worst, after.form(ys) - before.form(xs));
          scale = std::max(scale, 1.0 + std::abs(after.form(ys)) + std::abs(before.form(xs)));
        }
      }
    }
    if (!covered) {
      out.problem = "the state " + point_text(xs) + " of D is in no declared jump piece";
      return out;
    }
    if (worst == -std::numeric_limits<double>::infinity()) {
      out.problem = "at " + point_text(xs) + " of D a state or its declared successor is in no piece of V";
      return out;
    }
    if (!compared(out, "jump", xs, worst, violation(xs), scale)) return out;
  }
  return out;
}

}  // namespace hybrid::verification
