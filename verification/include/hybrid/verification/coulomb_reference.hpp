#pragma once
// Semi-analytic reference solution of the PID-controlled mass with Coulomb
// friction, (17) of the paper with ψ ≡ 0, in the coordinates x = (σ, φ, v)
// of (16) (normalized gains, see docs/paper_notes.md "Coordinates and data"):
//
//   x' ∈ A x + b0 (−F_s Sign(v)),  A = [[0, 0, −k_i], [1, 0, −k_p], [0, 1, −k_d]],
//   b0 = (0, 0, 1),  Sign(0) = [−1, 1].
//
// It is the yardstick for time-stepping solvers, so it uses no time-stepping
// at all: the solution is a sequence of phases, each solved in closed form.
//  - slip with q = sign v ∈ {±1}: the affine ODE x' = A x − b0 q F_s, so
//    x(t) = x* + e^{A t}(x(0) − x*) with x* = (0, q F_s, 0) (A x* = b0 q F_s);
//    it ends at the first t > 0 with v(t) = 0, located by a grid scan of the
//    closed form followed by bisection to adjacent doubles.
//  - stick (v ≡ 0, |φ| ≤ F_s, friction −φ): σ constant, φ' = σ, an exact ramp
//    that ends when |φ| reaches F_s with σ pushing outward.
// At v = 0 the next phase is chosen as in (20) and (22): slip towards q if
// x ∈ S_q (q φ > F_s, or q φ = F_s with q σ > 0), stick otherwise; a slip that
// ends with |φ| > F_s therefore reverses without sticking.
//
// Time is global: phases tile [0, t_end] without gaps, phase k + 1 begins
// where phase k ends, and its x_begin is the end state of phase k (with
// v set to exactly 0 where the phase boundary is a zero of v).
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace hybrid::verification {

// Normalized gains of (7) and static friction level; defaults are Table 1.
struct CoulombPidGains {
  double kp = 3.0;
  double ki = 4.0;
  double kd = 6.4;
  double Fs = 1.0;
  // Assumption 1 (A Hurwitz) and F_s > 0. Throws hybrid::InvalidArgument
  // whose message names the failing inequality: "kp > 0", "ki > 0",
  // "kp kd > ki" or "Fs > 0" (also for NaN values).
  void validate() const;
  // The matrix A of (17).
  Eigen::Matrix3d A() const;
};

enum class FrictionPhase { slip_positive, slip_negative, stick };

struct ReferencePhase {
  FrictionPhase kind;
  double t_begin;
  double t_end;
  Eigen::Vector3d x_begin;  // state at t_begin
};

class CoulombPidReference {
 public:
  // Computes all phases on [0, t_end]. Throws hybrid::InvalidArgument on bad
  // gains, a non-finite x0, or t_end not finite and ≥ 0; throws
  // std::runtime_error if more than max_phases phases would be needed.
  CoulombPidReference(const CoulombPidGains& gains, const Eigen::Vector3d& x0, double t_end);

  static constexpr std::size_t max_phases = 1'000'000;

  const std::vector<ReferencePhase>& phases() const { return phases_; }
  const CoulombPidGains& gains() const { return gains_; }
  double t_end() const { return t_end_; }

  // Index of the phase containing t: the last phase with t_begin ≤ t (so at
  // a boundary the later phase; t = t_end gives the last phase). Throws
  // hybrid::InvalidArgument outside [0, t_end].
  std::size_t phase_index_at(double t) const;

  // The exact closed form of the phase containing t.
  Eigen::Vector3d state_at(double t) const;

  // The closed form of phase k at global time t ∈ [t_begin, t_end] of that
  // phase: its one-sided value at a boundary, e.g. the end of a slip before v
  // is set to 0 (for continuity checks). Throws hybrid::InvalidArgument if k
  // or t is out of range.
  Eigen::Vector3d state_in_phase(std::size_t k, double t) const;

  // In stick, the friction force λ ∈ −F_s Sign(0) = [−F_s, F_s] that keeps
  // v' = φ − k_d v + λ = 0, i.e. λ = −φ(t). NaN in slip (the force is −q F_s
  // there, but it is not a multiplier). Same phase convention as state_at.
  double stick_multiplier_at(double t) const;

  // Number of phase changes in [0, t_end] (phases().size() − 1): the end of
  // the window is not a switch.
  std::size_t switch_count() const { return phases_.size() - 1; }

 private:
  CoulombPidGains gains_;
  double t_end_;
  Eigen::Matrix3d A_;
  double scan_step_;
  std::vector<ReferencePhase> phases_;

  // Closed form of a phase at local time tau ≥ 0 from its x_begin.
  Eigen::Vector3d evaluate(const ReferencePhase& p, double tau) const;
  // Duration of a slip phase (q = ±1) from x_begin, at most `horizon`.
  // Returns `horizon` if v has no zero in (0, horizon].
  double slip_duration(const Eigen::Vector3d& x0, int q, double horizon) const;
};

// Quantities of Section 4 used to check the reference (and other solvers).
// |x|_A² of (19): σ² + v² + dz_{F_s}(φ)².
double coulomb_distance_sq(const CoulombPidGains& g, const Eigen::Vector3d& x);
// V of (25a) with M = [[k_d/k_i, −1], [−1, k_p]] (docs/paper_notes.md reading of the
// transpose typo); the min over f ∈ F_s Sign(v) is (φ − F_s sign v)² for
// v ≠ 0 and dz_{F_s}(φ)² for v = 0 (exactly 0 only).
double coulomb_lyapunov_V(const CoulombPidGains& g, const Eigen::Vector3d& x);

}  // namespace hybrid::verification
