// Plugin models whose certificate domains make C or D thin, for the sampled
// checks' projection onto the sets' thin parts (verification
// thin_parts_of), with no projector written for them:
//
// test-timer-halving: z' = −z, τ' = 1 on C = {τ ≤ T}; at D = {τ ≥ T}
//   z⁺ = gain·z, τ⁺ = 0. On the domain box τ ∈ [0, T], D is {τ = T}.
//   V = z²: ⟨∇V, f⟩ = −2z² ≤ 0 on C; V(g) − V = (gain² − 1) z² on D, ≤ 0
//   for |gain| ≤ 1 and > 0 (where z ≠ 0) for |gain| > 1. It declares its
//   piecewise-affine data and V's quadratic form, for `check --prove`, and
//   a certificate search for `certify`: p z² decays at rate z² for p ≥ 1/2
//   and does not grow at jumps iff gain² ≤ 1, so a certificate exists for
//   |gain| ≤ 1 and none for |gain| > 1.
// test-sliding-line: x' = −x, y' = −1 on C = {y = 0} ∪ {x ≥ 1} (an
//   equality: thin whatever the box), no jumps. V = x²: −2x² ≤ 0 on C.
#include "hybrid/models/plugin.hpp"

namespace {

struct TimerHalving {
  static constexpr int dim = 2;
  enum { z, tau };
  static constexpr std::array<std::string_view, dim> components{"z", "tau"};
  double T = 1.0, gain = 0.5;
  hybrid::Vec<2> flow(const hybrid::Vec<2>& x) const { return {-x[z], 1.0}; }
  hybrid::Vec<2> jump(const hybrid::Vec<2>& x) const { return {gain * x[z], 0.0}; }
  hybrid::Set<2> flow_set() const { return hybrid::at_most<dim>(tau, T); }
  hybrid::Set<2> jump_set() const { return hybrid::at_least<dim>(tau, T); }
  // For `check --prove`: one affine flow on C, one affine jump on D.
  std::optional<hybrid::PiecewiseAffine> piecewise_affine() const {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2), R = Eigen::MatrixXd::Zero(2, 2);
    A(z, z) = -1.0;
    R(z, z) = gain;
    hybrid::PiecewiseAffine data{2,
                                 {{"C", hybrid::Region(2).at_most(tau, T), A, Eigen::Vector2d(0.0, 1.0)}},
                                 {{"D", hybrid::Region(2).at_least(tau, T), R, Eigen::Vector2d::Zero()}},
                                 {}};
    // certify: V = p z² + r z + s with ⟨∇V, f⟩ ≤ −z², V(0) = 0, on τ ∈ [0, T].
    hybrid::QuadraticForm decay = hybrid::QuadraticForm::zero(2);
    decay.H(z, z) = 1.0;
    data.search = hybrid::CertificateSearch{{z}, {{"all", hybrid::Region(2)}}, decay, {-2.0, 0.0}, {2.0, T}, {}};
    data.search->attractor.emplace_back("z = 0", hybrid::Region(2).equal(z, 0.0));
    return data;
  }
};

struct SlidingLine {
  static constexpr int dim = 2;
  static constexpr std::array<std::string_view, dim> components{"x", "y"};
  hybrid::Vec<2> flow(const hybrid::Vec<2>& x) const { return {-x[0], -1.0}; }
  hybrid::Vec<2> jump(const hybrid::Vec<2>& x) const { return x; }
  hybrid::Set<2> flow_set() const { return hybrid::equal_to<dim>(1, 0.0) || hybrid::at_least<dim>(0, 1.0); }
  hybrid::Set<2> jump_set() const { return hybrid::nowhere(); }
};

struct FirstSquared {  // V = x_0²
  static constexpr int dim = 2;
  double value(const hybrid::Vec<2>& x) const { return x[0] * x[0]; }
  hybrid::Vec<2> gradient(const hybrid::Vec<2>& x) const { return {2.0 * x[0], 0.0}; }
  hybrid::PiecewiseQuadratic quadratic_pieces() const {
    hybrid::QuadraticForm f = hybrid::QuadraticForm::zero(2);
    f.H(0, 0) = 1.0;
    return {2, {{"all", hybrid::Region(2), f}}};
  }
};

}  // namespace

HYBRID_PLUGIN(registrar) {
  registrar.add_model<TimerHalving>(
      "test-timer-halving", "z' = -z, tau' = 1; at tau >= T: z+ = gain z, tau+ = 0",
      {{"T", &TimerHalving::T, "dwell time"}, {"gain", &TimerHalving::gain, "z+ = gain z"}}, {1.0, 0.0});
  registrar.add_certificate<TimerHalving>("Vtimer", {"test-timer-halving"}, {.lo = {-2.0, 0.0}, .hi = {2.0, 1.0}},
                                          [](const TimerHalving&) { return FirstSquared{}; });
  registrar.add_model<SlidingLine>("test-sliding-line", "x' = -x, y' = -1 on C = {y = 0} u {x >= 1}", {}, {2.0, 0.0});
  registrar.add_certificate<SlidingLine>("Vline", {"test-sliding-line"}, {.lo = {-2.0, -2.0}, .hi = {2.0, 2.0}},
                                         [](const SlidingLine&) { return FirstSquared{}; });
}
