#pragma once
// One step of each Moreau variant (moreau_solver.hpp) for a state of
// compile-time dimension N: the stepper's scratch vectors and the θ
// variant's matrices are fixed-size Eigen objects (Eigen::Dynamic only for
// models larger than the instantiated sizes, see moreau_solver.cpp), so a
// step allocates nothing and multiplies with unrolled loops instead of the
// general matrix-vector kernel.
//
// Rounding: every formula below is the one of the dynamic-size stepper it
// replaces, operation for operation, and the θ products are summed in
// column order (y_i = Σ_j M_ij q_j, j = 0, 1, ...), which is the order of
// Eigen's dynamic GEMV for these sizes. The results are bit-for-bit those of
// the previous implementation; the hand loops of
// bench/moreau_vs_hand_loop_bench.cpp check that on every run.
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>

#include "hybrid/errors.hpp"
#include "hybrid/solvers/moreau_solver.hpp"

namespace hybrid::detail {

// The exact implicit relay step: y₊ = w − a s with s ∈ Sign(y₊), a > 0,
// has the unique solution s = sat(w / a) (prox of a|·|). Returns s.
inline double relay_sign(double w, double a) {
  if (std::abs(w) <= a) return w / a;
  return w > 0.0 ? 1.0 : -1.0;
}

// Index i when c = e_i (then a stick can set x₊[i] = 0 exactly), else -1.
inline int unit_component(const std::vector<double>& c) {
  int idx = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i] == 0.0) continue;
    if (c[i] != 1.0 || idx >= 0) return -1;
    idx = static_cast<int>(i);
  }
  return idx;
}

// Algorithm 1's fixed point did not converge: the solver's own failure for
// the options given (bad input, as ever), not a fault of the model, which
// run_moreau (moreau_loop.hpp) tells apart from what the model throws.
struct FixedPointNotConverged : InvalidArgument {
  using InvalidArgument::InvalidArgument;
};

template <int N>
class MoreauStepper {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;

  MoreauStepper(const ErasedRelayModel& m, const MoreauOptions& o) : m_(m), o_(o), n_(m.dim) {
    f_.resize(n_);
    w_.resize(n_);
    B_ = Eigen::Map<const Eigen::VectorXd>(m.B.data(), n_);
    c_ = Eigen::Map<const Eigen::VectorXd>(m.c.data(), n_);
    unit_ = unit_component(m.c);
    cB_ = 0.0;
    for (int i = 0; i < n(); ++i) cB_ += m.c[i] * m.B[i];
    if (!(cB_ > 0.0)) throw InvalidArgument("relay model: cᵀB must be > 0 (got " + std::to_string(cB_) + ")");
    if (o.variant == MoreauVariant::theta) prepare_theta();
    if (o.variant == MoreauVariant::algorithm1 && !m.pid) {
      throw InvalidArgument(
          "variant algorithm1 needs a PID loop in physical coordinates (the paper's closed loops); "
          "use prox or theta for this model");
    }
    if (m.pid) {
      const auto& p = *m.pid;
      if (p.v != unit_ || p.v < 0) throw InvalidArgument("PID loop: the relay must act on v alone (c = B = e_v)");
      // σ, φ and v are overwritten by Algorithm 1's update, a declared dwell
      // timer is advanced inline; only the other components (logic
      // variables, undeclared timers) need the smooth flow.
      if (p.timer >= 0 &&
          (p.timer == p.sigma || p.timer == p.phi || p.timer == p.v || p.timer >= n() || !(p.timer_delta > 0.0))) {
        throw InvalidArgument("PID loop: the dwell timer must be a component other than sigma, phi, v, with delta > 0");
      }
      timer_ = p.timer;
      timer_delta_ = p.timer_delta;
      other_.resize(n_);
      for (int i = 0; i < n(); ++i) {
        if (i != p.sigma && i != p.phi && i != p.v && i != p.timer) other_[others_++] = i;
      }
      pid_needs_flow_ = others_ > 0;
      has_psi_ = static_cast<bool>(p.psi);
      prepare_physical();
    }
    // The variant decided once: step() is one switch on kind_. "standard":
    // the PID steps in the catalogue's layout σ, φ, v = x[0], x[1], x[2]
    // and setpoint r = +0, with the indices and r as constants (y − (+0) is
    // y for every y, so the compiler drops those subtractions; same doubles).
    const bool standard = m.pid && m.pid->sigma == 0 && m.pid->phi == 1 && m.pid->v == 2 && o.setpoint == 0.0 &&
                          !std::signbit(o.setpoint);
    switch (o.variant) {
      case MoreauVariant::theta:
        kind_ = Kind::theta;
        break;
      case MoreauVariant::algorithm1:
        kind_ = standard ? Kind::algorithm1_standard : Kind::algorithm1;
        break;
      case MoreauVariant::prox:
        kind_ = !m.pid ? Kind::prox : standard ? Kind::prox_pid_standard : Kind::prox_pid;
        break;
    }
  }

