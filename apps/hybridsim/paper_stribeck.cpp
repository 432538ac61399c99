#include "hybridsim/paper_stribeck.hpp"

#include <algorithm>
#include <cmath>

#include "hybrid/arc_operations.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybridsim/paper_arc_measures.hpp"
#include "hybridsim/paper_certificate_values.hpp"
#include "hybridsim/paper_format.hpp"

namespace hybridsim::paper {

namespace {

namespace hm = hybrid::models;
using hybrid::HybridArc;

struct StribeckFigures {
  Figure f5, f8, f19, f20, f21, f24, fcl;
};

StribeckFigures stribeck_figures(const PaperRun& run) {
  const Settings& s = run.s;
  const std::vector<std::string> xnames{"sigma", "phi", "v"};
  std::vector<std::vector<double>> sic, sic39;
  for (double sg : stribeck_sigma0()) {
    sic.push_back(to_std(stribeck_initial_state(sg, run.pa)));
    sic39.push_back({sic.back()[0], sic.back()[1], 0.0, 1.0});
  }
  return {
      {"fig05", "Fig. 5: PID with Stribeck friction, no resets (hunting): s - r, v and u_PID against t.",
       "pid-stribeck", s.moreau(), sic, xnames},
      {"fig08", "Fig. 8: the solutions of Fig. 5 in the coordinates (16), and |x|_A (hunting).", "pid-stribeck",
       s.moreau(), sic, xnames},
      {"fig19",
       "Fig. 19: Vbar_inf (37) along the solutions of the limit automaton (23)+(36) (the steepest Stribeck curve of "
       "Fig. "
       "17), with q, phi and sigma (q0 = 0, tau0 = 2 delta).",
       "hdelta-stribeck-limit", kCvode, sic, xnames},
      {"fig20",
       "Fig. 20: the Coulomb reset law (30) on the Stribeck plant, (38): sigma and Vbar_inf (37) evaluated with q = "
       "sign v "
       "(tau0 = 2 delta).",
       "reset-pid-coulomb-stribeck", s.moreau(), sic, xnames},
      {"fig21",
       "Fig. 21: the two-step reset PID (39) with (41)-(42) from the initial conditions of Fig. 8 (b0 = 1), and |x|_A.",
       "reset-pid-stribeck",
       s.moreau(),
       sic39,
       {"sigma", "phi", "v", "b"}},
      {"fig24",
       "Fig. 24: Vbar (27) (on the subcomponent (sigma, phi, v, q, tau)) and Vbar_e (47) along the solutions of (44) "
       "that "
       "represent those of Fig. 21 (initial q, tau: the Lemma 7 match).",
       "hdelta-reset-stribeck",
       kCvode,
       {},
       {"sigma", "phi", "v", "b", "q", "tau"}},
      {"clegg48",
       "Not a paper figure (Fig. 28 is experimental): the Clegg integrator with dwell time (48) on the Stribeck plant, "
       "simulated from the initial conditions of Fig. 8 (tau0 = 0).",
       "clegg-pid", s.moreau(), sic, xnames},
  };
}

hm::PidLoop stribeck_pid() {
  hm::PidLoop pid;
  pid.stribeck = true;
  return pid;
}

// PID (17) (Figs. 5, 8), the limit automaton (23)+(36) from q0 = 0, tau0 =
// 2 delta (Fig. 19) and the Coulomb reset law on the Stribeck plant (38)
// from tau0 = 2 delta (Fig. 20).
void hunting_loops(PaperRun& run, StribeckFigures& f, StribeckSolutions& sol, const hybrid::Vec<3>& x0,
                   const std::string& n) {
  const Settings& s = run.s;
  const double tau0 = 2.0 * run.pa.delta;
  const HybridArc rp = moreau_arc(stribeck_pid(), x0, s.T, s);
  run.rep.add_arc(f.f8, rp, "fig08_" + n + ".csv");
  sol.pid17.push_back(rp);
  run.rep.add_arc(f.f5, physical(rp, run.pa), "fig05_" + n + ".csv");
  hm::HdeltaCoulomb limit;
  limit.slip_friction_is_Finf = true;
  const HybridArc lim = automaton_arc(limit, hybrid::Vec<5>{x0[0], x0[1], x0[2], 0.0, tau0}, s.T);
  sol.limit23.push_back(lim);
  run.rep.add_arc(f.f19,
                  derived(lim, {"V", "q", "phi", "sigma"},
                          [&](auto x, auto y) {
                            y[0] = V37(x);
                            y[1] = x[3];
                            y[2] = x[1];
                            y[3] = x[0];
                          }),
                  "fig19_Vinf37_" + n + ".csv");
  hm::ResetPidLoop r38;
  r38.stribeck = true;
  const HybridArc a38 = moreau_arc(r38, hybrid::Vec<4>{x0[0], x0[1], x0[2], tau0}, s.T, s);
  sol.coulomb_reset38.push_back(a38);
  run.rep.add_arc(f.f20,
                  derived(a38, {"sigma", "V"},
                          [&](auto x, auto y) {
                            y[0] = x[0];
                            y[1] = Vinf_of_loop(x);
                          }),
                  "fig20_" + n + ".csv");
}

// The two-step reset PID (39) from b0 = 1 (Fig. 21), its automaton (44)
// from the Lemma 7 match (q0, tau0), else q0 = 0, tau0 = 2 delta (Fig. 24),
// and the Clegg integrator (48) from tau0 = 0: numbers.json["distA_39_48"].
json reset_laws(PaperRun& run, StribeckFigures& f, StribeckSolutions& sol, const hybrid::Vec<3>& x0,
                const json& matched, const std::string& n) {
  const Settings& s = run.s;
  const HybridArc r39 = moreau_arc(hm::TwoStepResetPid{}, hybrid::Vec<4>{x0[0], x0[1], x0[2], 1.0}, s.T_conv, s);
  run.rep.add_arc(f.f21, r39, "fig21_" + n + ".csv");
  double q0 = 0.0, tau0 = 2.0 * run.pa.delta;
  if (matched.is_object()) {
    q0 = matched["q"].get<double>();
    tau0 = matched["tau"].get<double>();
  }
  const hybrid::Vec<6> xi0{x0[0], x0[1], x0[2], 1.0, q0, tau0};
  f.f24.initial_conditions.push_back(to_std(xi0));
  const HybridArc a44 = automaton_arc(hm::HdeltaResetStribeck{}, xi0, s.T);
  sol.hdelta44.push_back(a44);
  run.rep.add_arc(f.f24,
                  derived(a44, {"Vbar", "Ve"},
                          [&](auto x, auto y) {
                            y[0] = V27_of_44(x);
                            y[1] = V47(x);
                          }),
                  "fig24_" + n + ".csv");
  const HybridArc r48 = moreau_arc(hm::CleggPid{}, hybrid::Vec<4>{x0[0], x0[1], x0[2], 0.0}, s.T_conv, s);
  run.rep.add_arc(f.fcl, r48, "clegg48_" + n + ".csv");
  return {{"x0", to_std(x0)},
          {"solver", "Moreau prox"},
          {"h", s.h},
          {"reset_pid_39",
           {{"model", "reset-pid-stribeck"},
            {"b0", 1.0},
            {"distA_t50", dist_at(r39, 50.0)},
            {"distA_t100", dist_at(r39, 100.0)},
            {"resets", r39.jump_count()}}},
          {"clegg_48",
           {{"model", "clegg-pid"},
            {"tau0", 0.0},
            {"distA_t50", dist_at(r48, 50.0)},
            {"distA_t100", dist_at(r48, 100.0)},
            {"resets", r48.jump_count()}}}};
}

// Hunting amplitude and period of s − r = −σ/k_i over [100, 200] (the limit
// cycle; a separate, longer run). Period: the mean time between upward zero
// crossings of σ.
json hunting_row(const hybrid::Vec<3>& x0, const hm::FrictionPidParameters& pa) {
  const auto hunt =
      hybrid::simulate_moreau(stribeck_pid(), x0, hybrid::Horizon{.t = 200.0}, {.h = 1e-3, .sample_every = 10});
  const auto late = hybrid::restrict_t(hunt.simulation.arc, 100.0, 200.0);
  double amp = 0.0;
  std::vector<double> ups;
  for (std::size_t q = 0; q < late.size(); ++q) {
    amp = std::max(amp, std::abs(late.x(q)[0]) / pa.ki);
    if (q && late.x(q - 1)[0] < 0.0 && late.x(q)[0] >= 0.0) ups.push_back(late.t(q));
  }
  const double period = ups.size() >= 2 ? (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1) : NAN;
  return {{"x0", to_std(x0)},         {"model", "pid-stribeck"},    {"solver", "Moreau prox"},         {"h", 1e-3},
          {"window", {100.0, 200.0}}, {"amplitude_s_minus_r", amp}, {"period", finite_or_null(period)}};
}

void draw_stribeck_figures(Report& rep, StribeckFigures& f) {
  rep.open_figure(f.f5);
  rep.draw(f.f5, "t", "s_minus_r,v,u_pid", "t", "s - r, v, u_PID");
  rep.open_figure(f.f8);
  rep.draw(f.f8, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(f.f8, "logdist", "", "logdist", "log10 |x|_A");
  rep.open_figure(f.f19);
  rep.draw(f.f19, "t", "V,q,phi,sigma", "t", "Vbar_inf, q, phi, sigma");
  rep.open_figure(f.f20);
  rep.draw(f.f20, "t", "sigma,V", "t", "sigma and Vbar_inf (37)");
  rep.open_figure(f.f21);
  rep.draw(f.f21, "t", "sigma,phi,v,b", "t", "sigma, phi, v, b");
  rep.draw(f.f21, "logdist", "", "logdist", "log10 |x|_A");
  rep.open_figure(f.f24);
  rep.draw(f.f24, "t", "Vbar,Ve", "t", "Vbar (27) and Vbar_e (47)");
  rep.draw(f.f24, "logdist", "Ve", "logVe", "log10 Vbar_e (47)");
  rep.open_figure(f.fcl);
  rep.draw(f.fcl, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(f.fcl, "logdist", "", "logdist", "log10 |x|_A");
}

void stribeck_tables(PaperRun& run, const json& hunting, const json& conv) {
  auto& md = run.md();
  md << "Hunting with plain PID (pid-stribeck, Moreau prox, h = 1e-3, over [100, 200]; amplitude = max |s - r|, period "
        "= mean "
        "time between upward zero crossings of sigma):\n\n| x0 | amplitude | period |\n|---|---|---|\n";
  for (const auto& e : hunting) {
    md << "| " << fmt_json_vec(e["x0"]) << " | " << json_num(e["amplitude_s_minus_r"]) << " | " << json_num(e["period"])
       << " |\n";
  }
  md << "\n|x|_A at t = 50 and 100 (" << run.s.moreau() << "):\n\n"
     << "| x0 | (39) t = 50 | (39) t = 100 | (39) resets | (48) t = 50 | (48) t = 100 | (48) resets "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& e : conv) {
    md << "| " << fmt_json_vec(e["x0"]) << " | " << json_num(e["reset_pid_39"]["distA_t50"]) << " | "
       << json_num(e["reset_pid_39"]["distA_t100"]) << " | " << e["reset_pid_39"]["resets"].dump() << " | "
       << json_num(e["clegg_48"]["distA_t50"]) << " | " << json_num(e["clegg_48"]["distA_t100"]) << " | "
       << e["clegg_48"]["resets"].dump() << " |\n";
  }
  md << "\nEqual values at t = 50 and 100 mean the solution sticks through [50, 100]: in stick |x|_A = |sigma| and phi "
        "ramps "
        "at the rate sigma, so the stick phases grow as |sigma| shrinks (the non-exponential convergence of Section "
        "6.3).\n\n";
}

}  // namespace

StribeckSolutions stribeck_section(PaperRun& run, const LemmaRuns& lemmas) {
  run.rep.progress("Stribeck friction: PID (17), (23)+(36), (38), (39), (44), (48) (Figs. 5, 8, 19, 20, 21, 24)");
  StribeckFigures f = stribeck_figures(run);
  StribeckSolutions sol;
  json hunting = json::array(), conv = json::array();
  const auto& sig0 = stribeck_sigma0();
  for (std::size_t i = 0; i < sig0.size(); ++i) {
    const std::string n = std::to_string(i);
    const hybrid::Vec<3> x0 = stribeck_initial_state(sig0[i], run.pa);
    hunting_loops(run, f, sol, x0, n);
    conv.push_back(reset_laws(run, f, sol, x0, lemmas.matched7[i], n));
    hunting.push_back(hunting_row(x0, run.pa));
  }
  run.numbers["hunting_pid_stribeck"] = hunting;
  run.numbers["distA_39_48"] = conv;
  run.md() << "## Stribeck friction\n\n";
  draw_stribeck_figures(run.rep, f);
  stribeck_tables(run, hunting, conv);
  for (const Figure* fig : {&f.f5, &f.f8, &f.f19, &f.f20, &f.f21, &f.f24, &f.fcl}) run.add_figure(*fig);
  return sol;
}

}  // namespace hybridsim::paper
