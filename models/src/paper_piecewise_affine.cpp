// The piecewise-affine structure of the paper's closed loops and automata
// (hybrid/piecewise_affine.hpp), for `hybridsim check --prove`. Each piece
// repeats the model's own formula on one mode; `--prove` compares them with
// the model's flow, jump and sets on samples before it proves anything.
//
// Common to all: σ' = −k_i v, φ' = σ − k_p v, v' = −k_d v + (φ coefficient) φ
// + the friction's constant, and the dwell timer τ' = 1 − dz₁(τ/δ), which is
// affine on τ ≤ δ (τ' = 1) and on τ ≥ δ (τ' = 2 − τ/δ): two pieces.
#include <cmath>

#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/pid_loops.hpp"

namespace hybrid::models {

namespace {

constexpr int kSigma = 0, kPhi = 1, kV = 2;

Eigen::MatrixXd loop_matrix(const FrictionPidParameters& p, int n, double phi_coefficient) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A(kSigma, kV) = -p.ki;
  A(kPhi, kSigma) = 1.0;
  A(kPhi, kV) = -p.kp;
  A(kV, kV) = -p.kd;
  A(kV, kPhi) = phi_coefficient;
  return A;
}

AffineFlowPiece flow_piece(std::string name, Region region, Eigen::MatrixXd A, double v_constant) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(A.rows());
  b(kV) = v_constant;
  return {std::move(name), std::move(region), std::move(A), std::move(b)};
}

void add_with_timer(std::vector<AffineFlowPiece>& out, const AffineFlowPiece& piece, int tau, double delta) {
  AffineFlowPiece early = piece, late = piece;
  early.name += ", tau <= delta";
  early.region.at_most(tau, delta);
  early.b(tau) = 1.0;
  late.name += ", tau >= delta";
  late.region.at_least(tau, delta);
  late.A(tau, tau) = -1.0 / delta;
  late.b(tau) = 2.0;
  out.push_back(std::move(early));
  out.push_back(std::move(late));
}

// A relay loop's solution velocities (Coulomb friction F_s Sign(v)): slip on
// either side, and on v = 0 stick (v' = 0, the friction equals φ) while
// |φ| ≤ F_s, else the slip the solution starts (SurfaceVelocities::solutions).
std::vector<AffineFlowPiece> relay_loop_pieces(const FrictionPidParameters& p, int n) {
  const double F = p.Fs;
  Eigen::MatrixXd stick = loop_matrix(p, n, 0.0);
  stick(kV, kV) = 0.0;
  return {flow_piece("slip v > 0", Region(n).above(kV, 0.0), loop_matrix(p, n, 1.0), -F),
          flow_piece("slip v < 0", Region(n).below(kV, 0.0), loop_matrix(p, n, 1.0), F),
          flow_piece("stick", Region(n).equal(kV, 0.0).at_most(kPhi, F).at_least(kPhi, -F), stick, 0.0),
          flow_piece("v = 0, leaving to v > 0", Region(n).equal(kV, 0.0).above(kPhi, F), loop_matrix(p, n, 1.0), -F),
          flow_piece("v = 0, leaving to v < 0", Region(n).equal(kV, 0.0).below(kPhi, -F), loop_matrix(p, n, 1.0), F)};
}

// x ↦ R x + s with R the identity but for the rows `reset`, which become
// s alone (q⁺ = 1, τ⁺ = 0).
AffineJumpPiece jump_piece(std::string name, Region region, int n, std::vector<std::pair<int, double>> reset) {
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  for (const auto& [i, value] : reset) {
    R.row(i).setZero();
    s(i) = value;
  }
  return {std::move(name), std::move(region), std::move(R), std::move(s)};
}

std::string signed_name(const char* what, double value) {
  return std::string(what) + (value > 0 ? " = 1" : value < 0 ? " = -1" : " = 0");
}

// The box of the paper's certificates: ±3 for σ, φ, v, the modes' values,
// τ ∈ [0, 2δ].
void paper_box(CertificateSearch& s, int n, const std::vector<int>& modes, int tau, double delta) {
  s.lo.assign(n, -3.0);
  s.hi.assign(n, 3.0);
  for (int m : modes) s.lo[m] = -1.0, s.hi[m] = 1.0;
  s.lo[tau] = 0.0;
  s.hi[tau] = 2.0 * delta;
}

