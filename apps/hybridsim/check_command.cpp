#include "hybridsim/check_command.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "hybrid/errors.hpp"
#include "hybrid/models/paper_certificates.hpp"
#include "hybrid/models/plugin.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybrid/verification/state_samplers.hpp"

namespace hybridsim {

namespace {

using namespace hybrid;
using namespace hybrid::verification;

// Which certificate goes with which models (the paper's statements).
struct Pairing {
  const char* certificate;
  std::vector<std::string> models;
};
const std::vector<Pairing>& pairings() {
  static const std::vector<Pairing> p{
      {"V25", {"pid-coulomb", "reset-pid-coulomb", "pid-stribeck", "reset-pid-coulomb-stribeck"}},
      {"Vbar27", {"hdelta-coulomb"}},
      {"Vhat35", {"hdelta-reset-coulomb-shifted"}},
      {"Vinf37", {"hdelta-stribeck-limit"}},
      {"Ve47", {"hdelta-reset-stribeck"}}};
  return p;
}

models::FrictionPidParameters parameters_of(const RunnableModel& m) {
  models::FrictionPidParameters p;
  for (const auto& info : m.parameters()) {
    if (info.name == "kp") p.kp = info.value;
    if (info.name == "ki") p.ki = info.value;
    if (info.name == "kd") p.kd = info.value;
    if (info.name == "Fs") p.Fs = info.value;
    if (info.name == "L2") p.L2 = info.value;
    if (info.name == "eps_v") p.eps_v = info.value;
    if (info.name == "Finf") p.Finf = info.value;
    if (info.name == "kappa") p.kappa = info.value;
    if (info.name == "alpha") p.alpha = info.value;
    if (info.name == "delta" || info.name == "dwell") p.delta = info.value;
  }
  return p;
}

// Candidates for C and D of the paper's models: continuous components in a
// box, logic components drawn from their values, and — for the thin sets
// (v = 0 stick, σ = 0 resets) — the component set to 0 exactly with
// probability ½ (so both the thin parts and the rest are sampled).
// V (25) is discontinuous at v = 0 and Proposition 1 is a statement along
// solutions: on v = 0 the inclusion's set of velocities contains directions
// no solution takes (in stick the solution keeps v = 0), so its flow check
// samples v ≠ 0 (the event-driven automaton and the along-solution checks
// cover stick); `thin_v` is false for it.
Projector paper_projector(const std::vector<std::string>& names, bool thin_v) {
  return [names, thin_v](std::span<double> x, Random& rng) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& n = names[i];
      if (n == "q") x[i] = std::floor(3.0 * rng.uniform()) - 1.0;
      if (n == "a" || n == "b") x[i] = rng.uniform() < 0.5 ? -1.0 : 1.0;
      if (((n == "v" && thin_v) || n == "sigma") && rng.uniform() < 0.5) x[i] = 0.0;
    }
  };
}

Box paper_box(const std::vector<std::string>& names, double delta) {
  Box b;
  for (const auto& n : names) {
    const double hi = n == "tau" ? 2.0 * delta : 3.0;
    b.lo.push_back(n == "tau" ? 0.0 : -hi);
    b.hi.push_back(hi);
  }
  return b;
}

nlohmann::json vec(const std::vector<double>& v) { return v; }

