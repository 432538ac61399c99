#include "hybrid/solvers/moreau_solver.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybrid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The exact implicit relay step: y₊ = w − a s with s ∈ Sign(y₊), a > 0,
// has the unique solution s = sat(w / a) (prox of a|·|). Returns s.
double relay_sign(double w, double a) {
  if (std::abs(w) <= a) return w / a;
  return w > 0.0 ? 1.0 : -1.0;
}

// Index i when c = e_i (then a stick can set x₊[i] = 0 exactly), else -1.
int unit_component(const std::vector<double>& c) {
  int idx = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i] == 0.0) continue;
    if (c[i] != 1.0 || idx >= 0) return -1;
    idx = static_cast<int>(i);
  }
  return idx;
}

class MoreauStepper {
 public:
  MoreauStepper(const ErasedRelayModel& m, const MoreauOptions& o) : m_(m), o_(o), n_(m.dim) {
    f_.resize(n_);
    w_.resize(n_);
    unit_ = unit_component(m.c);
    cB_ = 0.0;
    for (int i = 0; i < n_; ++i) cB_ += m.c[i] * m.B[i];
    if (!(cB_ > 0.0)) throw InvalidArgument("relay model: cᵀB must be > 0 (got " + std::to_string(cB_) + ")");
    if (o.variant == MoreauVariant::theta) prepare_theta();
    if (o.variant == MoreauVariant::algorithm1 && !m.pid) {
      throw InvalidArgument("variant algorithm1 needs a PID loop in physical coordinates (the paper's closed loops); "
                            "use prox or theta for this model");
    }
    if (m.pid) {
      const auto& p = *m.pid;
      if (p.v != unit_ || p.v < 0) throw InvalidArgument("PID loop: the relay must act on v alone (c = B = e_v)");
    }
  }

  // One step from x (time t) into x_next; returns the multiplier λ.
  double step(const double* x, double* x_next, long& fp_iterations) {
    switch (o_.variant) {
      case MoreauVariant::theta: return step_theta(x, x_next);
      case MoreauVariant::algorithm1: return step_physical(x, x_next, true, fp_iterations);
      case MoreauVariant::prox: return m_.pid ? step_physical(x, x_next, false, fp_iterations) : step_prox(x, x_next);
    }
    return kNaN;
  }

  // Line 1 of Algorithm 1 sets s_A[0] = s_A[1] = s_0, so line 5 at k = 1
  // advances x_c by Δt (s_0 − r) before the first velocity update; later
  // steps carry the running sum in φ. Call once, at the initial state.
  void start() { first_step_ = true; }

 private:
  double position(double sigma) const { return o_.setpoint - sigma / m_.pid->ki; }  // s = r − σ/k_i

  double step_prox(const double* x, double* xn) {
    const double h = o_.h;
    m_.smooth_flow(m_.context, x, f_.data());
    double cw = 0.0;
    for (int i = 0; i < n_; ++i) {
      w_[i] = x[i] + h * f_[i];
      cw += m_.c[i] * w_[i];
    }
    const double s = relay_sign(cw, h * m_.F * cB_);
    for (int i = 0; i < n_; ++i) xn[i] = w_[i] - h * m_.F * m_.B[i] * s;
    if (unit_ >= 0 && std::abs(s) < 1.0) xn[unit_] = 0.0;  // stick: exactly on the relay surface
    return -m_.F * s;
  }