// The decay asked by certify: ⟨∇V, f⟩ ≤ −v² (V's scale is free; V (25)
// and (27) decay at c v², c = 2 (k_p k_d − k_i)).
QuadraticForm velocity_squared(int n) {
  QuadraticForm w = QuadraticForm::zero(n);
  w.H(kV, kV) = 1.0;
  return w;
}

// The regions of a mode split at the breakpoints `levels` of φ (sorted).
void add_phi_bands(CertificateSearch& s, const std::string& mode, const Region& base,
                   const std::vector<double>& levels) {
  for (std::size_t k = 0; k <= levels.size(); ++k) {
    Region r = base;
    std::string name = mode;
    if (k > 0) r.at_least(kPhi, levels[k - 1]), name += ", phi >= " + std::to_string(levels[k - 1]);
    if (k < levels.size()) r.at_most(kPhi, levels[k]), name += ", phi <= " + std::to_string(levels[k]);
    s.partition.emplace_back(name, r);
  }
}

}  // namespace

std::optional<PiecewiseAffine> PidLoop::piecewise_affine() const {
  if (stribeck) return std::nullopt;  // ψ(v) of (15) is not declared
  return PiecewiseAffine{3, relay_loop_pieces(p, 3), {}, {}};
}

// (30): the flow of (17) with the timer (on all of ℝ³ × [0, 2δ], more than
// C, which proving allows); D of (30c) is {φσ ≤ 0, φv ≤ 0}: φ ≥ 0 with σ, v
// ≤ 0, φ ≤ 0 with σ, v ≥ 0, or φ = 0; g = (σ, −αφ, v, 0).
std::optional<PiecewiseAffine> ResetPidLoop::piecewise_affine() const {
  if (stribeck) return std::nullopt;
  constexpr int n = 4, tau = 3;
  PiecewiseAffine out{n, {}, {}, {}};
  for (const auto& piece : relay_loop_pieces(p, n)) add_with_timer(out.flows, piece, tau, p.delta);
  const auto window = [&] { return Region(n).at_least(tau, p.delta).at_most(tau, 2.0 * p.delta); };
  std::vector<std::pair<std::string, Region>> parts{
      {"phi >= 0, sigma <= 0, v <= 0", window().at_least(kPhi, 0.0).at_most(kSigma, 0.0).at_most(kV, 0.0)},
      {"phi <= 0, sigma >= 0, v >= 0", window().at_most(kPhi, 0.0).at_least(kSigma, 0.0).at_least(kV, 0.0)},
      {"phi = 0", window().equal(kPhi, 0.0)}};
  for (auto& [name, region] : parts) {
    AffineJumpPiece j = jump_piece("reset (30b), " + name, region, n, {{tau, 0.0}});
    j.R(kPhi, kPhi) = -p.alpha;
    out.jumps.push_back(std::move(j));
  }
  return out;
}