  // One step from x into x_next; returns the multiplier λ.
  double step(const double* x, double* x_next, long& fp_iterations) {
    switch (kind_) {
      case Kind::theta:
        return step_theta(x, x_next);
      case Kind::algorithm1:
        return step_physical<true, false>(x, x_next, fp_iterations);
      case Kind::algorithm1_standard:
        return step_physical<true, true>(x, x_next, fp_iterations);
      case Kind::prox_pid:
        return step_physical<false, false>(x, x_next, fp_iterations);
      case Kind::prox_pid_standard:
        return step_physical<false, true>(x, x_next, fp_iterations);
      case Kind::prox:
        return step_prox(x, x_next);
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  // Line 1 of Algorithm 1 sets s_A[0] = s_A[1] = s_0, so line 5 at k = 1
  // advances x_c by Δt (s_0 − r) before the first velocity update; later
  // steps carry the running sum in φ. Call once, at the initial state.
  void start() { first_step_ = true; }
  // Takes over a run after its first step (the shortened last step's
  // stepper, moreau_loop.hpp): the running sum is then in the state's φ.
  void continue_run() { first_step_ = false; }

 private:
  int n() const {
    if constexpr (N == Eigen::Dynamic) {
      return n_;
    } else {
      return N;
    }
  }

  double step_prox(const double* x, double* xn) {
    const double h = o_.h;
    m_.smooth_flow(m_.context, x, f_.data());
    double cw = 0.0;
    for (int i = 0; i < n(); ++i) {
      w_[i] = x[i] + h * f_[i];
      cw += c_[i] * w_[i];
    }
    const double s = relay_sign(cw, h * m_.F * cB_);
    for (int i = 0; i < n(); ++i) xn[i] = w_[i] - h * m_.F * B_[i] * s;
    if (unit_ >= 0 && std::abs(s) < 1.0) xn[unit_] = 0.0;  // stick: exactly on the relay surface
    return -m_.F * s;
  }

  // Algorithm 1 (fixed_point) and its closed-form limit, in the physical
  // coordinates (s, v, x_c) of (5)-(6) with un-normalized gains (14). The
  // constants (k̄ = m k, Δt/m, ...) are the products the formulas name,
  // formed once in prepare_physical() (the same doubles as formed per step).
  // Not inlined into the loop: inlined (GCC 12, -O3) the same code ran ~40%
  // slower on pid-coulomb prox (4.4 ms against 3.2 ms for 2e5 steps)
  // although it executed fewer instructions.
  template <bool fixed_point, bool standard>
  [[gnu::noinline]] double step_physical(const double* x, double* xn, long& fp_iterations) {
    const Physical& c = phys_;
    const double r = standard ? 0.0 : c.r;
    // The component indices: constants in the standard layout.
    const int i_sigma = standard ? 0 : c.sigma, i_phi = standard ? 1 : c.phi, i_v = standard ? 2 : c.v;
    // Inverse of (16): s − r = −σ/k_i, x_c = ((k_p/k_i) σ − φ)/k_i. The φ of a
    // sample holds x_c[k] of line 5 (the running sum through that sample).
    const double sA = r - over_ki(x[i_sigma]);
    const double vA = x[i_v];
    double xc = over_ki(c.kp_ki * x[i_sigma] - x[i_phi]);
    if (first_step_) {
      xc += c.half_dt * ((sA - r) + (sA - r));  // line 5 at k = 1, s_A[0] = s_A[1] = s_0
      first_step_ = false;
    }
    const double hv = has_psi_ ? c.m * m_.pid->psi(vA) : 0.0;  // h(v) = ψ̄(v) − ᾱ_v v; ᾱ_v is folded into k_d (7)
    const double free_v = vA + c.dt_m * (hv - c.kp_bar * (sA - r) - c.kd_bar * vA - c.ki_bar * xc);  // line 9, λ = 0
    double lambda = 0.0;
    if constexpr (fixed_point) {
      lambda = fixed_point_multiplier(free_v, fp_iterations);
    } else {
      // The fixed point's limit: v_E = w + (Δt/m) λ with λ ∈ −F̄_s Sign(v_E).
      lambda = -c.Fs_bar * relay_sign(free_v, c.dt_m * c.Fs_bar);
    }
    // λ strictly inside [−F̄_s, F̄_s] is a stick: (13) then forces v_E = 0, the
    // limit of the iterates (whose residue is of the order of the tolerance).
    const double vE = std::abs(lambda) < c.Fs_bar ? 0.0 : free_v + c.dt_m * lambda;  // line 14
    const double sM = sA + c.half_dt * vA;                                           // line 4
    const double sE = sM + c.half_dt * vE;                                           // line 15
    // Line 5 of the next step needs only s_A[k] and s_A[k+1] = s_E[k]: the
    // running sum through the end of this step, stored in φ.
    const double xc_next = xc + c.half_dt * ((sA - r) + (sE - r));
    if (timer_ >= 0) {  // τ' = 1 − dz₁(τ/δ), explicit Euler (models::timer_rate, operation for operation)
      const double rate = 1.0 - std::max(0.0, x[timer_] / timer_delta_ - 1.0);
      xn[timer_] = x[timer_] + c.dt * rate;
    }
    if (pid_needs_flow_) {
      m_.smooth_flow(m_.context, x, f_.data());
      for (int k = 0; k < others_; ++k) {  // timers, logic variables: explicit Euler
        const int i = other_[k];
        xn[i] = x[i] + c.dt * f_[i];
      }
    }
    xn[i_sigma] = -c.ki * (sE - r);
    xn[i_phi] = -c.kp * (sE - r) - c.ki * xc_next;
    xn[i_v] = vE;
    // normalized multiplier: v' = ... + λ/m (m = 1 or any power of two: exact product)
    return c.m_power_of_two ? lambda * c.inv_m : lambda / c.m;
  }

  // y / k_i. When k_i is a power of two (Table 1: k_i = 4), 1/k_i is exact
  // and y · (1/k_i) is the same double as y / k_i (both are the correctly
  // rounded value of the same real number): a multiplication instead of a
  // division on the step's critical path, as a compiler does for a constant.
  double over_ki(double y) const { return phys_.ki_power_of_two ? y * phys_.inv_ki : y / phys_.ki; }
  // Whether 1/a is a normal double exactly (a = ±2^k), so y / a == y · (1/a).
  static bool exact_inverse(double a, double& inv) {
    int exponent = 0;
    const double mantissa = std::frexp(a, &exponent);
    inv = 1.0 / a;
    return std::isfinite(a) && std::abs(mantissa) == 0.5 && std::isfinite(inv) &&
           std::abs(inv) >= std::numeric_limits<double>::min();
  }

  // Lines 6-13 of Algorithm 1: λ̃[i] = min(max(−F̄_s, λ̃[i−1] − μ ṽ_E[i]), F̄_s).
  double fixed_point_multiplier(double free_v, long& fp_iterations) const {
    const Physical& c = phys_;
    double lam = 0.0;
    for (long i = 1;; ++i) {
      const double v_iter = free_v + c.dt_m * lam;
      const double next = std::min(std::max(-c.Fs_bar, lam - c.mu * v_iter), c.Fs_bar);
      const double err = std::abs(next - lam);
      lam = next;
      ++fp_iterations;
      if (err < o_.fixed_point_tolerance) break;
      if (i >= o_.max_fixed_point_iterations) not_converged(o_.max_fixed_point_iterations);
    }
    return lam;
  }

  [[noreturn, gnu::cold, gnu::noinline]] static void not_converged(long iterations) {
    throw FixedPointNotConverged("Algorithm 1 fixed point did not converge in max_fixed_point_iterations = " +
                                 std::to_string(iterations) + " (reduce mu)");
  }

  // The constants of step_physical, each formed as the formula writes it.
  struct Physical {
    double dt = 0, m = 1, r = 0, kp = 0, ki = 1, kd = 0;
    double kp_bar = 0, ki_bar = 0, kd_bar = 0, Fs_bar = 0;
    double dt_m = 0, half_dt = 0, kp_ki = 0, mu = 0;
    double inv_ki = 0, inv_m = 0;  // 1 / k_i, 1 / m, used only when exact
    bool ki_power_of_two = false, m_power_of_two = false;
    int sigma = 0, phi = 1, v = 2;
  };

  void prepare_physical() {
    const auto& p = *m_.pid;
    Physical& c = phys_;
    c.dt = o_.h;
    c.m = p.m;
    c.r = o_.setpoint;
    c.kp = p.kp;
    c.ki = p.ki;
    c.ki_power_of_two = exact_inverse(p.ki, c.inv_ki);
    c.m_power_of_two = exact_inverse(p.m, c.inv_m);
    c.kd = p.kd;
    c.kp_bar = p.m * p.kp;
    c.ki_bar = p.m * p.ki;
    c.kd_bar = p.m * p.kd;
    c.Fs_bar = p.m * p.Fs;
    c.dt_m = o_.h / p.m;
    c.half_dt = 0.5 * o_.h;
    c.kp_ki = p.kp / p.ki;
    c.mu = o_.mu > 0.0 ? o_.mu : p.m / (2.0 * o_.h);  // 0 selects μ = m / (2 Δt)
    c.sigma = p.sigma;
    c.phi = p.phi;
    c.v = p.v;
  }

  void prepare_theta() {
    if (m_.A.empty()) {
      throw InvalidArgument("variant theta needs the model's linear_part() (x' = A x + r(x) − B F Sign(cᵀx))");
    }
    if (!(o_.theta >= 0.5 && o_.theta <= 1.0)) {
      throw InvalidArgument("theta = " + std::to_string(o_.theta) + " is invalid: must be in [0.5, 1]");
    }
    // Once per run, in dynamic size on purpose: Eigen's fixed-size inverse()
    // of a 3×3 or 4×4 is a cofactor formula, which rounds M differently from
    // the partial-pivot LU of the dynamic one; in stick phases (nothing
    // contracts) that 1e-16 grows to 1e-11 over 2e5 steps.
    const Eigen::MatrixXd A =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(m_.A.data(), n_, n_);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n_, n_);
    const Eigen::MatrixXd M = (I - o_.h * o_.theta * A).inverse();
    const Eigen::VectorXd B = B_, c = c_;
    const Eigen::VectorXd MB = M * B;
    const Eigen::VectorXd cM = (c.transpose() * M).transpose();
    A_ = A;
    M_ = M;
    MB_ = MB;
    cM_ = cM;
    cMB_ = c.dot(MB);
    if (!(cMB_ > 0.0)) throw InvalidArgument("theta variant: cᵀ(I − hθA)⁻¹B must be > 0");
    rhs_.resize(n_);
    Ax_.resize(n_);
    h_explicit_ = o_.h * (1.0 - o_.theta);  // the explicit weight h (1 − θ) of A x
    linear_ = m_.linear;
  }

  // y = M q, summed over columns in order (the dynamic GEMV's order).
  // y never aliases M or q (restrict: the sums stay in registers).
  static void multiply(const MatN& M, const double* __restrict q, double* __restrict y, int n) {
    for (int i = 0; i < n; ++i) y[i] = M(i, 0) * q[0];
    for (int j = 1; j < n; ++j) {
      for (int i = 0; i < n; ++i) y[i] += M(i, j) * q[j];
    }
  }

  double step_theta(const double* x, double* xn) {
    const double h = o_.h;
    multiply(A_, x, Ax_.data(), n());
    if (linear_) {
      // f = A x (the model says so): r = f − A x would be exactly ±0, and
      // adding it changes at most the sign of a zero.
      for (int i = 0; i < n(); ++i) rhs_[i] = x[i] + h_explicit_ * Ax_[i];
    } else {
      // r(x) = f(x) − A x is explicit; A splits θ (implicit) / 1 − θ (explicit).
      m_.smooth_flow(m_.context, x, f_.data());
      for (int i = 0; i < n(); ++i) rhs_[i] = x[i] + h_explicit_ * Ax_[i] + h * (f_[i] - Ax_[i]);
    }
    multiply(M_, rhs_.data(), xn, n());
    double w = cM_[0] * rhs_[0];
    for (int i = 1; i < n(); ++i) w += cM_[i] * rhs_[i];
    const double s = relay_sign(w, h * m_.F * cMB_);
    const double push = (h * m_.F * s);
    for (int i = 0; i < n(); ++i) xn[i] -= push * MB_[i];
    if (unit_ >= 0 && std::abs(s) < 1.0) xn[unit_] = 0.0;
    return -m_.F * s;
  }

  const ErasedRelayModel& m_;
  const MoreauOptions& o_;
  const int n_;
  int unit_ = -1;
  double cB_ = 0.0;
  enum class Kind { theta, algorithm1, algorithm1_standard, prox_pid, prox_pid_standard, prox };
  Kind kind_ = Kind::prox;
  bool pid_needs_flow_ = true, has_psi_ = false;
  int timer_ = -1;  // a declared dwell timer (PidLoopCoordinates::timer)
  double timer_delta_ = 0.0;
  VecN f_, w_, B_, c_;
  bool first_step_ = true;
  Physical phys_;
  Eigen::Matrix<int, N, 1> other_;  // the components other than σ, φ, v (first others_ entries)
  int others_ = 0;
  MatN A_, M_;
  VecN MB_, cM_, rhs_, Ax_;
  double cMB_ = 0.0;
  double h_explicit_ = 0.0;
  bool linear_ = false;  // f = A x: no r term
};

}  // namespace hybrid::detail