  // Algorithm 1 (fixed_point) and its closed-form limit, in the physical
  // coordinates (s, v, x_c) of (5)-(6) with un-normalized gains (14).
  double step_physical(const double* x, double* xn, bool fixed_point, long& fp_iterations) {
    const auto& p = *m_.pid;
    const double dt = o_.h, m = p.m, r = o_.setpoint;
    const double kp_bar = m * p.kp, ki_bar = m * p.ki, kd_bar = m * p.kd, Fs_bar = m * p.Fs;
    // Inverse of (16): s − r = −σ/k_i, x_c = ((k_p/k_i) σ − φ)/k_i. The φ of a
    // sample holds x_c[k] of line 5 (the running sum through that sample).
    const double sA = position(x[p.sigma]);
    const double vA = x[p.v];
    double xc = ((p.kp / p.ki) * x[p.sigma] - x[p.phi]) / p.ki;
    if (first_step_) {
      xc += 0.5 * dt * ((sA - r) + (sA - r));  // line 5 at k = 1, s_A[0] = s_A[1] = s_0
      first_step_ = false;
    }
    const double hv = p.psi ? m * p.psi(vA) : 0.0;  // h(v) = ψ̄(v) − ᾱ_v v; ᾱ_v is folded into k_d (7)
    const double free_v = vA + dt / m * (hv - kp_bar * (sA - r) - kd_bar * vA - ki_bar * xc);  // line 9, λ = 0
    double lambda = 0.0;
    if (fixed_point) {
      // Lines 6-13: λ̃[i] = min(max(−F̄_s, λ̃[i−1] − μ ṽ_E[i]), F̄_s).
      const double mu = o_.mu > 0.0 ? o_.mu : m / (2.0 * dt);
      double lam = 0.0;
      for (long i = 1;; ++i) {
        const double v_iter = free_v + dt / m * lam;
        const double next = std::min(std::max(-Fs_bar, lam - mu * v_iter), Fs_bar);
        const double err = std::abs(next - lam);
        lam = next;
        ++fp_iterations;
        if (err < o_.fixed_point_tolerance) break;
        if (i >= o_.max_fixed_point_iterations) {
          throw InvalidArgument("Algorithm 1 fixed point did not converge in max_fixed_point_iterations = " +
                                std::to_string(o_.max_fixed_point_iterations) + " (reduce mu)");
        }
      }
      lambda = lam;
    } else {
      // The fixed point's limit: v_E = w + (Δt/m) λ with λ ∈ −F̄_s Sign(v_E).
      lambda = -Fs_bar * relay_sign(free_v, dt / m * Fs_bar);
    }
    // λ strictly inside [−F̄_s, F̄_s] is a stick: (13) then forces v_E = 0, the
    // limit of the iterates (whose residue is of the order of the tolerance).
    const double vE = std::abs(lambda) < Fs_bar ? 0.0 : free_v + dt / m * lambda;  // line 14
    const double sM = sA + 0.5 * dt * vA;   // line 4
    const double sE = sM + 0.5 * dt * vE;   // line 15
    // Line 5 of the next step needs only s_A[k] and s_A[k+1] = s_E[k]: the
    // running sum through the end of this step, stored in φ.
    const double xc_next = xc + 0.5 * dt * ((sA - r) + (sE - r));
    m_.smooth_flow(m_.context, x, f_.data());
    for (int i = 0; i < n_; ++i) xn[i] = x[i] + dt * f_[i];  // timers, logic variables: explicit Euler
    xn[p.sigma] = -p.ki * (sE - r);
    xn[p.phi] = -p.kp * (sE - r) - p.ki * xc_next;
    xn[p.v] = vE;
    return lambda / m;  // normalized multiplier: v' = ... + λ/m
  }