// (23) (and (36) with F = F_∞ in slip): slip q = ±1 with q v ≥ 0, stick
// q = v = 0 with |φ| ≤ F_s; D₁, D₋₁ (q = 0 → ±1, τ⁺ = 0) and D₀ (q → 0).
std::optional<PiecewiseAffine> HdeltaCoulomb::piecewise_affine() const {
  constexpr int n = dim;
  PiecewiseAffine out{n, {}, {}, {}};
  const double F = slip_friction();
  const auto xi = [&] { return Region(n).at_least(tau, 0.0); };
  for (double qv : {1.0, -1.0}) {
    const Region slip = xi().equal(q, qv).with_sign(v, qv);
    add_with_timer(out.flows, flow_piece("slip " + signed_name("q", qv), slip, loop_matrix(p, n, 1.0), -qv * F), tau,
                   dwell());
  }
  add_with_timer(out.flows,
                 flow_piece("stick", xi().equal(q, 0.0).equal(v, 0.0).at_most(phi, p.Fs).at_least(phi, -p.Fs),
                            loop_matrix(p, n, 0.0), 0.0),
                 tau, dwell());
  out.jumps.push_back(jump_piece("D1 (23h)",
                                 xi().equal(q, 0.0).equal(v, 0.0).at_least(phi, p.Fs).at_least(tau, dwell()), n,
                                 {{q, 1.0}, {tau, 0.0}}));
  out.jumps.push_back(jump_piece("D-1 (23i)",
                                 xi().equal(q, 0.0).equal(v, 0.0).at_most(phi, -p.Fs).at_least(tau, dwell()), n,
                                 {{q, -1.0}, {tau, 0.0}}));
  out.jumps.push_back(
      jump_piece("D0 (23j), q = 1", xi().equal(q, 1.0).equal(v, 0.0).at_most(phi, p.Fs), n, {{q, 0.0}}));
  out.jumps.push_back(
      jump_piece("D0 (23j), q = -1", xi().equal(q, -1.0).equal(v, 0.0).at_least(phi, -p.Fs), n, {{q, 0.0}}));
  // certify: V a quadratic of (σ, φ, v) per q; in stick split at ±F_s (the
  // stick band) and, for (36), at ±F_∞ too (the slip level).
  CertificateSearch search{{sigma, phi, v}, {}, velocity_squared(n), {}, {}};
  for (double qv : {1.0, -1.0}) search.partition.emplace_back(signed_name("q", qv), Region(n).equal(q, qv));
  std::vector<double> levels{-p.Fs, p.Fs};
  if (F < p.Fs) levels = {-p.Fs, -F, F, p.Fs};
  add_phi_bands(search, "q = 0", Region(n).equal(q, 0.0), levels);
  // Ā of (27): σ = v = 0 with φ = q F in slip, |φ| ≤ F in stick (F the
  // slip level).
  const auto at_rest = [&] { return Region(n).equal(sigma, 0.0).equal(v, 0.0); };
  for (double qv : {1.0, -1.0})
    search.attractor.emplace_back(signed_name("q", qv), at_rest().equal(q, qv).equal(phi, qv * F));
  search.attractor.emplace_back("q = 0", at_rest().equal(q, 0.0).at_most(phi, F).at_least(phi, -F));
  paper_box(search, n, {q}, tau, dwell());
  out.search = std::move(search);
  return out;
}

// (33) in x̂ = (σ, φ̂, v, q, τ, a), for a = ±1 (a v ≥ 0).
std::optional<PiecewiseAffine> HdeltaResetCoulombShifted::piecewise_affine() const {
  constexpr int n = dim;
  PiecewiseAffine out{n, {}, {}, {}};
  for (double av : {1.0, -1.0}) {
    const auto xi = [&] { return Region(n).at_least(tau, 0.0).equal(a, av).with_sign(v, av); };
    const std::string mode = ", " + signed_name("a", av);
    for (double qv : {1.0, -1.0}) {
      const Region slip = xi().equal(q, qv).with_sign(v, qv);
      add_with_timer(out.flows, flow_piece("slip " + signed_name("q", qv) + mode, slip, loop_matrix(p, n, 1.0), 0.0),
                     tau, dwell());
    }
    Region stick = xi().equal(q, 0.0).equal(v, 0.0);
    stick.with_sign(phihat, -av);  // a φ̂ ≤ 0 (33e)
    add_with_timer(out.flows, flow_piece("stick" + mode, stick, loop_matrix(p, n, 0.0), 0.0), tau, dwell());

    Region to_slip = xi().equal(q, 0.0).equal(v, 0.0).at_least(tau, dwell());  // (33f): a φ̂ ≥ 0
    to_slip.with_sign(phihat, av);
    for (double new_q : literal() ? std::vector<double>{1.0, -1.0} : std::vector<double>{av}) {
      out.jumps.push_back(
          jump_piece("stick to slip, q+ " + signed_name("", new_q) + mode, to_slip, n, {{q, new_q}, {tau, 0.0}}));
    }
    for (double qv : {1.0, -1.0}) {  // (33g): φ̂⁺ = (1 − α) a F_s − α φ̂, q⁺ = 0, a⁺ = −a
      Region d0 = xi().equal(q, qv).equal(v, 0.0);
      d0.with_sign(phihat, -av);
      AffineJumpPiece j = jump_piece("D0 " + signed_name("q", qv) + mode, d0, n, {{q, 0.0}});
      j.R(phihat, phihat) = -p.alpha;
      j.s(phihat) = (1.0 - p.alpha) * av * p.Fs;
      j.R(a, a) = -1.0;
      out.jumps.push_back(std::move(j));
    }
  }
  return out;
}

