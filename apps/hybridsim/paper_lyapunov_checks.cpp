#include "hybridsim/paper_lyapunov_checks.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "hybrid/errors.hpp"
#include "hybrid/models/registry.hpp"

#include "hybridsim/certify_command.hpp"
#include "hybridsim/check_command.hpp"
#include "hybridsim/paper_format.hpp"

namespace hybridsim::paper {

namespace {

namespace hv = hybrid::verification;

// Is the flow counterexample of Vinf37 in the exception the paper states
// (q = 0, v = 0, Finf < |phi| < Fs)?
bool in_stated_exception(const CertificateClaim& c, const json& x) {
  if (std::string(c.certificate) != "Vinf37" || !x.is_array() || x.size() < 4) return false;
  const double phi = std::abs(x[1].get<double>()), Finf = 1.0 / 3.0, Fs = 1.0;
  return x[3].get<double>() == 0.0 && x[2].get<double>() == 0.0 && phi > Finf && phi < Fs;
}

void sampled_table_header(const SampledCheckSettings& s, std::ostringstream& md) {
  md << "## Lyapunov checks on samples of C and D\n\n"
     << "Each row is `hybridsim check MODEL --lyapunov NAME --samples " << s.samples << " --seed " << s.seed
     << "` (flow: sup of (<dV, f> + c v^2) / (1 + sum |terms|) on samples of C, c = 2 (kp kd - ki) = 30.4; jump: sup "
        "of "
        "(V(g) - V(x)) / (1 + |V(x)|) on samples of D, jump samples with seed + 1; flow refined: the largest "
        "violation a local search in C from the worst samples finds; verdict: all <= 1e-9). Parameters "
        "of "
        "Table 1, delta = 0.01. 'paper' is what the paper's statement implies for that check, with the analysis of the "
        "set where it differs (below the table). 'proof': `hybridsim check MODEL --lyapunov NAME --prove`, the same "
        "conditions decided on all of C and D in the box [-3, 3] (tau in [0, 2 delta], modes enumerated) with "
        "rigorous arithmetic (absolute tolerance 1e-9), with the counterexample's value and state where it "
        "fails. 'synthesised': `hybridsim certify MODEL`, a certificate of the model searched by semidefinite "
        "programming (CSDP) in the piecewise-quadratic family and proved (found), or none in the family "
        "(infeasible, with the residual of CSDP's Farkas certificate).\n\n"
     << "| certificate | model | paper | verdict | flow worst | at (state) | flow refined | jump worst | at (state) "
        "| samples | agrees | proof on the whole box | certificate synthesised for the model |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

// `hybridsim check MODEL --lyapunov NAME --prove`: proved, fails (with the
// counterexample), undecided, or not available (the model declares no
// piecewise-affine data: the Stribeck loops). The declaration is compared
// with the model on `samples` samples of each set first.
json proof_of(const CertificateClaim& c, long samples) {
  CheckArguments a;
  a.model = c.model;
  a.lyapunov = c.certificate;
  a.samples = samples;
  a.prove = true;
  std::ostringstream out;
  try {
    run_check(a, out);
  } catch (const hybrid::InvalidArgument& e) {
    return {{"result", "not available"}, {"reason", e.what()}};
  }
  const json r = json::parse(out.str());
  json p{{"result", r.at("verdict")}, {"tolerance", r.at("tolerance")}};
  for (const char* k : {"flow", "jump"}) {
    if (r.at(k).is_null()) continue;
    const json& q = r.at(k);
    json cond{{"result", q.at("verdict")}, {"boxes", q.at("boxes")}, {"undecided_volume", q.at("undecided_volume")}};
    if (q.contains("counterexample")) {
      cond["counterexample"] = q["counterexample"]["state"];
      cond["value"] = q["counterexample"]["value"];
    }
    p[k] = cond;
  }
  return p;
}

// `hybridsim certify MODEL`: a certificate of the model searched by SDP and
// proved (found), none in the family (infeasible), or not available (the
// model declares no certificate search: the relay loops, (33), the
// Stribeck loops).
json synthesis_of(const CertificateClaim& c) {
  CertifyArguments a;
  a.model = c.model;
  std::ostringstream out;
  try {
    run_certify(a, out);
  } catch (const hybrid::InvalidArgument& e) {
    return {{"result", "not available"}, {"reason", e.what()}};
  }
  const json r = json::parse(out.str());
  json s{{"result", r.at("verdict")}, {"family", r.at("family")}, {"csdp_status", r["sdp"].at("csdp_status")}};
  if (r.contains("proved")) s["proved"] = r["proved"];
  if (r["sdp"].contains("farkas_residual")) s["farkas_residual"] = r["sdp"]["farkas_residual"];
  if (r["sdp"].contains("relaxation")) s["relaxation"] = r["sdp"]["relaxation"];
  // The first slip piece's (σ, φ, v) block times c against P of (25b): the
  // least certificate with decay v² is P (25b) / c there (the Lyapunov
  // equation's solution).
  if (r.contains("certificate")) {
    std::map<std::string, double> p;
    for (const auto& info : hybrid::models::make_model(c.model)->parameters()) p[info.name] = info.value;
    const double kp = p.at("kp"), ki = p.at("ki"), kd = p.at("kd"), rate = 2.0 * (kp * kd - ki);
    const double P25[3][3] = {{kd / ki, 0.0, -1.0}, {0.0, 1.0, 0.0}, {-1.0, 0.0, kp}};
    const json& H = r["certificate"][0]["H"];
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(rate * H[i][j].get<double>() - P25[i][j]));
    }
    s["slip_region"] = r["certificate"][0]["region"];
    s["c_times_P_minus_P25"] = worst;
  }
  return s;
}

std::string synthesis_cell(const json& s) {
  const std::string result = s.at("result").get<std::string>();
  if (result == "not available") return "not available (no certificate search declared)";
  if (result == "found") {
    return "**found**, " + std::string(s.value("proved", false) ? "proved" : "not proved") +
           (s.contains("c_times_P_minus_P25")
                ? "; largest entry of c P - P(25b): " + fmt3_or_dash(s["c_times_P_minus_P25"]) + " on " +
                      s["slip_region"].get<std::string>()
                : std::string());
  }
  if (result == "infeasible") return "**infeasible** (Farkas residual " + fmt3_or_dash(s["farkas_residual"]) + ")";
  return "**" + result + "**";
}

std::string proof_cell(const json& p) {
  const std::string result = p.at("result").get<std::string>();
  if (result == "not available") return "not available (no piecewise-affine data)";
  std::string cell = "**" + result + "**";
  for (const char* k : {"flow", "jump"}) {
    if (p.contains(k) && p[k].contains("counterexample")) {
      cell +=
          ", " + std::string(k) + " " + fmt3_or_dash(p[k]["value"][0]) + " at " + fmt_json_vec(p[k]["counterexample"]);
    }
  }
  return cell;
}

// Runs `hybridsim check` for one pairing into e (the row of numbers.json)
// and its table row; throws what run_check throws.
void sampled_check(const CertificateClaim& c, const SampledCheckSettings& s, json& e, std::ostringstream& md) {
  CheckArguments a;
  a.model = c.model;
  a.lyapunov = c.certificate;
  a.samples = s.samples;
  a.seed = s.seed;
  std::ostringstream out;
  run_check(a, out);
  const json r = json::parse(out.str());
  const std::string verdict = r.at("verdict").get<std::string>();
  e["verdict"] = verdict;
  e["flow_worst"] = r.at("flow_max");
  e["flow_counterexample"] = r.at("flow_counterexample");
  e["flow_samples"] = r.at("flow_samples");
  e["jump_worst"] = r.at("jump_max");
  e["jump_counterexample"] = r.at("jump_counterexample");
  e["jump_samples"] = r.at("jump_samples");
  // The local search from the worst samples (check_refinement.hpp).
  for (const char* k : {"flow", "jump"}) {
    const std::string key = std::string(k) + "_refined";
    if (r.contains(key)) e[key] = {{"worst", r[key]["value"]}, {"state", r[key]["state"]}, {"mode", r[key]["mode"]}};
  }
  if (r["jump_samples"].get<long>() == 0) {  // no jump set: nothing to report
    e.erase("jump_worst");
    e.erase("jump_counterexample");
  }
  e["rate"] = r.at("rate");
  e["tolerance"] = r.at("tolerance");
  const bool agrees = verdict == c.expects;
  e["agrees_with_paper"] = agrees;
  e["analysis_expects"] = c.implied();
  if (c.analysis) e["analysis"] = c.analysis;
  e["agrees_with_analysis"] = verdict == c.implied();
  if (std::string(c.certificate) == "Vinf37")
    e["counterexample_in_stated_exception"] = in_stated_exception(c, r["flow_counterexample"]);
  e["proof"] = proof_of(c, std::min<long>(s.samples, 20000));
  e["synthesis"] = synthesis_of(c);
  const std::string expected =
      c.analysis_expects ? std::string(c.expects) + " (analysis: " + c.analysis_expects + ")" : c.expects;
  md << "| " << c.certificate << " | " << c.model << " | " << expected << " | **" << verdict << "** | "
     << fmt3_or_dash(r["flow_max"]) << " | " << fmt_json_vec(r["flow_counterexample"]) << " | "
     << (r.contains("flow_refined")
             ? fmt3_or_dash(r["flow_refined"]["value"]) + " at " + fmt_json_vec(r["flow_refined"]["state"])
             : std::string("—"))
     << " | " << fmt3_or_dash(r["jump_max"]) << " | " << fmt_json_vec(r["jump_counterexample"]) << " | "
     << r["flow_samples"].dump() << " + " << r["jump_samples"].dump() << " | " << (agrees ? "yes" : "**no**") << " | "
     << proof_cell(e["proof"]) << " | " << synthesis_cell(e["synthesis"]) << " |\n";
}

}  // namespace