  void prepare_theta() {
    if (m_.A.empty()) {
      throw InvalidArgument("variant theta needs the model's linear_part() (x' = A x + r(x) − B F Sign(cᵀx))");
    }
    if (!(o_.theta >= 0.5 && o_.theta <= 1.0)) {
      throw InvalidArgument("theta = " + std::to_string(o_.theta) + " is invalid: must be in [0.5, 1]");
    }
    A_ = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(m_.A.data(), n_, n_);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n_, n_);
    const Eigen::MatrixXd Minv = (I - o_.h * o_.theta * A_).inverse();
    M_ = Minv;
    const Eigen::Map<const Eigen::VectorXd> B(m_.B.data(), n_), c(m_.c.data(), n_);
    MB_ = M_ * B;
    cM_ = (c.transpose() * M_).transpose();
    cMB_ = c.dot(MB_);
    if (!(cMB_ > 0.0)) throw InvalidArgument("theta variant: cᵀ(I − hθA)⁻¹B must be > 0");
    rhs_.resize(n_);
    Ax_.resize(n_);
  }

  double step_theta(const double* x, double* xn) {
    const double h = o_.h, th = o_.theta;
    const Eigen::Map<const Eigen::VectorXd> X(x, n_);
    m_.smooth_flow(m_.context, x, f_.data());
    const Eigen::Map<const Eigen::VectorXd> f(f_.data(), n_);
    Ax_.noalias() = A_ * X;
    // r(x) = f(x) − A x is explicit; A splits θ (implicit) / 1 − θ (explicit).
    rhs_ = X + h * (1.0 - th) * Ax_ + h * (f - Ax_);
    Eigen::Map<Eigen::VectorXd> out(xn, n_);
    out.noalias() = M_ * rhs_;
    const double w = cM_.dot(rhs_);
    const double s = relay_sign(w, h * m_.F * cMB_);
    out -= (h * m_.F * s) * MB_;
    if (unit_ >= 0 && std::abs(s) < 1.0) xn[unit_] = 0.0;
    return -m_.F * s;
  }

  const ErasedRelayModel& m_;
  const MoreauOptions& o_;
  const int n_;
  int unit_ = -1;
  double cB_ = 0.0;
  std::vector<double> f_, w_;
  bool first_step_ = true;
  Eigen::MatrixXd A_, M_;
  Eigen::VectorXd MB_, cM_, rhs_, Ax_;
  double cMB_ = 0.0;
};

}  // namespace

std::string_view to_string(MoreauVariant v) {
  switch (v) {
    case MoreauVariant::algorithm1: return "algorithm1";
    case MoreauVariant::prox: return "prox";
    case MoreauVariant::theta: return "theta";
  }
  return "unknown";
}

MoreauVariant moreau_variant_from_string(std::string_view name) {
  for (auto v : {MoreauVariant::algorithm1, MoreauVariant::prox, MoreauVariant::theta}) {
    if (to_string(v) == name) return v;
  }
  throw InvalidArgument("unknown Moreau variant '" + std::string(name) + "' (known: algorithm1, prox, theta)");
}

void MoreauOptions::validate() const {
  auto bad = [](const char* field, double v, const char* req) {
    std::ostringstream os;
    os << field << " = " << v << " is invalid: " << req;
    throw InvalidArgument(os.str());
  };
  if (!(h > 0.0) || !std::isfinite(h)) bad("h", h, "must be a finite step size > 0");
  if (!(theta >= 0.5 && theta <= 1.0)) bad("theta", theta, "must be in [0.5, 1]");
  if (!(mu >= 0.0) || !std::isfinite(mu)) bad("mu", mu, "must be >= 0 (0: automatic)");
  if (!(fixed_point_tolerance > 0.0)) bad("fixed_point_tolerance", fixed_point_tolerance, "must be > 0");
  if (max_fixed_point_iterations <= 0) bad("max_fixed_point_iterations", static_cast<double>(max_fixed_point_iterations), "must be > 0");
  if (sample_every <= 0) bad("sample_every", static_cast<double>(sample_every), "must be >= 1");
  if (!(set_tolerance >= 0.0)) bad("set_tolerance", set_tolerance, "must be >= 0");
  if (zeno_jumps <= 0) bad("zeno_jumps", static_cast<double>(zeno_jumps), "must be > 0");
  if (!std::isfinite(setpoint)) bad("setpoint", setpoint, "must be finite");
}

