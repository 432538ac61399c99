#include "hybrid/models/registry.hpp"

#include <functional>

#include "hybrid/models/bouncing_ball.hpp"
#include "hybrid/models/elementary_systems.hpp"
#include "hybrid/models/fireflies.hpp"
#include "hybrid/runnable_interconnection.hpp"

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