// (44) in ξ̄ = (σ, φ, v, b, q, τ) for b = ±1, q ∈ {−1, 0, 1}; Ξ̄'s σφ ≥
// (k_p/k_i)σ² is the union of {σ ≥ 0, φ ≥ (k_p/k_i)σ} and {σ ≤ 0, φ ≤
// (k_p/k_i)σ}. In slip v' = −k_d v + φ − q F_s + q |ψ(v)|: |ψ(v)| is the
// bounded input (its range over an interval of v, stribeck_magnitude_range).
std::optional<PiecewiseAffine> HdeltaResetStribeck::piecewise_affine() const {
  constexpr int n = dim;
  const double k = kpki();
  PiecewiseAffine out{n, {}, {}, {}};
  out.inputs.push_back({"|psi(v)|",
                        {v},
                        [q = p](std::span<const double> x) { return std::abs(q.stribeck(x[v])); },
                        [q = p](std::span<const double> lo, std::span<const double> hi) {
                          return stribeck_magnitude_range(q, lo[v], hi[v]);
                        }});
  const auto xi = [&](double bv, double qv, int side) {
    Region r = Region(n).at_least(tau, 0.0).equal(b, bv).equal(q, qv);
    if (qv != 0.0) {
      r.with_sign(v, qv).with_sign(sigma, bv * qv).with_sign(phi, bv * qv);  // q v, b q σ, b q φ ≥ 0
    }
    std::vector<double> a(n, 0.0);  // φ − (k_p/k_i) σ
    a[phi] = 1.0;
    a[sigma] = -k;
    if (side > 0)
      r.at_least(sigma, 0.0).linear_at_least(a, 0.0);
    else
      r.at_most(sigma, 0.0).linear_at_most(a, 0.0);
    return r;
  };
  for (double bv : {1.0, -1.0}) {
    for (int side : {1, -1}) {
      const std::string mode = ", " + signed_name("b", bv) + (side > 0 ? ", sigma >= 0" : ", sigma <= 0");
      for (double qv : {1.0, -1.0}) {
        AffineFlowPiece slip =
            flow_piece("slip " + signed_name("q", qv) + mode, xi(bv, qv, side), loop_matrix(p, n, 1.0), -qv * p.Fs);
        slip.B = Eigen::MatrixXd::Zero(n, 1);
        slip.B(v, 0) = qv;
        add_with_timer(out.flows, slip, tau, dwell());
      }
      add_with_timer(out.flows,
                     flow_piece("stick" + mode, xi(bv, 0.0, side).equal(v, 0.0).at_most(phi, p.Fs).at_least(phi, -p.Fs),
                                loop_matrix(p, n, 0.0), 0.0),
                     tau, dwell());
      for (double qv : {1.0, -1.0}) {
        if (bv > 0) {  // D_σ: σ = 0, b = 1: φ⁺ = −φ, b⁺ = −b
          AffineJumpPiece j =
              jump_piece("D_sigma, " + signed_name("q", qv) + mode, xi(bv, qv, side).equal(sigma, 0.0), n, {});
          j.R(phi, phi) = -1.0;
          j.R(b, b) = -1.0;
          out.jumps.push_back(std::move(j));
        }
        out.jumps.push_back(
            jump_piece("D_0, " + signed_name("q", qv) + mode, xi(bv, qv, side).equal(v, 0.0), n, {{q, 0.0}}));
      }
      if (bv < 0) {  // D_v: v = 0, b = −1, q = 0: φ⁺ = (k_p/k_i) σ, b⁺ = −b
        AffineJumpPiece j = jump_piece("D_v" + mode, xi(bv, 0.0, side).equal(v, 0.0), n, {});
        j.R.row(phi).setZero();
        j.R(phi, sigma) = k;
        j.R(b, b) = -1.0;
        out.jumps.push_back(std::move(j));
      } else {  // D_1, D_-1: v = 0, b = 1, q = 0, τ ≥ δ, ±φ ≥ F_s
        const Region base = xi(bv, 0.0, side).equal(v, 0.0).at_least(tau, dwell());
        out.jumps.push_back(jump_piece("D_1" + mode, Region(base).at_least(phi, p.Fs), n, {{q, 1.0}, {tau, 0.0}}));
        out.jumps.push_back(jump_piece("D_-1" + mode, Region(base).at_most(phi, -p.Fs), n, {{q, -1.0}, {tau, 0.0}}));
      }
    }
  }
  // certify: V a quadratic of (σ, φ, v) per (b, q) in slip; in stick (any
  // b) split at φ = ±F_s and σ = 0 (the family of (47)).
  CertificateSearch search{{sigma, phi, v}, {}, velocity_squared(n), {}, {}};
  for (double bv : {1.0, -1.0}) {
    for (double qv : {1.0, -1.0}) {
      search.partition.emplace_back(signed_name("b", bv) + ", " + signed_name("q", qv),
                                    Region(n).equal(b, bv).equal(q, qv));
    }
  }
  add_phi_bands(search, "q = 0, sigma >= 0", Region(n).equal(q, 0.0).at_least(sigma, 0.0), {-p.Fs, p.Fs});
  add_phi_bands(search, "q = 0, sigma <= 0", Region(n).equal(q, 0.0).at_most(sigma, 0.0), {-p.Fs, p.Fs});
  // Āₑ of (46): σ = v = 0, φ ∈ F_s Sign(b q).
  const auto at_rest = [&] { return Region(n).equal(sigma, 0.0).equal(v, 0.0); };
  for (double bv : {1.0, -1.0}) {
    for (double qv : {1.0, -1.0}) {
      search.attractor.emplace_back(signed_name("b", bv) + ", " + signed_name("q", qv),
                                    at_rest().equal(b, bv).equal(q, qv).equal(phi, bv * qv * p.Fs));
    }
  }
  search.attractor.emplace_back("q = 0", at_rest().equal(q, 0.0).at_most(phi, p.Fs).at_least(phi, -p.Fs));
  paper_box(search, n, {b, q}, tau, dwell());
  out.search = std::move(search);
  return out;
}

