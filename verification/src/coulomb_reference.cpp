#include "hybrid/verification/coulomb_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "hybrid/errors.hpp"

namespace hybrid::verification {
namespace {

[[noreturn]] void fail_gain(const std::string& inequality, const std::string& values) {
  throw InvalidArgument("CoulombPidGains: " + inequality + " must hold (" + values + ")");
}

std::string show(const char* name, double value) {
  std::ostringstream os;
  os.precision(17);
  os << name << " = " << value;
  return os.str();
}

double deadzone(double phi, double Fs) {
  if (phi > Fs) return phi - Fs;
  if (phi < -Fs) return phi + Fs;
  return 0.0;
}

// The slip equilibrium x* = (0, q F_s, 0): the unique solution of
// A x* = b0 q F_s (row 1 gives v = 0, row 2 σ = 0, row 3 φ = q F_s).
Eigen::Vector3d slip_equilibrium(int q, double Fs) { return {0.0, q * Fs, 0.0}; }

int slip_direction(FrictionPhase k) {
  return k == FrictionPhase::slip_positive ? 1 : k == FrictionPhase::slip_negative ? -1 : 0;
}

FrictionPhase slip_kind(int q) { return q > 0 ? FrictionPhase::slip_positive : FrictionPhase::slip_negative; }

// Is a state at v = 0 in S_q of (22)? q φ > F_s, or q φ = F_s with q σ > 0
// (on the edge of the stick band, σ drives φ out of it: φ' = σ).
bool in_S(int q, const Eigen::Vector3d& x, double Fs) { return q * x(1) > Fs || (q * x(1) == Fs && q * x(0) > 0.0); }

// Bisection down to adjacent doubles on [lo, hi] with pred(lo) false and
// pred(hi) true; returns the smallest hi found. Bisection (not Brent) because
// it cannot fail: ~60 closed-form evaluations per call, negligible here.
template <class Pred>
double bisect(double lo, double hi, Pred pred) {
  for (;;) {
    const double mid = lo + 0.5 * (hi - lo);
    if (!(mid > lo && mid < hi)) return hi;
    (pred(mid) ? hi : lo) = mid;
  }
}

}  // namespace

void CoulombPidGains::validate() const {
  // Assumption 1: k_i > 0, k_p > 0, k_p k_d > k_i (Routh–Hurwitz for
  // s³ + k_d s² + k_p s + k_i, the characteristic polynomial of A).
  // Written as !(a > b) so that NaN fails too.
  if (!(kp > 0.0) || !std::isfinite(kp)) fail_gain("kp > 0", show("kp", kp));
  if (!(ki > 0.0) || !std::isfinite(ki)) fail_gain("ki > 0", show("ki", ki));
  if (!(kp * kd > ki) || !std::isfinite(kd)) fail_gain("kp kd > ki", show("kp kd", kp * kd) + ", " + show("ki", ki));
  if (!(Fs > 0.0) || !std::isfinite(Fs)) fail_gain("Fs > 0", show("Fs", Fs));
}

Eigen::Matrix3d CoulombPidGains::A() const {
  Eigen::Matrix3d a;
  a << 0.0, 0.0, -ki,  //
      1.0, 0.0, -kp,   //
      0.0, 1.0, -kd;
  return a;
}

double coulomb_distance_sq(const CoulombPidGains& g, const Eigen::Vector3d& x) {
  const double dz = deadzone(x(1), g.Fs);
  return x(0) * x(0) + x(2) * x(2) + dz * dz;
}

double coulomb_lyapunov_V(const CoulombPidGains& g, const Eigen::Vector3d& x) {
  const double s = x(0), phi = x(1), v = x(2);
  const double quad = (g.kd / g.ki) * s * s - 2.0 * s * v + g.kp * v * v;
  // min over f ∈ F_s Sign(v) of |φ − f|²: the projection onto [−F_s, F_s]
  // at v = 0 (the deadzone), the single value F_s sign v otherwise.
  const double r = v == 0.0 ? deadzone(phi, g.Fs) : phi - (v > 0.0 ? g.Fs : -g.Fs);
  return quad + r * r;
}

namespace {

// First phase. v0 ≠ 0: slip with q = sign v0. v0 = 0: the rule of (20),
// (22) — slip at once from S_{±1}, otherwise stick (this includes the edge
// |φ0| = F_s with σ0 pushing inward or σ0 = 0).
FrictionPhase first_phase(const Eigen::Vector3d& x0, double Fs) {
  if (x0(2) != 0.0) return slip_kind(x0(2) > 0.0 ? 1 : -1);
  if (in_S(1, x0, Fs)) return FrictionPhase::slip_positive;
  if (in_S(-1, x0, Fs)) return FrictionPhase::slip_negative;
  return FrictionPhase::stick;
}

// φ(τ) = φ0 + σ τ reaches the edge of the band that σ pushes towards.
// σ = 0: an equilibrium in A of (18), stick forever.
double stick_duration(const Eigen::Vector3d& x, double Fs) {
  const double s = x(0);
  const double duration = s > 0.0   ? (Fs - x(1)) / s
                          : s < 0.0 ? (-Fs - x(1)) / s
                                    : std::numeric_limits<double>::infinity();
  // Never negative by the phase rules (a stick starts inside the band or
  // on an edge σ does not push across); clamp as a guard against rounding.
  return std::max(duration, 0.0);
}

// Slip q ends at a zero of v, where q v' = q φ − F_s ≤ 0, so q φ ≤ F_s
// up to rounding. Next: reversal if in S_{−q}; slip q again only after a
// tangential touch (q φ = F_s, q σ > 0, then q v'' = q σ > 0); otherwise
// stick. A rounded q φ slightly above F_s with q σ ≤ 0 must stick, not
// "slip q" (v would go the wrong way at once). Sets v = 0 in `x_end`.
FrictionPhase phase_after_slip(int q, Eigen::Vector3d& x_end, double Fs) {
  x_end(2) = 0.0;
  // A computed φ within a few ulps of ±F_s is on the edge: snap it, so
  // that rounding cannot produce a stick of length ~1e-16 / |σ| where the
  // exact solution reverses (or a stick starting just outside the band).
  if (std::abs(std::abs(x_end(1)) - Fs) <= 8.0 * std::numeric_limits<double>::epsilon() * Fs)
    x_end(1) = std::copysign(Fs, x_end(1));
  if (in_S(-q, x_end, Fs)) return slip_kind(-q);
  if (q * x_end(1) >= Fs && q * x_end(0) > 0.0) return slip_kind(q);
  return FrictionPhase::stick;
}

}  // namespace

CoulombPidReference::CoulombPidReference(const CoulombPidGains& gains, const Eigen::Vector3d& x0, double t_end)
    : gains_(gains), t_end_(t_end) {
  gains_.validate();
  if (!x0.allFinite()) throw InvalidArgument("CoulombPidReference: x0 must be finite");
  if (!(t_end >= 0.0) || !std::isfinite(t_end))
    throw InvalidArgument("CoulombPidReference: t_end must be finite and >= 0 (" + show("t_end", t_end) + ")");
  A_ = gains_.A();
  // Grid for bracketing the end of a slip: fine against the fastest time
  // scale 1/max|λ(A)| so that v has at most one extremum per grid interval
  // (the scan also catches a dip below 0 between two positive samples).
  // ‖A‖_∞ = max(k_i, 1 + k_p, 1 + k_d) bounds max|λ| from above.
  const double rho = A_.cwiseAbs().rowwise().sum().maxCoeff();
  scan_step_ = std::min(1e-3, 0.05 / rho);

  const double Fs = gains_.Fs;
  FrictionPhase kind = first_phase(x0, Fs);

  double t = 0.0;
  Eigen::Vector3d x = x0;
  for (;;) {
    if (phases_.size() >= max_phases)
      throw std::runtime_error("CoulombPidReference: more than max_phases phases (Zeno-like bug?)");
    ReferencePhase p{kind, t, t_end_, x};
    const double horizon = t_end_ - t;
    const int q = slip_direction(kind);
    double duration;
    if (kind == FrictionPhase::stick) {
      duration = stick_duration(x, Fs);
    } else {
      duration = slip_duration(x, q, horizon);
    }
    if (duration >= horizon) {
      phases_.push_back(p);
      break;
    }
    p.t_end = t + duration;
    phases_.push_back(p);

    Eigen::Vector3d x_next = evaluate(p, duration);
    if (kind == FrictionPhase::stick) {
      // Stick → slip in the direction of σ, at φ = ±F_s exactly (that is
      // where the ramp stops; avoids φ0 + σ τ rounding to just inside).
      const int qn = x(0) > 0.0 ? 1 : -1;
      x_next(1) = qn * Fs;
      kind = slip_kind(qn);
    } else {
      kind = phase_after_slip(q, x_next, Fs);
    }
    t = p.t_end;
    x = x_next;
  }
}

Eigen::Vector3d CoulombPidReference::evaluate(const ReferencePhase& p, double tau) const {
  if (p.kind == FrictionPhase::stick) {
    // v ≡ 0, σ' = −k_i v = 0, φ' = σ − k_p v = σ: exact in floating point
    // whenever σ τ is.
    return {p.x_begin(0), p.x_begin(1) + p.x_begin(0) * tau, 0.0};
  }
  const Eigen::Vector3d xs = slip_equilibrium(slip_direction(p.kind), gains_.Fs);
  const Eigen::Matrix3d E = (A_ * tau).exp();
  return xs + E * (p.x_begin - xs);
}

double CoulombPidReference::slip_duration(const Eigen::Vector3d& x0, int q, double horizon) const {
  if (horizon <= 0.0) return 0.0;
  const double Fs = gains_.Fs, kd = gains_.kd;
  const Eigen::Vector3d xs = slip_equilibrium(q, Fs);
  const Eigen::Vector3d d = x0 - xs;
  // Closed-form state at local time τ; the scan and the bisection use it
  // directly (no propagated e^{A dt} products, so no drift in the bracket).
  auto state = [&](double tau) -> Eigen::Vector3d { return xs + (A_ * tau).exp() * d; };
  // q v and q v' = q (φ − k_d v − q F_s): the slip lasts while q v > 0.
  auto qv = [&](const Eigen::Vector3d& x) { return q * x(2); };
  auto qdv = [&](const Eigen::Vector3d& x) { return q * (x(1) - kd * x(2) - q * Fs); };
  auto ended = [&](double tau) { return qv(state(tau)) <= 0.0; };

  double h = std::min(scan_step_, horizon);
  // A slip that starts at v = 0 (from stick or a reversal) has q v(0) = 0 and
  // maybe q v'(0) = 0; q v > 0 on some (0, ε). If the first grid point
  // already has q v ≤ 0, the slip is shorter than one step: halve towards 0
  // until q v > 0 to get a proper bracket.
  if (ended(h)) {
    double hi = h, lo = 0.5 * h;
    while (ended(lo)) {
      hi = lo;
      lo *= 0.5;
      if (!(lo > 0.0))
        throw std::logic_error("CoulombPidReference: slip phase without any q v > 0 (wrong phase decision)");
    }
    return bisect(lo, hi, ended);
  }
  double a = 0.0;
  Eigen::Vector3d xa = x0;
  for (;;) {
    const double b = std::min(a + h, horizon);
    const Eigen::Vector3d xb = state(b);
    // q v(a) > 0 here (for a = 0 with v0 = 0, the first b = h is past the
    // check above), so [a, b] brackets the first zero.
    if (qv(xb) <= 0.0) return bisect(a, b, ended);
    // Both samples positive, but q v may dip to ≤ 0 in between: a local
    // minimum of q v sits where q v' goes from < 0 to > 0. Find it and test.
    if (qdv(xa) < 0.0 && qdv(xb) > 0.0) {
      const double tm = bisect(a, b, [&](double tau) { return qdv(state(tau)) > 0.0; });
      if (ended(tm)) return bisect(a, tm, ended);
    }
    if (b >= horizon) return horizon;
    a = b;
    xa = xb;
  }
}

std::size_t CoulombPidReference::phase_index_at(double t) const {
  if (!(t >= 0.0 && t <= t_end_)) {
    throw InvalidArgument("CoulombPidReference: t outside [0, t_end] (" + show("t", t) + ", " + show("t_end", t_end_) +
                          ")");
  }
  // Last phase with t_begin ≤ t (t_begin is non-decreasing, phases_[0] at 0).
  const auto it = std::upper_bound(phases_.begin(), phases_.end(), t,
                                   [](double tt, const ReferencePhase& p) { return tt < p.t_begin; });
  return static_cast<std::size_t>(it - phases_.begin()) - 1;
}

Eigen::Vector3d CoulombPidReference::state_at(double t) const {
  const ReferencePhase& p = phases_[phase_index_at(t)];
  return evaluate(p, t - p.t_begin);
}

Eigen::Vector3d CoulombPidReference::state_in_phase(std::size_t k, double t) const {
  if (k >= phases_.size()) throw InvalidArgument("CoulombPidReference: phase index out of range");
  const ReferencePhase& p = phases_[k];
  if (!(t >= p.t_begin && t <= p.t_end)) {
    throw InvalidArgument("CoulombPidReference: t outside phase " + std::to_string(k) + " (" + show("t", t) + ", " +
                          show("t_begin", p.t_begin) + ", " + show("t_end", p.t_end) + ")");
  }
  return evaluate(p, t - p.t_begin);
}

double CoulombPidReference::stick_multiplier_at(double t) const {
  const ReferencePhase& p = phases_[phase_index_at(t)];
  if (p.kind != FrictionPhase::stick) return std::numeric_limits<double>::quiet_NaN();
  return -evaluate(p, t - p.t_begin)(1);
}

}  // namespace hybrid::verification
