#pragma once
// The PID-controlled mass with friction of the paper, in the coordinates
// x = (σ, φ, v) of (16):
//
//   x' ∈ A x + b₀ Ψ(v),  Ψ(v) = −F_s Sign(v) + ψ(v)                    (17), (6b)
//   A = [[0, 0, −k_i], [1, 0, −k_p], [0, 1, −k_d]],  b₀ = (0, 0, 1)
//
// with ψ ≡ 0 (Coulomb, Assumption 1) or the Stribeck curve (15). Parameters
// are the normalized ones of (7); Table 1 gives the defaults.
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "hybrid/errors.hpp"
#include "hybrid/relay_model.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::models {

struct FrictionPidParameters {
  double kp = 3.0, ki = 4.0, kd = 6.4;  // Table 1 (normalized, k_d includes viscous friction)
  double Fs = 1.0;                      // static friction
  // Stribeck curve (15). Table 1's L2 = 13.1 makes ψ jump by ~2.8e-5 at
  // |v| = eps_v (docs/paper_notes.md); continuous_L2() is the value that makes it
  // continuous (Assumption 2 asks for a Lipschitz ψ).
  double L2 = 13.1, eps_v = 1e-3, Finf = 1.0 / 3.0, kappa = 20.0;
  double alpha = 1.0;   // Coulomb reset factor of (30b): φ⁺ = −α φ
  double delta = 0.01;  // dwell time of the timer regularization (the paper states none)
  double m = 1.0;       // mass (only Algorithm 1's physical coordinates use it)

  double continuous_L2() const { return kappa * (Fs - Finf) / (1.0 + kappa * eps_v); }
  bool operator==(const FrictionPidParameters&) const = default;

  // Throws InvalidArgument naming the inequality that fails (Assumption 1:
  // A Hurwitz ⇔ k_p > 0, k_i > 0, k_p k_d > k_i).
  void validate() const {
    auto fail = [](const std::string& what) { throw InvalidArgument(what); };
    auto num = [](double v) { return std::to_string(v); };
    for (auto [name, v] : {std::pair{"kp", kp},
                           {"ki", ki},
                           {"kd", kd},
                           {"Fs", Fs},
                           {"L2", L2},
                           {"eps_v", eps_v},
                           {"Finf", Finf},
                           {"kappa", kappa},
                           {"alpha", alpha},
                           {"delta", delta},
                           {"m", m}}) {
      if (!std::isfinite(v)) fail(std::string(name) + " = " + num(v) + " is not finite");
    }
    if (!(kp > 0.0)) fail("gains violate the Hurwitz condition: kp > 0 fails (kp = " + num(kp) + ")");
    if (!(ki > 0.0)) fail("gains violate the Hurwitz condition: ki > 0 fails (ki = " + num(ki) + ")");
    if (!(kp * kd > ki)) {
      fail("gains violate the Hurwitz condition: kp kd > ki fails (kp kd = " + num(kp * kd) + ", ki = " + num(ki) +
           ")");
    }
    if (!(Fs > 0.0)) fail("Fs = " + num(Fs) + " is invalid: must be > 0");
    if (!(m > 0.0)) fail("m = " + num(m) + " is invalid: must be > 0");
    if (!(delta > 0.0)) fail("delta = " + num(delta) + " is invalid: must be > 0");
    if (!(alpha >= 0.0 && alpha <= 1.0)) fail("alpha = " + num(alpha) + " is invalid: must be in [0, 1]");
    if (!(eps_v > 0.0)) fail("eps_v = " + num(eps_v) + " is invalid: must be > 0");
    if (!(kappa > 0.0)) fail("kappa = " + num(kappa) + " is invalid: must be > 0");
    if (!(Finf >= 0.0 && Finf <= Fs)) fail("Finf = " + num(Finf) + " is invalid: must be in [0, Fs]");
    if (!(L2 >= 0.0)) fail("L2 = " + num(L2) + " is invalid: must be >= 0");
  }

  // ψ of (15).
  double stribeck(double v) const {
    if (std::abs(v) <= eps_v) return L2 * v;
    return (Fs - Finf) * kappa * v / (1.0 + kappa * std::abs(v));
  }

  Eigen::Matrix3d A() const {
    Eigen::Matrix3d a;
    a << 0, 0, -ki, 1, 0, -kp, 0, 1, -kd;
    return a;
  }

  // (16) and its inverse, with z = (x_c, s − r, v) of (6).
  Vec<3> x_from_z(const Vec<3>& z) const { return {-ki * z[1], -kp * z[1] - ki * z[0], z[2]}; }
  Vec<3> z_from_x(const Vec<3>& x) const {
    const double e = -x[0] / ki;
    return {((kp / ki) * x[0] - x[1]) / ki, e, x[2]};
  }
  // Measurable states (31) (docs/paper_notes.md: z₁ = s, z₃ = x_c there), from the
  // position error e = s − r and x_c, with the un-normalized gains k̄ = m k:
  // σ_o = m σ = −k̄_i e, φ_o = m φ = −k̄_p e − k̄_i x_c.
  std::array<double, 2> measurable(double e, double xc) const { return {-m * ki * e, -m * kp * e - m * ki * xc}; }
};

// [min, max] of |ψ(v)| over v ∈ [lo, hi], rounded outward (paper_piecewise_affine.cpp).
std::pair<double, double> stribeck_magnitude_range(const FrictionPidParameters& p, double lo, double hi);

// |x|_A of (19): A = {σ = v = 0, |φ| ≤ F_s}.
inline double deadzone(double phi, double Fs) { return std::max(0.0, std::abs(phi) - Fs); }
inline double distance_to_attractor(double sigma, double phi, double v, double Fs) {
  const double dz = deadzone(phi, Fs);
  return std::sqrt(sigma * sigma + v * v + dz * dz);
}

// The common relay structure of all closed loops: B = c = e_v, F = F_s,
// f(x) = A x + b₀ ψ(v) on the (σ, φ, v) block.
template <int N>
struct FrictionLoopBase {
  static constexpr int dim = N;
  FrictionPidParameters p;
  bool stribeck = false;  // ψ of (15) (true) or ψ ≡ 0 (Coulomb)

  double psi(double v) const { return stribeck ? p.stribeck(v) : 0.0; }
  Vec<N> relay_input() const { return Vec<N>::Unit(2); }
  Vec<N> relay_output() const { return Vec<N>::Unit(2); }
  double relay_bound() const { return p.Fs; }
  Eigen::Matrix<double, N, N> linear_part() const {
    Eigen::Matrix<double, N, N> a = Eigen::Matrix<double, N, N>::Zero();
    a.template topLeftCorner<3, 3>() = p.A();
    return a;
  }
  // f on the (σ, φ, v) block; derived models add their extra components.
  Vec<N> loop_flow(const Vec<N>& x) const {
    Vec<N> f = Vec<N>::Zero();
    f[0] = -p.ki * x[2];
    f[1] = x[0] - p.kp * x[2];
    f[2] = x[1] - p.kd * x[2] + psi(x[2]);
    return f;
  }
  PidLoopCoordinates pid_loop() const {
    PidLoopCoordinates c;
    c.m = p.m;
    c.kp = p.kp;
    c.ki = p.ki;
    c.kd = p.kd;
    c.Fs = p.Fs;
    if (stribeck) c.psi = [q = p](double v) { return q.stribeck(v); };
    return c;
  }
  void validate() const { p.validate(); }
};

}  // namespace hybrid::models
