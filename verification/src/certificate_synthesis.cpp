#include "hybrid/verification/certificate_synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "hybrid/errors.hpp"
#include "hybrid/verification/region_prover.hpp"

namespace hybrid::verification {

namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// A symmetric matrix affine in the SDP's variables: constant + Σ_v y_v M_v.
struct AffineMatrix {
  Matrix constant;
  std::map<int, Matrix> terms;

  explicit AffineMatrix(Eigen::Index rows, Eigen::Index cols) : constant(Matrix::Zero(rows, cols)) {}
  void add(int variable, const Matrix& m) {
    auto it = terms.find(variable);
    if (it == terms.end())
      terms.emplace(variable, m);
    else
      it->second += m;
  }
  void add(const AffineMatrix& o, double scale = 1.0) {
    constant += scale * o.constant;
    for (const auto& [v, m] : o.terms) add(v, scale * m);
  }
  // L · X · R for every part.
  AffineMatrix sandwich(const Matrix& L, const Matrix& R) const {
    AffineMatrix out(L.rows(), R.cols());
    out.constant = L * constant * R;
    for (const auto& [v, m] : terms) out.terms.emplace(v, L * m * R);
    return out;
  }
  AffineMatrix transpose() const {
    AffineMatrix out(constant.cols(), constant.rows());
    out.constant = constant.transpose();
    for (const auto& [v, m] : terms) out.terms.emplace(v, m.transpose());
    return out;
  }
  bool row_is_zero(Eigen::Index i) const {
    if (constant.row(i).cwiseAbs().maxCoeff() != 0.0) return false;
    for (const auto& [v, m] : terms) {
      if (m.row(i).cwiseAbs().maxCoeff() != 0.0) return false;
    }
    return true;
  }
  AffineMatrix select(const std::vector<int>& keep) const {
    const auto k = static_cast<Eigen::Index>(keep.size());
    Matrix S = Matrix::Zero(constant.rows(), k);
    for (Eigen::Index j = 0; j < k; ++j) S(keep[j], j) = 1.0;
    return sandwich(S.transpose(), S);
  }
};

Matrix sym(const Vector& a, const Vector& b) { return 0.5 * (a * b.transpose() + b * a.transpose()); }

// A region's constraints as homogeneous forms ℓ(x̂) ≥ 0, x̂ = (x, 1):
// a·x ≤ β gives (−a, β); an equality both signs; strict ones closed.
std::vector<Vector> homogeneous_forms(const std::vector<LinearConstraint>& cs, int n) {
  std::vector<Vector> out;
  for (const auto& c : cs) {
    Vector l(n + 1);
    for (int i = 0; i < n; ++i) l(i) = -c.a[i];
    l(n) = c.beta;
    out.push_back(l);
    if (c.kind == LinearConstraint::Kind::equal) out.push_back(-l);
  }
  return out;
}

// a·(R x + s) ≤ β as (Rᵀa)·x ≤ β − a·s (floating point: the SDP is not the proof).
LinearConstraint pulled_back(const LinearConstraint& c, const Matrix& R, const Vector& s) {
  const Eigen::Map<const Vector> a(c.a.data(), static_cast<Eigen::Index>(c.a.size()));
  const Vector ra = R.transpose() * a;
  return {std::vector<double>(ra.data(), ra.data() + ra.size()), c.beta - a.dot(s), c.kind};
}

struct Builder {
  const PiecewiseAffine& model;
  const CertificateSearch& search;
  CertificateSdp out;
  int n = 0, nv = 0;            // state dimension, V's components
  Matrix J;                     // ẑ = J x̂
  std::vector<AffineMatrix> Z;  // per piece, (nv + 1)²
  std::set<std::string> seen_conditions;
  int relaxation = 0;  // the variable t, when relaxed