const plugin::CertificateEntry* plugin_certificate(const std::string& name) {
  for (const auto& e : models::plugin_certificates()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

// Samples C and D in the box, checks the flow and jump conditions of V and
// prints the verdict as JSON; exit status 0 when V passes, 1 when not.
int sample_check_report(const CheckArguments& a, const RunnableModel& model, const Certificate& V,
                        const FlowCheckOptions& fo, const Box& box, const Projector& proj, const nlohmann::json& rate,
                        std::ostream& out) {
  const JumpCheckOptions jo{.tolerance = a.tolerance, .relative = true};
  const SamplerOptions so{.count = a.samples, .seed = a.seed, .membership_tolerance = 0.0, .allow_fewer = true};

  CheckReport flow, jump;
  bool has_jumps = false;
  if (const auto relay = model.relay()) {
    const auto cs = sample_in_set(relay->flow_set, box, so, proj);
    flow = check_flow(*relay, V, cs, fo);
    if (!relay->jump_set.is_nothing()) {
      has_jumps = true;
      jump = check_jump(*relay, V, sample_in_set(relay->jump_set, box, {.count = a.samples, .seed = a.seed + 1, .allow_fewer = true}, proj), jo);
    }
  } else {
    const auto e = model.erased();
    flow = check_flow(e, V, sample_in_set(e.flow_set, box, so, proj), fo);
    has_jumps = true;
    jump = check_jump(e, V, sample_in_set(e.jump_set, box, {.count = a.samples, .seed = a.seed + 1, .allow_fewer = true}, proj), jo);
  }
  const bool holds = flow.holds && (!has_jumps || jump.holds);
  nlohmann::json j;
  j["model"] = a.model;
  j["lyapunov"] = a.lyapunov;
  j["rate"] = rate;
  j["tolerance"] = a.tolerance;
  j["flow_max"] = flow.worst;
  j["flow_counterexample"] = vec(flow.counterexample);
  j["flow_samples"] = flow.samples;
  j["flow"] = describe(flow);
  j["jump_max"] = has_jumps ? nlohmann::json(jump.worst) : nlohmann::json(nullptr);
  j["jump_counterexample"] = has_jumps ? vec(jump.counterexample) : nlohmann::json(nullptr);
  j["jump_samples"] = has_jumps ? jump.samples : 0;
  if (has_jumps) j["jump"] = describe(jump);
  j["samples"] = flow.samples + (has_jumps ? jump.samples : 0);
  j["verdict"] = holds ? "holds" : "fails";
  out << j.dump(2) << "\n";
  return holds ? 0 : 1;
}

// A plugin's certificate (hybrid/models/plugin.hpp): its own sampling box and
// discrete components, and its decrease rate, or --rate c meaning
// <grad V, f> <= -c V.
int check_plugin_certificate(const CheckArguments& a, const plugin::CertificateEntry& e, const RunnableModel& model,
                             std::ostream& out) {
  if (e.dim != model.dim()) {
    throw InvalidArgument("certificate " + e.name + " takes " + std::to_string(e.dim) + " state components, model " +
                          a.model + " has " + std::to_string(model.dim()));
  }
  const plugin::CertificateFunctions f = e.bind(model);
  Certificate V{.name = e.name, .V = f.value, .gradient = f.gradient, .generalized_gradient = {}};
  FlowCheckOptions fo{.tolerance = a.tolerance, .rate = e.domain.rate, .relative = true};
  nlohmann::json rate = e.domain.rate ? "the plugin's rate" : "0 (non-increase)";
  if (a.rate >= 0.0) {
    const double c = a.rate;
    fo.rate = [c, value = f.value](std::span<const double> x) { return c * value(x); };
    rate = std::to_string(c) + " V";
  }
  std::vector<Projector> discrete;
  for (const auto& d : e.domain.discrete) {
    if (d.component < 0 || d.component >= e.dim || d.values.empty()) {
      throw InvalidArgument("certificate " + e.name + ": a discrete component needs an index in [0, " +
                            std::to_string(e.dim) + ") and values");
    }
    discrete.push_back(choose(d.component, d.values));
  }
  return sample_check_report(a, model, V, fo, Box{e.domain.lo, e.domain.hi}, all_of(discrete), rate, out);
}

}  // namespace

CLI::App* add_check_command(CLI::App& app, CheckArguments& a) {
  auto* c = app.add_subcommand("check", "check one of the paper's Lyapunov certificates on samples of C and D");
  c->add_option("model", a.model, "model name")->required();
  c->add_option("--lyapunov", a.lyapunov, "V25, Vbar27, Vhat35, Vinf37, Ve47, or a plugin's certificate")
      ->required()
      ->check(CLI::Validator(
          [](std::string& name) {
            for (const auto& p : pairings()) {
              if (name == p.certificate) return std::string();
            }
            if (plugin_certificate(name)) return std::string();
            std::string known = "V25, Vbar27, Vhat35, Vinf37, Ve47";
            for (const auto& e : models::plugin_certificates()) known += ", " + e.name;
            return "unknown certificate '" + name + "' (known: " + known + ")";
          },
          "CERTIFICATE"));
  c->add_option("--param", a.params, "NAME=VALUE (repeatable)");
  c->add_option("--samples", a.samples, "samples per set (default 1e5)");
  c->add_option("--seed", a.seed, "sampler seed");
  c->add_option("--rate", a.rate, "c in <grad V, f> <= -c v^2 (default 2 (kp kd - ki); 0: non-increase)");
  c->add_option("--tolerance", a.tolerance, "relative tolerance of the verdict (default 1e-9)");
  return c;
}

int run_check(const CheckArguments& a, std::ostream& out) {
  if (a.samples <= 0) throw InvalidArgument("--samples must be > 0");
  const plugin::CertificateEntry* from_plugin = plugin_certificate(a.lyapunov);
  std::vector<std::string> stated_for = from_plugin ? from_plugin->models : std::vector<std::string>{};
  for (const auto& p : pairings()) {
    if (a.lyapunov == p.certificate) stated_for = p.models;
  }
  if (std::find(stated_for.begin(), stated_for.end(), a.model) == stated_for.end()) {
    std::string known;
    for (const auto& m : stated_for) known += (known.empty() ? "" : ", ") + m;
    throw InvalidArgument("--lyapunov " + a.lyapunov + " is stated for " + known + ", not for " + a.model);
  }
  auto model = models::make_model(a.model);
  for (const auto& p : a.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw InvalidArgument("--param: expected NAME=VALUE, got '" + p + "'");
    model->set_parameter_text(p.substr(0, eq), p.substr(eq + 1));
  }
  if (from_plugin) return check_plugin_certificate(a, *from_plugin, *model, out);
  const auto pp = parameters_of(*model);
  const double c = a.rate >= 0.0 ? a.rate : models::dissipation_rate(pp);
  Certificate V;
  if (a.lyapunov == "V25") V = certificate_from(models::PidLyapunov25{pp}, "V (25)");
  if (a.lyapunov == "Vbar27") V = certificate_from(models::HdeltaLyapunov27{pp}, "Vbar (27)");
  if (a.lyapunov == "Vinf37") V = certificate_from(models::HdeltaLyapunov27{pp, true}, "Vbar_inf (37)");
  if (a.lyapunov == "Vhat35") V = certificate_from(models::ShiftedLyapunov35{pp}, "Vhat (35)");
  if (a.lyapunov == "Ve47") V = certificate_from(models::ResetStribeckLyapunov47{pp}, "Vbar_e (47)");
  const auto names = model->component_names();
  const int v_index = static_cast<int>(std::find(names.begin(), names.end(), "v") - names.begin());
  // V (25) is stated on x = (σ, φ, v); models with a timer get the first three.
  const bool first_three = a.lyapunov == "V25" && names.size() > 3;
  if (first_three) {
    Certificate full = V;
    V.V = [full](std::span<const double> x) { return full.V(x.first(3)); };
    V.gradient = [full](std::span<const double> x, std::span<double> g) {
      std::fill(g.begin(), g.end(), 0.0);
      full.gradient(x.first(3), g.first(3));
    };
  }
  const FlowCheckOptions fo{.tolerance = a.tolerance,
                            .rate = [c, v_index](std::span<const double> x) { return c * x[v_index] * x[v_index]; },
                            .relative = true};
  const Box box = paper_box(names, pp.delta);
  const Projector proj = paper_projector(names, a.lyapunov != "V25");
  return sample_check_report(a, *model, V, fo, box, proj, c, out);
}

}  // namespace hybridsim
