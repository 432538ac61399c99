// The paper's hybrid automata (hdelta_automata.hpp) in the catalogue:
// event-driven, simulated with their own priority rule (Priority::model).
#include <string>

#include "builtin_models.hpp"
#include "hybrid/models/hdelta_automata.hpp"

namespace hybrid::models::builtin {

namespace {

// The automata's parameters: the friction loop's, with δ named `dwell`, and
// `reading` (deterministic|literal) for (32)/(33) when the automaton has one.
template <class M>
std::vector<ParamSpec<M>> automaton_parameters() {
  using P = FrictionPidParameters;
  auto ref = [](double P::*member) {
    return std::function<double&(M&)>([member](M& m) -> double& { return m.p.*member; });
  };
  std::vector<ParamSpec<M>> out{{"kp", ref(&P::kp), "proportional gain (normalized, > 0)"},
                                {"ki", ref(&P::ki), "integral gain (normalized, > 0, kp kd > ki)"},
                                {"kd", ref(&P::kd), "derivative gain (normalized)"},
                                {"Fs", ref(&P::Fs), "static friction level"},
                                {"L2", ref(&P::L2), "Stribeck slope at zero velocity (15)"},
                                {"eps_v", ref(&P::eps_v), "half-width of the linear part of psi (15)"},
                                {"Finf", ref(&P::Finf), "asymptotic (slip) friction level"},
                                {"kappa", ref(&P::kappa), "shape parameter of (15)"},
                                {"alpha", ref(&P::alpha), "reset factor of (32c)/(33c), in [0, 1]"},
                                {"dwell", ref(&P::delta), "dwell time delta of the timer tau in [0, 2 delta]"},
                                {"m", ref(&P::m), "mass (unused by the automata; kept for symmetry)"}};
  if constexpr (requires(M m) { m.reading; }) {
    out.push_back({"reading",
                   std::function<double&(M&)>([](M& m) -> double& { return m.reading; }),
                   "(32f)-(32g): deterministic adds a = +-1 to D_1/D_-1; literal keeps G set-valued",
                   {"deterministic", "literal"}});
  }
  return out;
}

template <class M>
plugin::ModelEntry& add_automaton(plugin::Registrar& r, const char* name, const char* summary, std::vector<double> x0,
                                  M model = {}) {
  return r.add_model<M>(name, summary, automaton_parameters<M>(), std::move(x0), model);
}

const std::string kHdelta =
    "logic q: 0 stick, +-1 slip; timer tau in [0, 2 delta] (dwell time between stick/slip changes)\n"
    "stick (q = 0): v = 0 and |phi| <= F, flow (sigma, phi)' = (0, sigma); slip (q = +-1): q v >= 0, v' = -kd v + phi "
    "- q F\n"
    "jumps: D_1 / D_-1 (stick, |phi| reaches F, sign of phi) -> q+ = +-1, tau+ = 0; D_0 (slip, v = 0, |phi| <= F) -> "
    "q+ = 0\n"
    "simulated event-driven (events located by CVODE's rootfinding; with --solver odeint bracketed on its dense "
    "output), priority: the model's own rule (flow unless no flow is possible)\n";
const std::string kReset32 =
    "logic a in {-1, 1} with a phi >= 0, a v >= 0 (32a): the sign of the next slip; flow (32b) v' = -kd v + |q| (phi - "
    "a Fs)\n"
    "stick (32e): q = 0, v = 0, a phi <= Fs; stick to slip (32f)-(32g): a phi >= Fs, tau in [delta, 2 delta] -> q+ = "
    "a, tau+ = 0\n"
    "slip to stick (32h): |q| = 1, v = 0, a phi <= Fs -> the reset (30b) phi+ = -alpha phi, q+ = 0, a+ = -a (32c)\n"
    "reading (parameter): (32f)-(32g) are printed as one set; deterministic adds a = +-1 to D_1/D_-1, literal keeps G "
    "set-valued\n";

}  // namespace

void register_automata(plugin::Registrar& r) {
  add_automaton<HdeltaCoulomb>(r, "hdelta-coulomb", "automaton H_delta (23) of the Coulomb loop (17)",
                               {2.0, 0.0, 0.0, 0.0, 0.0})
      .with_description(
          "hybrid automaton H_delta (23) of (17) with Coulomb friction, F = Fs: state (sigma, phi, v, q, tau)\n" +
          kHdelta + "Lemma 3: its solutions are the solutions of (17) (compare with hybridsim compare)\n");
  HdeltaCoulomb limit;
  limit.slip_friction_is_Finf = true;
  add_automaton(r, "hdelta-stribeck-limit", "automaton (23) with the flow map (36): slip friction Finf, stick at Fs",
                {1.0, 0.75, 0.0, 0.0, 0.0}, limit)
      .with_description(
          "(23) with the flow map (36): slip friction F = Finf (the Stribeck curve's limit), stick threshold Fs\n" +
          kHdelta + "Vbar_inf (37) is its Lyapunov function (hybridsim check --lyapunov Vinf37)\n");
  add_automaton<HdeltaResetCoulomb>(r, "hdelta-reset-coulomb", "automaton (32) of the reset PID (30), logic variable a",
                                    {2.0, 1.0, 0.0, 0.0, 0.0, 1.0})
      .with_description("automaton (32) of the reset PID (30): state (sigma, phi, v, q, tau, a)\n" + kHdelta +
                        kReset32 + "Lemma 7 relates its solutions to those of (30)\n");
  add_automaton<HdeltaResetCoulombShifted>(r, "hdelta-reset-coulomb-shifted",
                                           "automaton (33): (32) in the shifted coordinates phihat = phi - a Fs",
                                           {2.0, 0.0, 0.0, 0.0, 0.0, 1.0})
      .with_description(
          "automaton (33): (32) in the shifted coordinates (sigma, phihat, v, q, tau, a), phihat = phi - a Fs (33a)\n" +
          kHdelta + kReset32 +
          "the sets (33d)-(33g) keep the discrete constraints and a v >= 0; Vhat (35) is its Lyapunov-like function "
          "(Fig. 16)\n");
  add_automaton<HdeltaResetStribeck>(r, "hdelta-reset-stribeck",
                                     "automaton (44) of the two-step reset PID (39), Stribeck psi of (15)",
                                     {1.0, 0.75, 0.0, 1.0, 0.0, 0.0})
      .with_description(
          "automaton (44) of the two-step reset PID (39) with psi of (15): state (sigma, phi, v, b, q, tau)\n" +
          kHdelta +
          "resets D_sigma, D_v as in (39), applied at once; the union of g_p over the D_p containing xi (44e)\n"
          "Vbar_e (47) is its Lyapunov function (hybridsim check --lyapunov Ve47)\n");
}

}  // namespace hybrid::models::builtin
