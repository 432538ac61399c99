#include "hybridsim/check_command.hpp"
#include "hybridsim/json_text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "hybrid/errors.hpp"
#include "hybrid/model_error.hpp"
#include "hybrid/models/plugin.hpp"
#include "hybrid/models/registry.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybrid/verification/state_samplers.hpp"
#include "hybridsim/check_along.hpp"
#include "hybridsim/check_prove.hpp"
#include "hybridsim/check_refinement.hpp"
#include "hybridsim/cli_values.hpp"
#include "hybridsim/run_option_schema.hpp"
#include "hybridsim/strict_options.hpp"

namespace hybridsim {

namespace {

using namespace hybrid;
using namespace hybrid::verification;

nlohmann::json vec(const std::vector<double>& v) { return v; }

// The component a relay's output reads alone (c = e_i), held by refinement
// on the switching surface; −1 for any other c.
int relay_output_component(const ErasedRelayModel& m) {
  int idx = -1;
  for (std::size_t i = 0; i < m.c.size(); ++i) {
    if (m.c[i] == 0.0) continue;
    if (idx >= 0) return -1;
    idx = static_cast<int>(i);
  }
  return idx;
}

// How candidates are moved before the membership test: the given
// projector, then (for a plugin's domain without a declared projection) the
// thin parts each set's formula shows (thin_parts_of), so {τ = T} or
// {v = 0 ∧ …} in a user's model is sampled without a projector of its own.
struct SetProjection {
  Projector given;
  bool derive_thin_parts = false;
  std::vector<int> discrete;  // components drawn from declared values: not thinned
  Projector of(const StateSet& set, const Box& box) const {
    if (!derive_thin_parts) return given;
    return all_of({given, thin_parts_of(set, box, discrete)});
  }
};

// Samples C and D in the box, checks the flow and jump conditions of V and
// prints the verdict as JSON; exit status 0 when V passes, 1 when not (also
// when the model's or the certificate's code threw: verdict model_error), 3
// when nothing failed but a condition compared nothing (verdict undecided:
// every sample of D without a successor).
int sample_check_report(const CheckArguments& a, const RunnableModel& model, const Certificate& V,
                        const FlowCheckOptions& fo, const Box& box, const SetProjection& proj,
                        const nlohmann::json& rate, std::ostream& out) {
  const JumpCheckOptions jo{.tolerance = a.tolerance, .relative = true};
  const SamplerOptions so{.count = a.samples, .seed = a.seed, .membership_tolerance = 0.0, .allow_fewer = true};

  const SamplerOptions jump_so{.count = a.samples, .seed = a.seed + 1, .allow_fewer = true};
  const auto in = [&](const StateSet& set, const SamplerOptions& o) {
    return sample_in_set(set, box, o, proj.of(set, box));
  };
  CheckReport flow, jump;
  bool has_jumps = false;
  nlohmann::json flow_refined, jump_refined;
  double flow_refined_value = -std::numeric_limits<double>::infinity(), jump_refined_value = flow_refined_value;
  const auto names = model.component_names();
  const auto refine = [&](const CheckReport& r, const ViolationFunction& f, const StateSet& set, int surface,
                          double& value) {
    if (a.no_refine) return nlohmann::json(nullptr);
    return refined_counterexample(r, {f, set, box, proj.discrete, surface, names}, value);
  };
  if (const auto relay = model.relay()) {
    flow = check_flow(*relay, V, in(relay->flow_set, so), fo);
    flow_refined = refine(flow, flow_violation_function(*relay, V, fo), relay->flow_set, relay_output_component(*relay),
                          flow_refined_value);
    if (!relay->jump_set.is_nothing()) {
      has_jumps = true;
      jump = check_jump(*relay, V, in(relay->jump_set, jump_so), jo);
      jump_refined = refine(jump, jump_violation_function(*relay, V, jo), relay->jump_set, -1, jump_refined_value);
    }
  } else {
    const auto e = model.erased();
    flow = check_flow(e, V, in(e.flow_set, so), fo);
    flow_refined = refine(flow, flow_violation_function(e, V, fo), e.flow_set, -1, flow_refined_value);
    // D = ∅: no jump condition (sampling ∅ would be refused as empty).
    has_jumps = !e.jump_set.is_nothing();
    if (has_jumps) {
      jump = check_jump(e, V, in(e.jump_set, jump_so), jo);
      jump_refined = refine(jump, jump_violation_function(e, V, jo), e.jump_set, -1, jump_refined_value);
    }
  }
  // A refined point is in the set exactly: a violation there beyond the
  // tolerance is a counterexample like a sample's.
  const bool refined_fails = flow_refined_value > a.tolerance || (has_jumps && jump_refined_value > a.tolerance);
  const bool fails = refined_fails || (!flow.holds && !flow.undecided) || (has_jumps && !jump.holds && !jump.undecided);
  const bool undecided = !fails && (flow.undecided || (has_jumps && jump.undecided));
  nlohmann::json j;
  j["model"] = model.name();  // the canonical name, also when an alias was given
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
  if (!flow_refined.is_null()) j["flow_refined"] = flow_refined;
  if (!jump_refined.is_null()) j["jump_refined"] = jump_refined;
  // A certificate or model that threw at a sample or during the refinement:
  // no verdict on V, the message and the point (flow_counterexample /
  // jump_counterexample, or the refined state), exit status 1.
  std::string fault = !flow.model_error.empty() ? flow.model_error : jump.model_error;
  for (const auto* r : {&flow_refined, &jump_refined}) {
    if (fault.empty() && r->is_object() && r->contains("model_error")) fault = (*r)["model_error"];
  }
  if (!fault.empty()) j["model_error"] = fault;
  j["verdict"] = !fault.empty() ? "model_error" : fails ? "fails" : undecided ? "undecided" : "holds";
  out << json_text(j) << "\n";
  return !fault.empty() || fails ? 1 : undecided ? 3 : 0;
}

// The report when user code threw before any sample was checked: no
// verdict on V, exit status 1 (as for a failing check).
int model_error_before_samples(const CheckArguments& a, const RunnableModel& model, const std::string& message,
                               std::ostream& out) {
  nlohmann::json j;
  j["model"] = model.name();
  j["lyapunov"] = a.lyapunov;
  j["flow_samples"] = 0;
  j["jump_samples"] = 0;
  j["samples"] = 0;
  j["model_error"] = message;
  j["model_error_stage"] = "binding the certificate or sampling C and D";
  j["verdict"] = "model_error";
  out << json_text(j) << "\n";
  return 1;
}

// V of the registered certificate, bound to the model as configured; a V of
// the leading components (V (25) on the loops with a timer) sees only those.
Certificate bound_certificate(const plugin::CertificateEntry& e, const RunnableModel& model,
                              const std::string& model_name) {
  const bool leading = e.leading_components && model.dim() > e.dim;
  if (e.dim != model.dim() && !leading) {
    throw InvalidArgument("certificate " + e.name + " takes " + std::to_string(e.dim) + " state components, model " +
                          model_name + " has " + std::to_string(model.dim()));
  }
  const plugin::CertificateFunctions f = e.bind(model);
  Certificate V{.name = e.label.empty() ? e.name : e.label,
                .V = f.value,
                .gradient = f.gradient,
                .generalized_gradient = f.generalized_gradient};
  if (leading) {
    const auto n = static_cast<std::size_t>(e.dim);
    const Certificate full = V;
    V.V = [full, n](std::span<const double> x) { return full.V(x.first(n)); };
    if (full.gradient) {
      V.gradient = [full, n](std::span<const double> x, std::span<double> g) {
        std::fill(g.begin(), g.end(), 0.0);
        full.gradient(x.first(n), g.first(n));
      };
    }
    if (full.generalized_gradient) {
      throw InvalidArgument("certificate " + e.name +
                            ": a generalized gradient of leading components is not supported");
    }
  }
  return V;
}

// The certificate's box, projection and decrease: its own from the model
// (the paper's), or the plugin's fixed domain, where --rate c means
// <grad V, f> <= -c V.
struct Sampling {
  Box box;
  SetProjection projector;
  StateFunction rate;
  nlohmann::json rate_text;
  ProofRate proof_rate{};  // the rate for --prove
};
Sampling sampling_of(const CheckArguments& a, const plugin::CertificateEntry& e, const RunnableModel& model,
                     const Certificate& V) {
  if (e.sampling) {
    plugin::ModelSampling s = e.sampling(model, a.rate);
    Projector proj;
    if (s.project) {
      proj = [project = s.project](std::span<double> x, Random& rng) { project(x, [&rng] { return rng.uniform(); }); };
    }
    return {Box{s.lo, s.hi}, SetProjection{.given = proj, .discrete = s.discrete}, s.rate, s.rate_constant,
            ProofRate{s.rate_form}};
  }
  Sampling out{Box{e.domain.lo, e.domain.hi},
               {},
               e.domain.rate,
               e.domain.rate ? "the plugin's rate" : "0 (non-increase)",
               ProofRate{e.domain.rate_form}};
  if (a.rate >= 0.0) {
    const double c = a.rate;
    out.rate = [c, value = V.V](std::span<const double> x) { return c * value(x); };
    out.rate_text = std::to_string(c) + " V";
    out.proof_rate = ProofRate{std::nullopt, c};
  }
  std::vector<Projector> given;
  for (const auto& d : e.domain.discrete) {
    if (d.component < 0 || d.component >= e.dim || d.values.empty()) {
      throw InvalidArgument("certificate " + e.name + ": a discrete component needs an index in [0, " +
                            std::to_string(e.dim) + ") and values");
    }
    given.push_back(choose(d.component, d.values));
    out.projector.discrete.push_back(d.component);
  }
  if (e.domain.project) {
    given.push_back([project = e.domain.project](std::span<double> x, Random& rng) {
      project(x, [&rng] { return rng.uniform(); });
    });
  }
  out.projector.given = all_of(given);
  out.projector.derive_thin_parts = !e.domain.project;
  return out;
}

// --box NAME=LO,HI: finite LO <= HI, NAME a component of the model.
void apply_box_overrides(const std::vector<std::string>& texts, const std::vector<std::string>& names, Box& box) {
  for (const std::string& t : texts) {
    const auto eq = t.find('='), comma = t.find(',', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || comma == std::string::npos) {
      throw InvalidArgument("--box " + t + ": must be NAME=LO,HI");
    }
    const std::string name = t.substr(0, eq);
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InvalidArgument("--box " + t + ": the model has no component '" + name + "'");
    const double lo = option_value<double>(t.substr(eq + 1, comma - eq - 1), "--box " + name);
    const double hi = option_value<double>(t.substr(comma + 1), "--box " + name);
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
      throw InvalidArgument("--box " + t + ": LO and HI must be finite with LO <= HI");
    }
    const auto i = static_cast<std::size_t>(it - names.begin());
    if (i >= box.lo.size()) throw InvalidArgument("--box " + t + ": the certificate's box has no such component");
    box.lo[i] = lo;
    box.hi[i] = hi;
  }
}

std::string known_certificates() {
  std::string known;
  for (const auto& e : models::certificates()) known += (known.empty() ? "" : ", ") + e.name;
  return known;
}

}  // namespace