  Builder(const PiecewiseAffine& m, const CertificateSearch& s) : model(m), search(s) {
    n = m.dim;
    nv = static_cast<int>(s.components.size());
    J = Matrix::Zero(nv + 1, n + 1);
    for (int k = 0; k < nv; ++k) J(k, s.components[k]) = 1.0;
    J(nv, n) = 1.0;
  }

  // The condition Q(x̂) ≤ 0 on the region, by the S-procedure; false when
  // the region misses the box.
  bool condition(const AffineMatrix& Q, const std::vector<LinearConstraint>& region) {
    // Fixed components and emptiness on the box (the prover's tightening).
    std::vector<IntervalConstraint> exact;
    for (const auto& c : region) exact.push_back(exact_constraint(c));
    ConditionOnRegion probe;
    probe.lo = search.lo;
    probe.hi = search.hi;
    probe.region = exact;
    probe.value = {n, std::vector<Bounds>(static_cast<std::size_t>(n * n)), std::vector<Bounds>(n), {}};
    if (prove_at_most(probe, {.max_boxes = 1}).empty) return false;
    std::vector<double> lo = search.lo, hi = search.hi;
    if (!tighten_box(lo, hi, exact)) return false;
    // x̂ = T ŷ, ŷ = (free components, 1).
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (lo[i] != hi[i]) free.push_back(i);
    }
    const auto f = static_cast<Eigen::Index>(free.size());
    Matrix T = Matrix::Zero(n + 1, f + 1);
    for (Eigen::Index k = 0; k < f; ++k) T(free[k], k) = 1.0;
    for (int i = 0; i < n; ++i) {
      if (lo[i] == hi[i]) T(i, f) = lo[i];
    }
    T(n, f) = 1.0;
    AffineMatrix Qy = Q.sandwich(T.transpose(), T);
    std::vector<Vector> forms;
    for (const Vector& l : homogeneous_forms(region, n)) forms.push_back(T.transpose() * l);
    // Only the components Q depends on (dropping a constraint on the others
    // asks more, which is sound).
    std::vector<int> keep;
    for (Eigen::Index k = 0; k < f; ++k) {
      if (!Qy.row_is_zero(k)) keep.push_back(static_cast<int>(k));
    }
    keep.push_back(static_cast<int>(f));
    std::vector<Vector> kept_forms;
    for (const Vector& l : forms) {
      bool uses_dropped = false;
      for (Eigen::Index k = 0; k < f && !uses_dropped; ++k) {
        if (l(k) != 0.0 && std::find(keep.begin(), keep.end(), k) == keep.end()) uses_dropped = true;
      }
      if (uses_dropped) continue;
      Vector r(static_cast<Eigen::Index>(keep.size()));
      for (std::size_t j = 0; j < keep.size(); ++j) r(static_cast<Eigen::Index>(j)) = l(keep[j]);
      if (r.size() == 1 || r.head(r.size() - 1).cwiseAbs().maxCoeff() == 0.0) {
        if (r(r.size() - 1) < 0.0) return false;  // 0 ≥ a positive constant: empty
        continue;                                 // always true
      }
      r /= r.cwiseAbs().maxCoeff();  // the same constraint twice (Ξ̄ and the partition) counts once
      bool seen = false;
      for (const Vector& k : kept_forms) seen = seen || (k - r).cwiseAbs().maxCoeff() <= 1e-14;
      if (!seen) kept_forms.push_back(r);
    }
    const AffineMatrix Qk = Qy.select(keep);
    const auto size = static_cast<Eigen::Index>(keep.size());
    // The same condition twice (a flow piece split by the timer, which Q
    // does not read, gives two): formed once.
    std::ostringstream key;
    key.precision(17);
    key << Qk.constant.reshaped().transpose() << "|";
    for (const auto& [v, m] : Qk.terms) key << v << ":" << m.reshaped().transpose() << "|";
    for (const Vector& l : kept_forms) key << l.transpose() << ";";
    if (!seen_conditions.insert(key.str()).second) return true;
    Vector one = Vector::Zero(size);
    one(size - 1) = 1.0;
    kept_forms.push_back(one);
    // S = −Q − Σ μ_kl sym(ℓ_k ℓ_l) ⪰ 0, μ ≥ 0.
    AffineMatrix S(size, size);
    S.add(Qk, -1.0);
    const int pairs = static_cast<int>(kept_forms.size() * (kept_forms.size() + 1) / 2);
    const int lp = out.sdp.add_block(-pairs);
    int slot = 0;
    for (std::size_t a = 0; a < kept_forms.size(); ++a) {
      for (std::size_t b = a; b < kept_forms.size(); ++b, ++slot) {
        const int mu = out.sdp.add_variable();
        out.sdp.add(mu, lp, slot, slot, 1.0);
        S.add(mu, -sym(kept_forms[a], kept_forms[b]));
      }
    }
    if (relaxation > 0) S.add(relaxation, Matrix::Identity(size, size));  // S + t I ⪰ 0
    const int block = out.sdp.add_block(static_cast<int>(size));
    for (Eigen::Index r = 0; r < size; ++r) {
      for (Eigen::Index c = r; c < size; ++c) {
        out.sdp.add(0, block, static_cast<int>(r), static_cast<int>(c), -S.constant(r, c));
        for (const auto& [v, m] : S.terms) out.sdp.add(v, block, static_cast<int>(r), static_cast<int>(c), m(r, c));
      }
    }
    return true;
  }