// V (25) is Lyapunov-like only with Coulomb friction (Props. 1, 3); with
// Stribeck friction the plain and the Coulomb-reset loops hunt (Figs. 8,
// 20), so no decrease holds there. (37) holds "except for the flowing
// intervals in C_stick when |phi| in (Finf, Fs)" (Section 6.1).
const std::vector<CertificateClaim>& certificate_claims() {
  static const std::vector<CertificateClaim> c{
      {"V25", "pid-coulomb", "Prop. 1: V non-increasing along (17), <grad V, f> = -c v^2 off v = 0 (26)", "holds"},
      {"V25", "reset-pid-coulomb", "Prop. 3: Prop. 1 along (30) and V(g(x)) <= V(x) on D", "holds"},
      {"V25", "pid-stribeck", "no claim: hunting (Sections 3.2, 6.1, Fig. 8)", "fails"},
      {"V25", "reset-pid-coulomb-stribeck", "no claim: (30) does not remove hunting (Section 6.2, Fig. 20)", "fails"},
      {"Vbar27", "hdelta-coulomb", "Prop. 2: (28a) <grad Vbar, f> = -c v^2 on C, (28b) Vbar(g) <= Vbar on D", "holds"},
      {"Vhat35", "hdelta-reset-coulomb-shifted",
       "(35a) <grad Vhat, f> = -c v^2 on C_slip and C_stick, (35b) Vhat(g) <= Vhat on D", "holds", "fails",
       "in C_stick (33c) has v' = 0 and phihat' = sigma, so <grad Vhat, f> = 2 sigma phihat, > 0 = -c v^2 wherever "
       "sigma phihat > 0: (35a) fails on part of C_stick"},
      {"Vinf37", "hdelta-stribeck-limit",
       "Section 6.1: (28) holds except when flowing in C_stick with |phi| in (Finf, Fs)", "fails"},
      {"Ve47", "hdelta-reset-stribeck", "Prop. 4: Clarke derivative <= -c v^2 on C, Ve(g_p) <= Ve on each D_p",
       "holds"}};
  return c;
}