CLI::App* add_check_command(CLI::App& app, CheckArguments& a) {
  auto* c = app.add_subcommand(
      "check",
      "check a registered Lyapunov certificate (the paper's or a plugin's) on samples of C and D, along "
      "solutions (--along), or on all of C and D (--prove)");
  c->add_option("model", a.model, "model name")->required();
  c->add_option("--lyapunov", a.lyapunov, "V25, Vbar27, Vhat35, Vinf37, Ve47, or a plugin's certificate")
      ->required()
      ->check(CLI::Validator(
          [](std::string& name) {
            if (models::find_certificate(name)) return std::string();
            return "unknown certificate '" + name + "' (known: " + known_certificates() + ")";
          },
          "CERTIFICATE"));
  c->add_option("--param", a.params, "NAME=VALUE (repeatable)");
  add_value_option(*c, "--samples", a.samples, "samples per set (default 1e5)");
  add_value_option(*c, "--seed", a.seed, "sampler seed");
  add_nonnegative_option(*c, "--rate", a.rate,
                         "decay rate c >= 0 of the flow condition <grad V, f> <= -c w(x), w the certificate's "
                         "rate function (default: the certificate's own c; 0: non-increase)");
  add_nonnegative_option(*c, "--tolerance", a.tolerance,
                         "relative tolerance >= 0 of the verdict, finite (default 1e-9)");
  add_boolean_flag(*c, "--no-refine", a.no_refine,
                   "report the samples' worst violations only, without the local search from them in the set");
  c->add_option("--along", a.along,
                "check along the solutions from this initial state (repeatable) instead of on samples of C and D");
  c->add_option("--tspan", a.tspan, "--along: T0,T1 (default 0,20)");
  add_value_option(*c, "--dt", a.dt, "--along, relay inclusions: Moreau step (default 1e-3)");
  c->add_option("--moreau-variant", a.moreau_variant, "--along, relay inclusions: algorithm1, prox or theta")
      ->check(CLI::IsMember(declared_choices("--moreau-variant")));  // run's choices (run_option_schema.hpp)
  add_nonnegative_option(*c, "--rtol", a.rtol, "--along, other models: CVODE rtol (default 1e-10)");
  add_nonnegative_option(*c, "--atol", a.atol, "--along, other models: CVODE atol (default 1e-12)");
  c->add_option("--box", a.box,
                "NAME=LO,HI (repeatable): the box of that component for the samples and the proof, in place of the "
                "certificate's");
  add_boolean_flag(*c, "--prove", a.prove,
                   "decide the conditions on all of C and D in the box with rigorous arithmetic, from the model's "
                   "declared piecewise-affine data (verdict proved, fails or undecided; --tolerance is absolute)");
  add_value_option(*c, "--prove-boxes", a.prove_boxes,
                   "--prove: cells examined per region before it is left undecided (default 400000)");
  add_memory_budget_option(*c, a.memory_budget);
  return c;
}