  Matrix decay_matrix() const {
    Matrix W = Matrix::Zero(n + 1, n + 1);
    W.topLeftCorner(n, n) = search.decay.H;
    W.block(0, n, n, 1) = 0.5 * search.decay.h;
    W.block(n, 0, 1, n) = 0.5 * search.decay.h.transpose();
    W(n, n) = search.decay.h0;
    return W;
  }
};

void validate_search(const PiecewiseAffine& m, const CertificateSearch& s) {
  const int n = m.dim;
  if (s.components.empty()) throw InvalidArgument("certify: the search has no components for V");
  for (int c : s.components) {
    if (c < 0 || c >= n) throw InvalidArgument("certify: a component of V outside the state");
  }
  if (static_cast<int>(s.lo.size()) != n || static_cast<int>(s.hi.size()) != n) {
    throw InvalidArgument("certify: the search box needs one interval per component");
  }
  if (s.partition.empty()) throw InvalidArgument("certify: the search has an empty partition");
  if (s.decay.H.rows() != n || s.decay.H.cols() != n || s.decay.h.size() != n) {
    throw InvalidArgument("certify: the decay form does not fit the state");
  }
  for (const auto& [name, r] : s.partition) {
    if (r.dim != n) throw InvalidArgument("certify: partition region " + name + " of the wrong dimension");
  }
  for (const auto& [name, r] : s.attractor) {
    if (r.dim != n) throw InvalidArgument("certify: attractor region " + name + " of the wrong dimension");
  }
}

// A single-component constraint: its component and bound, and whether it is
// an upper bound (x_i ≤ c) or a lower one.
struct Bound {
  int component;
  double value;
  bool upper;
};
std::optional<Bound> single_bound(const LinearConstraint& c) {
  if (c.kind == LinearConstraint::Kind::equal) return std::nullopt;
  int idx = -1;
  for (std::size_t i = 0; i < c.a.size(); ++i) {
    if (c.a[i] == 0.0) continue;
    if (idx >= 0) return std::nullopt;
    idx = static_cast<int>(i);
  }
  if (idx < 0) return std::nullopt;
  return Bound{idx, c.beta / c.a[idx], c.a[idx] > 0.0};
}