json sampled_lyapunov_checks(const SampledCheckSettings& s, Report& rep) {
  json all = json::array();
  auto& md = rep.md();
  sampled_table_header(s, md);
  for (const auto& c : certificate_claims()) {
    json e{{"certificate", c.certificate},     {"model", c.model},
           {"paper_statement", c.statement},   {"paper_expects", c.expects},
           {"samples_per_set", s.samples},     {"seed", s.seed},
           {"solver", "none (sampled states)"}};
    try {
      sampled_check(c, s, e, md);
    } catch (const std::exception& ex) {
      e["verdict"] = "error";
      e["error"] = ex.what();
      e["agrees_with_paper"] = false;
      e["agrees_with_analysis"] = false;
      md << "| " << c.certificate << " | " << c.model << " | " << c.expects << " | error: " << ex.what()
         << " | | | | | | no | | |\n";
    }
    all.push_back(e);
  }
  md << "\n";
  for (const auto& c : certificate_claims()) {
    if (c.analysis) md << "- Analysis, " << c.certificate << " on `" << c.model << "`: " << c.analysis << ".\n";
  }
  md << "\n";
  return all;
}

json along_solution_check(const AlongSolutionCheck& c, std::span<const hybrid::HybridArc> arcs,
                          const hv::StateFunction& V) {
  double scale = 0.0;
  for (const auto& a : arcs) scale = std::max(scale, V(a.x(0)));
  if (!(scale > 0.0)) scale = 1.0;
  const auto r = hv::check_along_arcs(arcs, V,
                                      {.flow_tolerance = c.tolerance,
                                       .jump_tolerance = c.tolerance,
                                       .scale = scale,
                                       .flow_allowance = c.flow_allowance,
                                       .jump_allowance = c.jump_allowance});
  const std::string verdict = r.undecided() ? "undecided" : r.holds() ? "holds" : "fails";
  const auto where = [&](const hv::CheckReport& cr, const hv::ArcStep& at) {
    if (cr.samples == 0) return json(nullptr);
    return json{{"initial_condition", at.arc + 1},
                {"t", at.t},
                {"j", at.j},
                {"state", cr.counterexample},
                {"rise", finite_or_null(at.rise)},
                {"allowance", at.allowance}};
  };
  const auto worst = [](const hv::CheckReport& cr) {
    return cr.samples > 0 ? finite_or_null(cr.worst) : json(nullptr);
  };
  json e{{"certificate", c.certificate},
         {"figure", c.figure},
         {"model", c.model},
         {"solver", c.solver},
         {"paper_expects", c.paper_expects},
         {"note", c.note},
         {"verdict", verdict},
         {"agrees_with_paper", verdict == c.paper_expects},
         {"scale", scale},
         {"tolerance", c.tolerance},
         {"allowance", c.allowance},
         {"flow_worst_excess", worst(r.flow)},
         {"flow_where", where(r.flow, r.flow_at)},
         {"flow_steps", r.flow.samples},
         {"jump_worst_excess", worst(r.jump)},
         {"jump_where", where(r.jump, r.jump_at)},
         {"jump_steps", r.jump.samples}};
  if (c.incomparable) e["steps_without_allowance"] = *c.incomparable;
  for (const char* k : {"flow", "jump"}) {  // no such steps: nothing to report
    if (e[std::string(k) + "_steps"].get<long>() == 0) {
      e.erase(std::string(k) + "_worst_excess");
      e.erase(std::string(k) + "_where");
    }
  }
  return e;
}

