// The sets and maps of each catalogued model in words, with the paper's
// equation numbers, for `hybridsim describe` and the generated model
// catalogue (docs/model_catalogue.md). A test checks that every built-in
// model has one.
#include <map>

#include "hybrid/models/registry.hpp"

namespace hybrid::models {

namespace {

const std::string kPid =
    "flow (17): x = (sigma, phi, v) of (16) (sigma: integral of the position error, phi: PID force, v: velocity),\n"
    "  x' in A x + b0 (-Fs Sign(v) + psi(v)),  A = [[0, 0, -ki], [1, 0, -kp], [0, 1, -kd]],  b0 = (0, 0, 1)\n";
const std::string kCoulomb = "friction: Coulomb, psi = 0 (Assumption 1); attractor A = {sigma = v = 0, |phi| <= Fs} (19)\n";
const std::string kStribeck =
    "friction: Stribeck, psi of (15) (linear with slope L2 for |v| <= eps_v, decaying to Finf - Fs at rate kappa)\n";
const std::string kTimer = "timer: tau' = 1 - dz1(tau/delta) (rate 1 up to delta, then 2 - tau/delta), tau in [0, 2 delta]\n";
const std::string kMoreau = "simulated as a relay inclusion by Moreau time-stepping (Algorithm 1; --solver moreau)\n";
const std::string kHdelta =
    "logic q: 0 stick, +-1 slip; timer tau in [0, 2 delta] (dwell time between stick/slip changes)\n"
    "stick (q = 0): v = 0 and |phi| <= F, flow (sigma, phi)' = (0, sigma); slip (q = +-1): q v >= 0, v' = -kd v + phi - q F\n"
    "jumps: D_1 / D_-1 (stick, |phi| reaches F, sign of phi) -> q+ = +-1, tau+ = 0; D_0 (slip, v = 0, |phi| <= F) -> q+ = 0\n"
    "simulated event-driven (CVODE rootfinding), priority: the model's own rule (flow unless no flow is possible)\n";

std::map<std::string, std::string> build() {
  std::map<std::string, std::string> d;
  d["bouncing_ball"] =
      "flow: height' = velocity, velocity' = -gravity on C = {height >= 0}\n"
      "jump: velocity+ = -restitution velocity on D = {height <= 0, velocity <= 0}\n"
      "impacts accumulate at the Zeno time (closed form: t1 = sqrt(2 h0 / gravity), then a geometric series)\n";
  d["reset_everywhere"] = "C = D = R, flow x' = 0, jump x+ = 0: only the priority rule decides (jump: Zeno; flow: no jump)\n";
  d["ramp_reset"] = "flow x' = 1 on C = {x <= ceiling}; jump x+ = 0 on D = R (with jump priority every point jumps)\n";
  d["empty_sets"] = "C = D = empty: the solution is the single point x0 (left_C_and_D)\n";
  d["sign_flip"] = "C = empty, D = R, jump x+ = -x: purely discrete, bounded by JSPAN\n";
  d["constant_flow"] = "C = R, D = empty, flow x' = rate: purely continuous\n";
  d["branching_reset"] =
      "flow x' = 1 on C = {x <= 1}; on D = {x = 1} the jump map is set-valued, G(x) = {0, far};\n"
      "far > 1 lies outside C and D and ends that branch (hybridsim run --explore lists every solution)\n";
  d["quadratic_blowup"] = "flow x' = x^2 on C = R: finite escape time 1/x0 (the run must stop with a failure, not hang)\n";
  d["pid-coulomb"] = kPid + kCoulomb + "C = R^3, D = empty (no resets)\n" + kMoreau;
  d["pid-stribeck"] = kPid + kStribeck + "C = R^3, D = empty; the Stribeck effect causes hunting (Figs. 5, 8)\n" + kMoreau;
  const std::string reset30 =
      "reset law (30): x = (sigma, phi, v, tau),\n"
      "  D = {phi sigma <= 0, phi v <= 0, tau in [delta, 2 delta]} (30c),  C = {phi sigma >= 0} u {phi v >= 0} u {tau in [0, delta]} (30d)\n"
      "  jump (30b): phi+ = -alpha phi, tau+ = 0 (sigma, v unchanged)\n";
  d["reset-pid-coulomb"] = kPid + kCoulomb + reset30 + kTimer + kMoreau;
  d["reset-pid-coulomb-stribeck"] = kPid + kStribeck + reset30 + "(38): the Coulomb reset law on the Stribeck plant\n" + kTimer + kMoreau;
  d["reset-pid-stribeck"] =
      kPid + kStribeck +
      "two-step reset PID (39) with the robust jump sets (41)-(42): xi = (sigma, phi, v, b), b in {-1, 1}\n"
      "  C = Xi = {b v sigma >= 0, sigma phi >= (kp/ki) sigma^2, b v phi >= 0}\n"
      "  D_sigma = {sigma phi <= 0, b = 1}: phi+ = -phi, b+ = -b;  D_v = {v phi >= 0, b = -1}: phi+ = (kp/ki) sigma, b+ = -b\n" +
      kMoreau;
  d["clegg-pid"] = kPid + kStribeck +
                   "Clegg integrator with dwell time (48), in x coordinates: x = (sigma, phi, v, tau)\n"
                   "  D = {sigma phi - (kp/ki) sigma^2 <= 0, tau in [delta, 2 delta]},  C = {sigma phi - (kp/ki) sigma^2 >= 0} u {tau in [0, delta]}\n"
                   "  jump: phi+ = (kp/ki) sigma (the integrator state x_c is reset to 0), tau+ = 0\n" +
                   kTimer + kMoreau;
  d["hdelta-coulomb"] = "hybrid automaton H_delta (23) of (17) with Coulomb friction, F = Fs: state (sigma, phi, v, q, tau)\n" + kHdelta +
                        "Lemma 3: its solutions are the solutions of (17) (compare with hybridsim compare)\n";
  d["hdelta-stribeck-limit"] =
      "(23) with the flow map (36): slip friction F = Finf (the Stribeck curve's limit), stick threshold Fs\n" + kHdelta +
      "Vbar_inf (37) is its Lyapunov function (hybridsim check --lyapunov Vinf37)\n";
  const std::string reset32 =
      "logic a in {-1, 1} with a phi >= 0, a v >= 0 (32a): the sign of the next slip; flow (32b) v' = -kd v + |q| (phi - a Fs)\n"
      "stick (32e): q = 0, v = 0, a phi <= Fs; stick to slip (32f)-(32g): a phi >= Fs, tau in [delta, 2 delta] -> q+ = a, tau+ = 0\n"
      "slip to stick (32h): |q| = 1, v = 0, a phi <= Fs -> the reset (30b) phi+ = -alpha phi, q+ = 0, a+ = -a (32c)\n"
      "reading (parameter): (32f)-(32g) are printed as one set; deterministic adds a = +-1 to D_1/D_-1, literal keeps G set-valued\n";
  d["hdelta-reset-coulomb"] = "automaton (32) of the reset PID (30): state (sigma, phi, v, q, tau, a)\n" + kHdelta + reset32 +
                              "Lemma 7 relates its solutions to those of (30)\n";
  d["hdelta-reset-coulomb-shifted"] =
      "automaton (33): (32) in the shifted coordinates (sigma, phihat, v, q, tau, a), phihat = phi - a Fs (33a)\n" + kHdelta + reset32 +
      "the sets (33d)-(33g) keep the discrete constraints and a v >= 0; Vhat (35) is its Lyapunov-like function (Fig. 16)\n";
  d["hdelta-reset-stribeck"] =
      "automaton (44) of the two-step reset PID (39) with psi of (15): state (sigma, phi, v, b, q, tau)\n" + kHdelta +
      "resets D_sigma, D_v as in (39), applied at once; the union of g_p over the D_p containing xi (44e)\n"
      "Vbar_e (47) is its Lyapunov function (hybridsim check --lyapunov Ve47)\n";
  d["fireflies"] =
      "interconnection of two identical subsystems: tau_k' = 1 on C = {tau_k <= 1}; at tau_k = 1 firefly k flashes (tau_k+ = 0)\n"
      "and pushes the other to min((1 + eps) tau, 1) (reset if it reaches 1), both in one composite jump;\n"
      "one jump counter j_<name> per subsystem in the state\n";
  return d;
}

}  // namespace

std::string model_description(std::string_view name) {
  static const std::map<std::string, std::string> descriptions = build();
  const auto it = descriptions.find(std::string(name));
  return it == descriptions.end() ? std::string() : it->second;
}

}  // namespace hybrid::models