std::string mode_key(const Region& r) {
  std::vector<std::string> eq;
  for (const auto& c : r.constraints) {
    if (c.kind != LinearConstraint::Kind::equal) continue;
    std::ostringstream s;
    s.precision(17);
    for (double v : c.a) s << v << ",";
    s << "=" << c.beta;
    eq.push_back(s.str());
  }
  std::sort(eq.begin(), eq.end());
  std::string key;
  for (const auto& e : eq) key += e + ";";
  return key;
}

}  // namespace

CertificateSdp certificate_sdp(const PiecewiseAffine& model, CertificateFamily family, double relaxation_price) {
  if (!model.search) throw InvalidArgument("certify: the model declares no certificate search (CertificateSearch)");
  const CertificateSearch& search = *model.search;
  validate_search(model, search);
  Builder b(model, search);
  const int n = b.n, nv = b.nv;
  CertificateSdp& out = b.out;
  out.dim = n;
  out.components = search.components;
  const auto in_components = [&](int i) {
    return std::find(search.components.begin(), search.components.end(), i) != search.components.end();
  };

  // Modes, their Z₀ and (piecewise-quadratic) breakpoints with hinges.
  std::map<std::string, std::vector<std::size_t>> modes;
  for (std::size_t p = 0; p < search.partition.size(); ++p) {
    for (const auto& c : search.partition[p].second.constraints) {
      if (c.kind != LinearConstraint::Kind::equal) continue;
      for (int i : search.components) {
        if (c.a[i] != 0.0) {
          throw InvalidArgument("certify: partition region " + search.partition[p].first +
                                " fixes a component of V by an equality");
        }
      }
    }
    modes[mode_key(search.partition[p].second)].push_back(p);
  }
  out.modes = static_cast<int>(modes.size());
  b.Z.assign(search.partition.size(), AffineMatrix(nv + 1, nv + 1));
  for (const auto& [key, members] : modes) {
    AffineMatrix Z0(nv + 1, nv + 1);
    for (int r = 0; r <= nv; ++r) {
      for (int c = r; c <= nv; ++c) {
        const int v = out.sdp.add_variable();
        Matrix e = Matrix::Zero(nv + 1, nv + 1);
        e(r, c) = e(c, r) = 1.0;
        Z0.add(v, e);
      }
    }
    for (std::size_t p : members) b.Z[p].add(Z0);
    if (family != CertificateFamily::piecewise_quadratic) continue;
    std::vector<std::pair<int, double>> breaks;
    for (std::size_t p : members) {
      for (const auto& c : search.partition[p].second.constraints) {
        const auto bd = single_bound(c);
        if (!bd || !in_components(bd->component)) continue;
        const std::pair<int, double> k{bd->component, bd->value};
        if (std::find(breaks.begin(), breaks.end(), k) == breaks.end()) breaks.push_back(k);
      }
    }
    out.breakpoints += static_cast<int>(breaks.size());
    for (const auto& [comp, value] : breaks) {
      const int zi = static_cast<int>(std::find(search.components.begin(), search.components.end(), comp) -
                                      search.components.begin());
      Vector ell = Vector::Zero(nv + 1);  // x_comp − value in ẑ
      ell(zi) = 1.0;
      ell(nv) = -value;
      std::vector<int> m_vars;
      for (int j = 0; j <= nv; ++j) m_vars.push_back(out.sdp.add_variable());
      for (std::size_t p : members) {
        bool plus = false, minus = false;
        for (const auto& c : search.partition[p].second.constraints) {
          const auto bd = single_bound(c);
          if (!bd || bd->component != comp) continue;
          if (!bd->upper && bd->value >= value) plus = true;
          if (bd->upper && bd->value <= value) minus = true;
        }
        if (plus == minus) {
          throw InvalidArgument("certify: partition region " + search.partition[p].first +
                                " straddles the breakpoint " + "x_" + std::to_string(comp) + " = " +
                                std::to_string(value) + " of its mode");
        }
        if (!plus) continue;
        for (int j = 0; j <= nv; ++j) b.Z[p].add(m_vars[j], sym(ell, Vector::Unit(nv + 1, j)));
      }
    }
  }
  // Objective: Σ_P trace Z_P (+ relaxation_price t, t ≥ 0, when relaxed).
  for (const auto& Zp : b.Z) {
    for (const auto& [v, m] : Zp.terms) out.sdp.objective[static_cast<std::size_t>(v - 1)] += m.trace();
  }
  if (relaxation_price > 0.0) {
    b.relaxation = out.sdp.add_variable(relaxation_price);
    out.sdp.add(b.relaxation, out.sdp.add_block(-1), 0, 0, 1.0);
    out.relaxation_variable = b.relaxation;
  }

  const Matrix W = b.decay_matrix();
  const Matrix& J = b.J;
  // Flow: Q = Jᵀ Z (E F̂) + (E F̂)ᵀ Z J + W, at each corner of the inputs' range.
  std::vector<std::vector<double>> corners{{}};
  for (const auto& in : model.inputs) {
    const auto [wl, wh] = in.enclosure(search.lo, search.hi);
    std::vector<std::vector<double>> next;
    for (const auto& c : corners) {
      for (double w : {wl, wh}) {
        next.push_back(c);
        next.back().push_back(w);
      }
    }
    corners = next;
  }
  for (const auto& F : model.flows) {
    for (std::size_t p = 0; p < search.partition.size(); ++p) {
      std::vector<LinearConstraint> region = F.region.constraints;
      const auto& pc = search.partition[p].second.constraints;
      region.insert(region.end(), pc.begin(), pc.end());
      for (const auto& w : corners) {
        Matrix EF = Matrix::Zero(nv + 1, n + 1);
        Vector bw = F.b;
        if (F.B.size() != 0) bw += F.B * Eigen::Map<const Vector>(w.data(), static_cast<Eigen::Index>(w.size()));
        for (int k = 0; k < nv; ++k) {
          EF.block(k, 0, 1, n) = F.A.row(search.components[k]);
          EF(k, n) = bw(search.components[k]);
        }
        AffineMatrix Q = b.Z[p].sandwich(J.transpose(), EF);
        AffineMatrix Qt = Q.transpose();
        Q.add(Qt);
        Q.constant += W;
        if (b.condition(Q, region)) ++out.flow_conditions;
        if (F.B.size() == 0) break;  // no inputs: one corner
      }
    }
  }
  // Jumps: Q = Gᵀ Z_l G − Jᵀ Z_j J.
  for (const auto& Jp : model.jumps) {
    Matrix G = Matrix::Zero(nv + 1, n + 1);
    for (int k = 0; k < nv; ++k) {
      G.block(k, 0, 1, n) = Jp.R.row(search.components[k]);
      G(k, n) = Jp.s(search.components[k]);
    }
    G(nv, n) = 1.0;
    for (std::size_t j = 0; j < search.partition.size(); ++j) {
      for (std::size_t l = 0; l < search.partition.size(); ++l) {
        std::vector<LinearConstraint> region = Jp.region.constraints;
        const auto& before = search.partition[j].second.constraints;
        region.insert(region.end(), before.begin(), before.end());
        for (const auto& c : search.partition[l].second.constraints) region.push_back(pulled_back(c, Jp.R, Jp.s));
        AffineMatrix Q = b.Z[l].sandwich(G.transpose(), G);
        Q.add(b.Z[j].sandwich(J.transpose(), J), -1.0);
        if (b.condition(Q, region)) ++out.jump_conditions;
      }
    }
  }
  // V ≥ 0 on each region ∩ C and ∩ D (the declared pieces: (47) is
  // negative outside Ξ̄, where b q σ < 0); V ≤ 0 on the attractor's regions.
  std::vector<const Region*> sets;  // C and D as declared: where V is a certificate
  for (const auto& F : model.flows) sets.push_back(&F.region);
  for (const auto& Jp : model.jumps) sets.push_back(&Jp.region);
  for (std::size_t p = 0; p < search.partition.size(); ++p) {
    AffineMatrix Q(n + 1, n + 1);
    Q.add(b.Z[p].sandwich(J.transpose(), J), -1.0);
    for (const Region* r : sets) {
      std::vector<LinearConstraint> region = r->constraints;
      const auto& pc = search.partition[p].second.constraints;
      region.insert(region.end(), pc.begin(), pc.end());
      if (b.condition(Q, region)) ++out.positivity_conditions;
    }
    for (const auto& [name, a] : search.attractor) {
      std::vector<LinearConstraint> region = a.constraints;
      const auto& pc = search.partition[p].second.constraints;
      region.insert(region.end(), pc.begin(), pc.end());
      if (b.condition(b.Z[p].sandwich(J.transpose(), J), region)) ++out.attractor_conditions;
    }
  }

  // A variable no condition reads (V's terms in v on the stick mode, where
  // every state of C and D has v = 0) is dropped, 0 in V: an SDP with an
  // empty constraint matrix is refused by CSDP, and V there is never used.
  std::vector<int> renumber(static_cast<std::size_t>(out.sdp.variables) + 1, 0);
  for (const auto& e : out.sdp.entries) {
    if (e.matrix > 0) renumber[static_cast<std::size_t>(e.matrix)] = 1;
  }
  int next = 0;
  std::vector<double> objective;
  for (int v = 1; v <= out.sdp.variables; ++v) {
    if (!renumber[v]) continue;
    renumber[v] = ++next;
    objective.push_back(out.sdp.objective[static_cast<std::size_t>(v - 1)]);
  }
  for (auto& e : out.sdp.entries) {
    if (e.matrix > 0) e.matrix = renumber[static_cast<std::size_t>(e.matrix)];
  }
  out.sdp.variables = next;
  out.sdp.objective = std::move(objective);
  if (out.relaxation_variable) out.relaxation_variable = renumber[static_cast<std::size_t>(out.relaxation_variable)];

  for (std::size_t p = 0; p < search.partition.size(); ++p) {
    CertificateSdp::Piece piece{search.partition[p].first, search.partition[p].second, {}};
    for (const auto& [v, m] : b.Z[p].terms) {
      if (!renumber[static_cast<std::size_t>(v)]) continue;
      for (int r = 0; r <= nv; ++r) {
        for (int c = r; c <= nv; ++c) {
          if (m(r, c) != 0.0) piece.terms.push_back({renumber[static_cast<std::size_t>(v)], r, c, m(r, c)});
        }
      }
    }
    out.pieces.push_back(std::move(piece));
  }
  return out;
}

