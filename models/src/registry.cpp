#include "hybrid/models/registry.hpp"

#include <functional>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/models/fireflies.hpp"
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
    e.push_back({"fireflies", "two coupled fireflies (interconnection): tau' = 1, flash at 1, push the other by (1+eps)",
                 [] {
                   return std::make_unique<RunnableInterconnection>(
                       "fireflies", "two coupled fireflies (interconnection)",
                       std::vector<ParameterInfo>{{"eps", 0.3, "coupling: a flash pushes the other timer to (1+eps) tau (> 0)"}},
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

}  // namespace

std::vector<CatalogueEntry> catalogue() {
  std::vector<CatalogueEntry> out;
  for (const auto& e : entries()) out.push_back({e.name, e.summary});
  return out;
}

std::unique_ptr<RunnableModel> make_model(std::string_view name) {
  for (const auto& e : entries()) {
    if (name == e.name) return e.make();
  }
  std::string known;
  for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw InvalidArgument("unknown model '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace hybrid::models