void along_solution_table(const json& checks, std::ostringstream& md) {
  md << "## Lyapunov checks along the figures' solutions\n\n"
     << "Largest increase of V between consecutive samples beyond what the data's own error allows for that step "
        "(the allowance: from rtol and atol for CVODE data, from the recomputed steps' second differences for Moreau "
        "data; docs/numerics.md), "
        "divided by the largest V at the initial states (verification `check_along_arcs`), flow steps and jump "
        "steps apart; verdict: both <= tolerance (V's rounding).\n\n"
     << "| certificate | figure | model, solver | paper | verdict | flow excess | rise, allowance | at (IC, t, state) "
        "| jump excess | at (IC, t, state) | agrees |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto at = [](const json& w) {
    if (w.is_null()) return std::string("—");
    return "IC " + w["initial_condition"].dump() + ", t = " + fmt(w["t"].get<double>(), 5) + ", " +
           fmt_json_vec(w["state"]);
  };
  const auto rise = [](const json& w) {
    if (w.is_null()) return std::string("—");
    return fmt3_or_dash(w["rise"]) + ", " + fmt3_or_dash(w["allowance"]);
  };
  for (const auto& c : checks) {
    const json fw = c.value("flow_where", json()), jw = c.value("jump_where", json());
    md << "| " << c["certificate"].get<std::string>() << " | " << c["figure"].get<std::string>() << " | `"
       << c["model"].get<std::string>() << "`, " << c["solver"].get<std::string>() << " | "
       << c["paper_expects"].get<std::string>() << " | **" << c["verdict"].get<std::string>() << "** | "
       << fmt3_or_dash(c.value("flow_worst_excess", json())) << " | " << rise(fw) << " | " << at(fw) << " | "
       << fmt3_or_dash(c.value("jump_worst_excess", json())) << " | " << at(jw) << " | "
       << (c["agrees_with_paper"].get<bool>() ? "yes" : "**no**") << " |\n";
  }
  md << "\n";
  std::set<std::string> allowances;
  for (const auto& c : checks) allowances.insert(c["allowance"].get<std::string>());
  md << "Allowances and tolerance: ";
  for (const auto& a : allowances) md << a << "; ";
  md << "the tolerance " << fmt3_or_dash(checks.empty() ? json() : checks[0]["tolerance"])
     << " of V(x0) is V's rounding.\n";
  md << "\n";
  for (const auto& c : checks) {
    if (!c["note"].get<std::string>().empty()) {
      md << "- " << c["certificate"].get<std::string>() << " / " << c["figure"].get<std::string>() << ": "
         << c["note"].get<std::string>() << "\n";
    }
  }
  md << "\n";
}

}  // namespace hybridsim::paper