int run_check(const CheckArguments& a, std::ostream& out) {
  if (a.samples <= 0) throw InvalidArgument("--samples must be > 0");
  if (a.prove_boxes <= 0) throw InvalidArgument("--prove-boxes must be > 0");
  if (a.prove && !a.along.empty())
    throw InvalidArgument("--prove decides the conditions on C and D, not along solutions: not with --along");
  parse_time_span(a.tspan);  // refused here too when --along does not read it
  const plugin::CertificateEntry* e = models::find_certificate(a.lyapunov);
  if (!e) throw InvalidArgument("unknown certificate '" + a.lyapunov + "' (known: " + known_certificates() + ")");
  const std::string model_name = models::canonical_model_name(a.model);
  std::vector<std::string> stated_for;
  for (const auto& m : e->models) stated_for.push_back(models::canonical_model_name(m));
  if (std::find(stated_for.begin(), stated_for.end(), model_name) == stated_for.end()) {
    std::string known;
    for (const auto& m : e->models) known += (known.empty() ? "" : ", ") + m;
    throw InvalidArgument("--lyapunov " + a.lyapunov + " is stated for " + known + ", not for " + a.model);
  }
  auto model = models::make_model(model_name);
  model->set_parameters(parameter_assignments(a.params, "--param"));  // all, then one validation
  Box box_check{std::vector<double>(static_cast<std::size_t>(model->dim())),
                std::vector<double>(static_cast<std::size_t>(model->dim()))};
  apply_box_overrides(a.box, model->component_names(), box_check);  // refused here too with --along
  // The samples of C and of D are held at once, dim doubles each, before
  // the sampler reserves them (and before 1000 · samples, its attempt cap,
  // could overflow).
  check_memory_budget("check: --samples " + std::to_string(a.samples) + " in C and in D", 2.0 * double(a.samples),
                      8.0 * model->dim(), a.memory_budget);
  // User code runs before any sample is checked too: the certificate's
  // binding to the model, a plugin's sampling and projection, the sets'
  // atoms while C and D are sampled. Its InvalidArgument is a refusal (exit
  // 2, as everywhere); anything else is verdict model_error, no sample
  // checked (a throw at a sample is check_flow's and check_jump's own).
  try {
    const Certificate V = bound_certificate(*e, *model, model_name);
    if (!a.along.empty()) return along_check_report(a, *model, V, out);
    Sampling s = sampling_of(a, *e, *model, V);
    apply_box_overrides(a.box, model->component_names(), s.box);
    const SurfaceVelocities on_surface =
        e->along_solutions_on_switching_surface ? SurfaceVelocities::solutions : SurfaceVelocities::all;
    if (a.prove) {
      FlowCheckOptions absolute;
      absolute.tolerance = a.tolerance;
      absolute.rate = s.rate;
      absolute.on_surface = on_surface;
      const ProveSetting ps{.entry = *e,
                            .V = V,
                            .box = s.box,
                            .projection = [&s](const StateSet& set) { return s.projector.of(set, s.box); },
                            .rate = s.proof_rate,
                            .rate_undeclared = s.rate && !s.proof_rate.form && s.proof_rate.times_V == 0.0,
                            .flow_options = absolute,
                            .rate_text = s.rate_text};
      return prove_check_report(a, *model, ps, out);
    }
    const FlowCheckOptions fo{.tolerance = a.tolerance, .rate = s.rate, .relative = true, .on_surface = on_surface};
    return sample_check_report(a, *model, V, fo, s.box, s.projector, s.rate_text, out);
  } catch (const InvalidArgument&) {
    throw;
  } catch (...) {
    return model_error_before_samples(a, *model, current_exception_message(), out);
  }
}

}  // namespace hybridsim
