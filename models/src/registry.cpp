#include "hybrid/models/registry.hpp"

#include <algorithm>
#include <functional>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/models/fireflies.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/runnable_interconnection.hpp"
#include "hybrid/runnable_relay_model.hpp"

namespace hybrid::models {

namespace {

struct Entry {
  const char* name;
  const char* summary;
  std::function<std::unique_ptr<RunnableModel>()> make;
};

template <class M>
std::function<std::unique_ptr<RunnableModel>()> maker(const char* name, const char* summary,
                                                      std::vector<ParamSpec<M>> params, std::vector<double> x0) {
  return [=] { return std::make_unique<RunnableModelT<M>>(name, summary, params, x0); };
}

// The parameters every friction closed loop takes (Table 1 names; a
// parameter a model does not use, such as alpha for pid-coulomb, is accepted
// and has no effect).
template <class M>
std::vector<ParamSpec<M>> friction_parameters() {
  using P = FrictionPidParameters;
  auto ref = [](double P::*member) { return std::function<double&(M&)>([member](M& m) -> double& { return m.p.*member; }); };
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

// The automata's parameters: the friction loop's, with δ named `dwell`, and
// `reading` (deterministic|literal) for (32)/(33).
template <class M>
std::vector<ParamSpec<M>> automaton_parameters(bool with_reading) {
  using P = FrictionPidParameters;
  auto ref = [](double P::*member) { return std::function<double&(M&)>([member](M& m) -> double& { return m.p.*member; }); };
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
    if (with_reading) {
      out.push_back({"reading", std::function<double&(M&)>([](M& m) -> double& { return m.reading; }),
                     "(32f)-(32g): deterministic adds a = +-1 to D_1/D_-1; literal keeps G set-valued",
                     {"deterministic", "literal"}});
    }
  }
  return out;
}

template <class M>
std::function<std::unique_ptr<RunnableModel>()> automaton_maker(const char* name, const char* summary, M model,
                                                                bool with_reading, std::vector<double> x0) {
  return [=] { return std::make_unique<RunnableModelT<M>>(name, summary, automaton_parameters<M>(with_reading), x0, model); };
}

template <class M>
std::function<std::unique_ptr<RunnableModel>()> relay_maker(const char* name, const char* summary, bool stribeck,
                                                            std::vector<double> x0) {
  return [=] {
    M model;
    model.stribeck = stribeck;
    return std::make_unique<RunnableRelayModelT<M>>(
        name, summary, friction_parameters<M>(), x0, model,
        [](const M& m, std::span<const double> x) { return distance_to_attractor(x[0], x[1], x[2], m.p.Fs); });
  };
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = [] {
    std::vector<Entry> e;
    auto add = [&e]<class M>(const char* name, const char* summary, std::vector<ParamSpec<M>> params,
                             std::vector<double> x0) { e.push_back({name, summary, maker<M>(name, summary, params, x0)}); };
    add.operator()<BouncingBall>(
        "bouncing_ball", "ball on a floor: C = {h >= 0}, D = {h <= 0, v <= 0}, g = (0, -restitution v)",
        {{"gravity", &BouncingBall::gravity, "gravitational acceleration (> 0)"},
         {"restitution", &BouncingBall::restitution, "coefficient of restitution in [0, 1)"}},
        {1.0, 0.0});
    add.operator()<ResetOnEverything>("reset_everywhere", "C = D = R, f = 0, g = 0 (priority corner case)", {},
                                      {1.0});
    add.operator()<RampWithReset>("ramp_reset", "C = {x <= ceiling}, D = R, f = 1, g = 0",
                                  {{"ceiling", &RampWithReset::ceiling, "upper end of the flow set"}}, {0.0});
    add.operator()<EmptySets>("empty_sets", "C = D = empty: a one-point solution", {}, {0.0});
    add.operator()<SignFlip>("sign_flip", "only jumps: C = empty, D = R, g(x) = -x", {}, {1.0});
    add.operator()<ConstantFlow>("constant_flow", "only flows: C = R, D = empty, f = rate",
                                 {{"rate", &ConstantFlow::rate, "constant flow rate"}}, {0.0});
    add.operator()<BranchingReset>("branching_reset", "set-valued G: C = {x <= 1}, D = {x = 1}, G(x) = {0, far}",
                                   {{"far", &BranchingReset::far, "second successor (> 1 ends the branch)"}}, {0.0});
    add.operator()<QuadraticBlowup>("quadratic_blowup", "x' = x^2: finite escape time 1/x0", {}, {1.0});
    auto relay = [&e]<class M>(const char* name, const char* summary, bool stribeck, std::vector<double> x0) {
      e.push_back({name, summary, relay_maker<M>(name, summary, stribeck, x0)});
    };
    relay.operator()<PidLoop>("pid-coulomb", "PID + Coulomb friction, (17) with psi = 0 (Moreau)", false, {2.0, 0.0, 0.0});
    relay.operator()<PidLoop>("pid-stribeck", "PID + Stribeck friction, (17) with psi of (15) (Moreau)", true,
                              {1.0, 0.75, 0.0});
    relay.operator()<ResetPidLoop>("reset-pid-coulomb", "reset PID (30), Coulomb friction (Moreau)", false,
                                   {2.0, 0.0, 0.0, 0.0});
    relay.operator()<ResetPidLoop>("reset-pid-coulomb-stribeck", "reset law (30) on the Stribeck plant, (38) (Moreau)",
                                   true, {1.0, 0.75, 0.0, 0.0});
    relay.operator()<TwoStepResetPid>("reset-pid-stribeck", "two-step reset PID (39) with (41)-(42) (Moreau)", true,
                                      {1.0, 0.75, 0.0, 1.0});
    relay.operator()<CleggPid>("clegg-pid", "Clegg integrator with dwell time (48), Stribeck friction (Moreau)", true,
                               {1.0, 0.75, 0.0, 0.0});
    HdeltaCoulomb limit;
    limit.slip_friction_is_Finf = true;
    e.push_back({"hdelta-coulomb", "automaton H_delta (23) of the Coulomb loop (17)",
                 automaton_maker("hdelta-coulomb", "automaton H_delta (23)", HdeltaCoulomb{}, false,
                                 {2.0, 0.0, 0.0, 0.0, 0.0})});
    e.push_back({"hdelta-stribeck-limit", "automaton (23) with the flow map (36): slip friction Finf, stick at Fs",
                 automaton_maker("hdelta-stribeck-limit", "automaton (23) with (36)", limit, false,
                                 {1.0, 0.75, 0.0, 0.0, 0.0})});
    e.push_back({"hdelta-reset-coulomb", "automaton (32) of the reset PID (30), logic variable a",
                 automaton_maker("hdelta-reset-coulomb", "automaton (32)", HdeltaResetCoulomb{}, true,
                                 {2.0, 1.0, 0.0, 0.0, 0.0, 1.0})});
    e.push_back({"hdelta-reset-coulomb-shifted", "automaton (33): (32) in the shifted coordinates phihat = phi - a Fs",
                 automaton_maker("hdelta-reset-coulomb-shifted", "automaton (33)", HdeltaResetCoulombShifted{}, true,
                                 {2.0, 0.0, 0.0, 0.0, 0.0, 1.0})});
    e.push_back({"hdelta-reset-stribeck", "automaton (44) of the two-step reset PID (39), Stribeck psi of (15)",
                 automaton_maker("hdelta-reset-stribeck", "automaton (44)", HdeltaResetStribeck{}, false,
                                 {1.0, 0.75, 0.0, 1.0, 0.0, 0.0})});
    e.push_back({"fireflies", "two coupled fireflies (interconnection): tau' = 1, flash at 1, push the other by (1+eps)",
                 [] {
                   return std::make_unique<RunnableInterconnection>(
                       "fireflies", "two coupled fireflies (interconnection)",
                       std::vector<ParameterInfo>{
                           {"eps", 0.3, "coupling: a flash pushes the other timer to (1+eps) tau (> 0)", {}}},
                       std::vector<double>{0.5, 0.0}, [](const std::map<std::string, double>& p) {
                         const double eps = p.at("eps");
                         if (!(eps > 0.0)) throw InvalidArgument("eps = " + std::to_string(eps) + " is invalid: must be > 0");
                         return make_fireflies(eps);
                       });
                 }});
    return e;
  }();
  return list;
}

// Filled once at start-up by the program's plugin loader, read afterwards.
std::vector<plugin::ModelEntry>& plugin_models() {
  static std::vector<plugin::ModelEntry> m;
  return m;
}
std::vector<plugin::CertificateEntry>& plugin_certificate_list() {
  static std::vector<plugin::CertificateEntry> c;
  return c;
}

}  // namespace

std::vector<CatalogueEntry> catalogue() {
  std::vector<CatalogueEntry> out;
  for (const auto& e : entries()) out.push_back({e.name, e.summary});
  for (const auto& e : plugin_models()) out.push_back({e.name, e.summary});
  return out;
}

std::unique_ptr<RunnableModel> make_model(std::string_view name) {
  for (const auto& e : entries()) {
    if (name == e.name) return e.make();
  }
  for (const auto& e : plugin_models()) {
    if (name == e.name) return e.make();
  }
  std::string known;
  for (const auto& e : catalogue()) known += (known.empty() ? "" : ", ") + e.name;
  throw InvalidArgument("unknown model '" + std::string(name) + "' (known: " + known + ")");
}

void add_plugin_entries(const plugin::Registrar& r, const std::string& origin) {
  std::vector<std::string> taken;
  for (const auto& e : catalogue()) taken.push_back(e.name);
  for (const auto& c : plugin_certificate_list()) taken.push_back(c.name);
  auto claim = [&](const std::string& name, const char* what) {
    if (name.empty()) throw InvalidArgument("plugin " + origin + ": a " + what + " has an empty name");
    if (std::find(taken.begin(), taken.end(), name) != taken.end()) {
      throw InvalidArgument("plugin " + origin + ": " + what + " name '" + name + "' is already taken");
    }
    taken.push_back(name);
  };
  for (const auto& m : r.models) {
    claim(m.name, "model");
    if (!m.make) throw InvalidArgument("plugin " + origin + ": model '" + m.name + "' has no factory");
  }
  for (const auto& c : r.certificates) {
    claim(c.name, "certificate");
    if (!c.bind || c.dim <= 0) throw InvalidArgument("plugin " + origin + ": certificate '" + c.name + "' has no value function");
    if (c.models.empty()) throw InvalidArgument("plugin " + origin + ": certificate '" + c.name + "' names no model");
    if (c.domain.lo.size() != static_cast<std::size_t>(c.dim) || c.domain.hi.size() != static_cast<std::size_t>(c.dim)) {
      throw InvalidArgument("plugin " + origin + ": certificate '" + c.name + "' needs a sampling box with " +
                            std::to_string(c.dim) + " intervals");
    }
  }
  plugin_models().insert(plugin_models().end(), r.models.begin(), r.models.end());
  plugin_certificate_list().insert(plugin_certificate_list().end(), r.certificates.begin(), r.certificates.end());
}

const std::vector<plugin::CertificateEntry>& plugin_certificates() { return plugin_certificate_list(); }

}  // namespace hybrid::models
