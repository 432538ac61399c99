// The paper's closed loops (pid_loops.hpp) in the catalogue: relay
// inclusions, time-stepped by Moreau, with the attractor distance |x|_A (19).
#include <string>

#include "builtin_models.hpp"
#include "hybrid/models/pid_loops.hpp"

namespace hybrid::models::builtin {

namespace {

// The parameters every friction closed loop takes (Table 1 names; a
// parameter a model does not use, such as alpha for pid-coulomb, is accepted
// and has no effect).
template <class M>
std::vector<ParamSpec<M>> friction_parameters() {
  using P = FrictionPidParameters;
  auto ref = [](double P::*member) {
    return std::function<double&(M&)>([member](M& m) -> double& { return m.p.*member; });
  };
  return {{"kp", ref(&P::kp), "proportional gain (normalized, > 0)"},
          {"ki", ref(&P::ki), "integral gain (normalized, > 0, kp kd > ki)"},
          {"kd", ref(&P::kd), "derivative gain (normalized, includes viscous friction)"},
          {"Fs", ref(&P::Fs), "static (Coulomb) friction level"},
          {"L2", ref(&P::L2), "Stribeck slope at zero velocity (15); 13.1 = Table 1, 13.0719 = continuous psi"},
          {"eps_v", ref(&P::eps_v), "half-width of the linear part of psi (15)"},
          {"Finf", ref(&P::Finf), "asymptotic friction level of (15)"},
          {"kappa", ref(&P::kappa), "shape parameter of (15)"},
          {"alpha", ref(&P::alpha), "reset factor of (30b): phi+ = -alpha phi, in [0, 1]"},
          {"delta", ref(&P::delta), "dwell time of the reset timer"},
          {"m", ref(&P::m), "mass (Algorithm 1's physical coordinates)"}};
}

template <class M>
plugin::ModelEntry& add_loop(plugin::Registrar& r, const char* name, const char* summary, bool stribeck,
                             std::vector<double> x0) {
  M model;
  model.stribeck = stribeck;
  return r.add_model<M>(
      name, summary, friction_parameters<M>(), std::move(x0), model,
      [](const M& m, std::span<const double> x) { return distance_to_attractor(x[0], x[1], x[2], m.p.Fs); });
}

const std::string kPid =
    "flow (17): x = (sigma, phi, v) of (16) (sigma: integral of the position error, phi: PID force, v: velocity),\n"
    "  x' in A x + b0 (-Fs Sign(v) + psi(v)),  A = [[0, 0, -ki], [1, 0, -kp], [0, 1, -kd]],  b0 = (0, 0, 1)\n";
const std::string kCoulomb =
    "friction: Coulomb, psi = 0 (Assumption 1); attractor A = {sigma = v = 0, |phi| <= Fs} (19)\n";
const std::string kStribeck =
    "friction: Stribeck, psi of (15) (linear with slope L2 for |v| <= eps_v, decaying to Finf - Fs at rate kappa)\n";
const std::string kTimer =
    "timer: tau' = 1 - dz1(tau/delta) (rate 1 up to delta, then 2 - tau/delta), tau in [0, 2 delta]\n";
const std::string kMoreau = "simulated as a relay inclusion by Moreau time-stepping (Algorithm 1; --solver moreau)\n";
const std::string kReset30 =
    "reset law (30): x = (sigma, phi, v, tau),\n"
    "  D = {phi sigma <= 0, phi v <= 0, tau in [delta, 2 delta]} (30c),  C = {phi sigma >= 0} u {phi v >= 0} u {tau in "
    "[0, delta]} (30d)\n"
    "  jump (30b): phi+ = -alpha phi, tau+ = 0 (sigma, v unchanged)\n";

}  // namespace

void register_friction_loops(plugin::Registrar& r) {
  add_loop<PidLoop>(r, "pid-coulomb", "PID + Coulomb friction, (17) with psi = 0 (Moreau)", false, {2.0, 0.0, 0.0})
      .with_description(kPid + kCoulomb + "C = R^3, D = empty (no resets)\n" + kMoreau);
  add_loop<PidLoop>(r, "pid-stribeck", "PID + Stribeck friction, (17) with psi of (15) (Moreau)", true,
                    {1.0, 0.75, 0.0})
      .with_description(kPid + kStribeck + "C = R^3, D = empty; the Stribeck effect causes hunting (Figs. 5, 8)\n" +
                        kMoreau);
  add_loop<ResetPidLoop>(r, "reset-pid-coulomb", "reset PID (30), Coulomb friction (Moreau)", false,
                         {2.0, 0.0, 0.0, 0.0})
      .with_description(kPid + kCoulomb + kReset30 + kTimer + kMoreau);
  add_loop<ResetPidLoop>(r, "reset-pid-coulomb-stribeck", "reset law (30) on the Stribeck plant, (38) (Moreau)", true,
                         {1.0, 0.75, 0.0, 0.0})
      .with_description(kPid + kStribeck + kReset30 + "(38): the Coulomb reset law on the Stribeck plant\n" + kTimer +
                        kMoreau);
  add_loop<TwoStepResetPid>(r, "reset-pid-stribeck", "two-step reset PID (39) with (41)-(42) (Moreau)", true,
                            {1.0, 0.75, 0.0, 1.0})
      .with_description(
          kPid + kStribeck +
          "two-step reset PID (39) with the robust jump sets (41)-(42): xi = (sigma, phi, v, b), b in {-1, 1}\n"
          "  C = Xi = {b v sigma >= 0, sigma phi >= (kp/ki) sigma^2, b v phi >= 0}\n"
          "  D_sigma = {sigma phi <= 0, b = 1}: phi+ = -phi, b+ = -b;  D_v = {v phi >= 0, b = -1}: phi+ = (kp/ki) "
          "sigma, b+ = -b\n" +
          kMoreau);
  add_loop<CleggPid>(r, "clegg-pid", "Clegg integrator with dwell time (48), Stribeck friction (Moreau)", true,
                     {1.0, 0.75, 0.0, 0.0})
      .with_description(kPid + kStribeck +
                        "Clegg integrator with dwell time (48), in x coordinates: x = (sigma, phi, v, tau)\n"
                        "  D = {sigma phi - (kp/ki) sigma^2 <= 0, tau in [delta, 2 delta]},  C = {sigma phi - (kp/ki) "
                        "sigma^2 >= 0} u {tau in [0, delta]}\n"
                        "  jump: phi+ = (kp/ki) sigma (the integrator state x_c is reset to 0), tau+ = 0\n" +
                        kTimer + kMoreau);
}

}  // namespace hybrid::models::builtin