MoreauResult simulate_moreau(const ErasedRelayModel& model, std::span<const double> x0, const Horizon& horizon,
                             const MoreauOptions& options) {
  options.validate();
  horizon.validate();
  if (!std::isfinite(horizon.t)) throw InvalidArgument("time-stepping needs a finite tspan end");
  const int n = model.dim;
  if (static_cast<int>(x0.size()) != n) {
    throw InvalidArgument("x0 has " + std::to_string(x0.size()) + " components but the model has dimension " +
                          std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x0[i])) {
      throw InvalidArgument("x0 component " + model.component_names[i] + " is not finite");
    }
  }
  MoreauStepper stepper(model, options);
  MoreauResult out;
  SimulationResult& r = out.simulation;
  r.arc = HybridArc(n, model.component_names);
  const double tol = options.set_tolerance;

  // N steps of exactly h; t_k = t0 + k h is computed, never accumulated.
  const double span = horizon.t - horizon.t0;
  long steps = static_cast<long>(std::ceil(span / options.h - 1e-9));
  if (steps < 1) steps = 1;
  const double reserve = std::min<double>(static_cast<double>(steps / options.sample_every) + 16.0, 5e7);
  r.arc.reserve(static_cast<std::size_t>(reserve));
  out.multiplier.reserve(static_cast<std::size_t>(reserve));

  std::vector<double> x(x0.begin(), x0.end()), xn(n), successors;
  successors.reserve(4 * static_cast<std::size_t>(n));
  long j = horizon.j0;
  r.arc.push_back(horizon.t0, j, x.data());
  out.multiplier.push_back(kNaN);
  bool stored = true;  // the current state is the arc's last sample
  double last_lambda = kNaN;
  stepper.start();
  r.cause = TerminationCause::t_reached;
  r.message = "reached the end of TSPAN";

  double t = horizon.t0;
  for (long k = 0;; ++k) {
    t = horizon.t0 + static_cast<double>(k) * options.h;
    // Remark 5: resets at the start of the step.
    long jumps_here = 0;
    bool ended = false;
    while (model.jump_set.contains(x.data(), tol)) {
      if (j >= horizon.j) {
        r.cause = TerminationCause::j_reached;
        r.message = "a jump was due at t = " + std::to_string(t) + " but j is the end of JSPAN";
        ended = true;
        break;
      }
      if (!stored) {
        r.arc.push_back(t, j, x.data());
        out.multiplier.push_back(last_lambda);
      }
      successors.clear();
      model.jump(model.context, x.data(), successors);
      if (successors.size() < static_cast<std::size_t>(n)) {
        r.cause = TerminationCause::left_C_and_D;
        r.message = "x is in D but the jump map returned no successor";
        ended = true;
        break;
      }
      EventRecord ev;
      ev.t = ev.bracket_lo = ev.bracket_hi = t;
      ev.j = j;
      ev.successor_count = static_cast<int>(successors.size() / n);
      ev.x_before = x;
      ev.x_after.assign(successors.begin(), successors.begin() + n);
      x = ev.x_after;
      r.events.push_back(std::move(ev));
      ++j;
      r.arc.push_back(t, j, x.data());
      out.multiplier.push_back(kNaN);
      stored = true;
      if (++jumps_here >= options.zeno_jumps) {
        r.cause = TerminationCause::zeno_suspected;
        r.message = std::to_string(jumps_here) + " jumps at t = " + std::to_string(t) + " without a step between";
        ended = true;
        break;
      }
    }
    if (ended) break;
    if (k >= steps) break;
    if (!model.flow_set.contains(x.data(), tol)) ++out.steps_outside_C;
    last_lambda = stepper.step(x.data(), xn.data(), out.fixed_point_iterations);
    ++r.stats.steps;
    bool finite = true;
    for (double v : xn) finite = finite && std::isfinite(v);
    if (!finite) {
      r.cause = TerminationCause::state_not_finite;
      r.message = "state not finite after the step at t = " + std::to_string(t);
      break;
    }
    x.swap(xn);
    const bool last = k + 1 >= steps;
    stored = false;
    if ((k + 1) % options.sample_every == 0 || last) {
      r.arc.push_back(horizon.t0 + static_cast<double>(k + 1) * options.h, j, x.data());
      out.multiplier.push_back(last_lambda);
      stored = true;
    }
  }
  if (!stored) {  // ended between two kept samples (j_reached, zeno, not finite)
    r.arc.push_back(t, j, x.data());
    out.multiplier.push_back(last_lambda);
  }
  r.stats.segments = static_cast<long>(r.events.size()) + 1;
  return out;
}

}  // namespace hybrid