PiecewiseQuadratic certificate_from_solution(const CertificateSdp& s, const std::vector<double>& y) {
  if (static_cast<int>(y.size()) != s.sdp.variables) {
    throw InvalidArgument("certify: the solution has " + std::to_string(y.size()) + " values, the SDP " +
                          std::to_string(s.sdp.variables) + " variables");
  }
  const int n = s.dim, nv = static_cast<int>(s.components.size());
  PiecewiseQuadratic out{n, {}};
  for (const auto& piece : s.pieces) {
    Matrix Z = Matrix::Zero(nv + 1, nv + 1);
    for (const auto& t : piece.terms) {
      Z(t.row, t.col) += t.coefficient * y[static_cast<std::size_t>(t.variable - 1)];
      if (t.row != t.col) Z(t.col, t.row) = Z(t.row, t.col);
    }
    QuadraticForm f = QuadraticForm::zero(n);
    for (int a = 0; a < nv; ++a) {
      for (int b = 0; b < nv; ++b) f.H(s.components[a], s.components[b]) = Z(a, b);
      f.h(s.components[a]) = 2.0 * Z(a, nv);
    }
    f.h0 = Z(nv, nv);
    out.pieces.push_back({piece.name, piece.region, f});
  }
  return out;
}

}  // namespace hybrid::verification
