#include "hybridsim/check_along.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "hybrid/errors.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybrid/solvers/moreau_error_estimate.hpp"
#include "hybrid/verification/arc_allowances.hpp"
#include "hybridsim/cli_values.hpp"
#include "hybridsim/json_text.hpp"

namespace hybridsim {

namespace {

namespace hv = hybrid::verification;

nlohmann::json where(const hv::CheckReport& r, const hv::ArcStep& at) {
  if (r.samples == 0) return nullptr;
  return {{"initial_condition", at.arc + 1}, {"t", at.t},       {"j", at.j},
          {"state", r.counterexample},       {"rise", at.rise}, {"allowance", at.allowance}};
}

}  // namespace

int along_check_report(const CheckArguments& a, const hybrid::RunnableModel& model, const hv::Certificate& V,
                       std::ostream& out) {
  const auto names = model.component_names();
  const auto [t0, T] = parse_time_span(a.tspan);
  const hybrid::Horizon horizon{.t0 = t0, .t = T, .j = 100000};
  std::vector<hybrid::HybridArc> arcs;
  nlohmann::json solver;
  hv::StepAllowance flow_allowance, jump_allowance;
  std::shared_ptr<long> without_estimate;
  std::string gradient_kind;
  // Held to the end: the Moreau allowance refers to the erasure.
  const std::optional<hybrid::ErasedRelayModel> relay = model.relay();
  if (relay) {
    hybrid::MoreauOptions mo;
    mo.h = a.dt;
    mo.variant = hybrid::moreau_variant_from_string(a.moreau_variant);
    for (const auto& text : a.along) {
      const auto x0 = parse_initial_state(text, names, model.default_initial_state());
      arcs.push_back(hybrid::simulate_moreau(*relay, x0, horizon, mo).simulation.arc);
    }
    const hybrid::MoreauAllowance m =
        hybrid::moreau_error_allowance(*relay, mo, hv::gradient_magnitudes(V, model.dim(), &gradient_kind));
    flow_allowance = m.flow_allowance;
    without_estimate = m.without_estimate;
    solver = {{"name", "moreau"}, {"dt", a.dt}, {"variant", a.moreau_variant}};
  } else {
    hybrid::SimulationOptions so;
    so.priority = model.default_priority().value_or(hybrid::Priority::jump);
    so.rtol = a.rtol;
    so.atol = a.atol;
    hybrid::CvodeIntegrator cvode;
    for (const auto& text : a.along) {
      const auto x0 = parse_initial_state(text, names, model.default_initial_state());
      arcs.push_back(model.simulate(x0, horizon, so, cvode).arc);
    }
    flow_allowance = hv::integration_error_allowance(V, a.rtol, a.atol);
    jump_allowance = flow_allowance;
    hv::gradient_magnitudes(V, model.dim(), &gradient_kind);
    solver = {{"name", "cvode"}, {"rtol", a.rtol}, {"atol", a.atol}};
  }
  double scale = 0.0;
  for (const auto& arc : arcs) scale = std::max(scale, V.V(arc.x(0)));
  if (!(scale > 0.0) || !std::isfinite(scale)) scale = 1.0;
  const auto r = hv::check_along_arcs(arcs, V.V,
                                      {.flow_tolerance = 1e-12,
                                       .jump_tolerance = 1e-12,
                                       .scale = scale,
                                       .flow_allowance = flow_allowance,
                                       .jump_allowance = jump_allowance});
  const std::string verdict = r.undecided() ? "undecided" : r.holds() ? "holds" : "fails";
  nlohmann::json j;
  j["model"] = model.name();
  j["lyapunov"] = a.lyapunov;
  j["along"] = a.along;
  j["tspan"] = {t0, T};
  j["solver"] = solver;
  j["allowance"] = solver["name"] == "moreau"
                       ? "Moreau: 2 sum over the steps of |grad V| . max |second difference| "
                         "of the recomputed states (" +
                             gradient_kind + ")"
                       : "CVODE: 10 sqrt(n) sum_i |dV/dx_i| (rtol |x_i| + atol) (" + gradient_kind + ")";
  j["scale"] = scale;
  j["tolerance"] = 1e-12;
  j["flow_steps"] = r.flow.samples;
  j["jump_steps"] = r.jump.samples;
  j["flow_worst_excess"] = r.flow.samples > 0 ? nlohmann::json(r.flow.worst) : nlohmann::json(nullptr);
  j["flow_where"] = where(r.flow, r.flow_at);
  j["jump_worst_excess"] = r.jump.samples > 0 ? nlohmann::json(r.jump.worst) : nlohmann::json(nullptr);
  j["jump_where"] = where(r.jump, r.jump_at);
  if (without_estimate) j["steps_without_allowance"] = *without_estimate;
  j["verdict"] = verdict;
  out << json_text(j) << "\n";
  return verdict == "fails" ? 1 : verdict == "undecided" ? 3 : 0;
}

}  // namespace hybridsim
