// The paper's Lyapunov functions (paper_certificates.hpp) as quadratic
// pieces, for `hybridsim check --prove`: the common part [σ v] M [σ v]ᵀ plus,
// per mode, the friction term (φ − f)² or the pieces of dz_F(φ)²
// (0 on |φ| ≤ F, (φ ∓ F)² beyond), and for (47) the linear term in σ.
#include "hybrid/models/paper_certificates.hpp"

namespace hybrid::models {

namespace {

// [σ v] M [σ v]ᵀ of (25), (27), (35), (47), on components σ, v of n.
QuadraticForm sigma_v_form(const FrictionPidParameters& p, int n, int sigma, int v) {
  QuadraticForm f = QuadraticForm::zero(n);
  f.H(sigma, sigma) = p.kd / p.ki;
  f.H(sigma, v) = f.H(v, sigma) = -1.0;
  f.H(v, v) = p.kp;
  return f;
}

// + (φ − c)².
QuadraticForm plus_square(QuadraticForm f, int phi, double c) {
  f.H(phi, phi) += 1.0;
  f.h(phi) += -2.0 * c;
  f.h0 += c * c;
  return f;
}

// The three pieces of + dz_F(φ)², each on its part of `region`.
void add_deadzone_pieces(PiecewiseQuadratic& out, const std::string& name, const Region& region,
                         const QuadraticForm& base, int phi, double F) {
  out.pieces.push_back({name + ", phi >= F", Region(region).at_least(phi, F), plus_square(base, phi, F)});
  out.pieces.push_back({name + ", |phi| <= F", Region(region).at_most(phi, F).at_least(phi, -F), base});
  out.pieces.push_back({name + ", phi <= -F", Region(region).at_most(phi, -F), plus_square(base, phi, -F)});
}

}  // namespace

// (25): (φ − F_s sign v)² off v = 0, dz_{F_s}(φ)² on it.
PiecewiseQuadratic PidLyapunov25::quadratic_pieces() const {
  PiecewiseQuadratic out{dim, {}};
  const QuadraticForm m = sigma_v_form(p, dim, sigma, v);
  out.pieces.push_back({"v > 0", Region(dim).above(v, 0.0), plus_square(m, phi, p.Fs)});
  out.pieces.push_back({"v < 0", Region(dim).below(v, 0.0), plus_square(m, phi, -p.Fs)});
  add_deadzone_pieces(out, "v = 0", Region(dim).equal(v, 0.0), m, phi, p.Fs);
  return out;
}

// (27) / (37): (φ − q F)² in slip, dz_F(φ)² in stick.
PiecewiseQuadratic HdeltaLyapunov27::quadratic_pieces() const {
  PiecewiseQuadratic out{dim, {}};
  const QuadraticForm m = sigma_v_form(p, dim, sigma, v);
  for (double qv : {1.0, -1.0}) {
    out.pieces.push_back({qv > 0 ? "q = 1" : "q = -1", Region(dim).equal(q, qv), plus_square(m, phi, qv * level())});
  }
  add_deadzone_pieces(out, "q = 0", Region(dim).equal(q, 0.0), m, phi, level());
  return out;
}

// (35): one quadratic [σ φ̂ v] P [σ φ̂ v]ᵀ.
PiecewiseQuadratic ShiftedLyapunov35::quadratic_pieces() const {
  QuadraticForm f = sigma_v_form(p, dim, sigma, v);
  f.H(phihat, phihat) = 1.0;
  return {dim, {{"all", Region(dim), f}}};
}

// (47): slip (φ − b q F_s)² + 2 (k_p/k_i) F_s b q σ; stick dz_{F_s}(φ)² +
// 2 (k_p/k_i) F_s |σ|, |σ| = ±σ on σ ≷ 0 (both pieces at σ = 0: the
// extreme points of Clarke's gradient).
PiecewiseQuadratic ResetStribeckLyapunov47::quadratic_pieces() const {
  PiecewiseQuadratic out{dim, {}};
  const QuadraticForm m = sigma_v_form(p, dim, sigma, v);
  const double w = 2.0 * kpki() * p.Fs;
  for (double bv : {1.0, -1.0}) {
    for (double qv : {1.0, -1.0}) {
      QuadraticForm f = plus_square(m, phi, bv * qv * p.Fs);
      f.h(sigma) += w * bv * qv;
      out.pieces.push_back({std::string(bv > 0 ? "b = 1" : "b = -1") + (qv > 0 ? ", q = 1" : ", q = -1"),
                            Region(dim).equal(b, bv).equal(q, qv), f});
    }
  }
  for (double s : {1.0, -1.0}) {
    QuadraticForm f = m;
    f.h(sigma) += w * s;
    Region r = Region(dim).equal(q, 0.0);
    if (s > 0)
      r.at_least(sigma, 0.0);
    else
      r.at_most(sigma, 0.0);
    add_deadzone_pieces(out, s > 0 ? "q = 0, sigma >= 0" : "q = 0, sigma <= 0", r, f, phi, p.Fs);
  }
  return out;
}

}  // namespace hybrid::models