std::pair<double, double> stribeck_magnitude_range(const FrictionPidParameters& p, double lo, double hi) {
  // |ψ| is a function of u = |v|, increasing on [0, ε_v] (L₂ u) and on
  // (ε_v, ∞) ((F_s − F_∞) κ u / (1 + κ u)); it may drop at ε_v (Table 1's
  // L₂ = 13.1 is 2.8e-5 above the other branch there), so both one-sided
  // values at ε_v are candidates when [u_lo, u_hi] contains it.
  const double u_lo = lo <= 0.0 && hi >= 0.0 ? 0.0 : std::min(std::abs(lo), std::abs(hi));
  const double u_hi = std::max(std::abs(lo), std::abs(hi));
  const auto mag = [&](double u) { return std::abs(p.stribeck(u)); };
  const double outer = p.eps_v;
  const double after_eps = (p.Fs - p.Finf) * p.kappa * outer / (1.0 + p.kappa * outer);
  double w_lo = std::min(mag(u_lo), mag(u_hi)), w_hi = std::max(mag(u_lo), mag(u_hi));
  if (u_lo <= outer && u_hi > outer) {
    w_lo = std::min(w_lo, after_eps);
    w_hi = std::max(w_hi, p.L2 * outer);
  }
  // A few roundings in each value: widen by 1e-14 relative (and 1e-300).
  return {w_lo * (1.0 - 1e-14) - 1e-300, w_hi * (1.0 + 1e-14) + 1e-300};
}

}  // namespace hybrid::models
