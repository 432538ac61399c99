#include "hybridsim/paper_coulomb.hpp"

#include <algorithm>
#include <cmath>

#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/verification/convergence_metrics.hpp"
#include "hybridsim/paper_arc_measures.hpp"
#include "hybridsim/paper_certificate_values.hpp"
#include "hybridsim/paper_format.hpp"
#include "hybridsim/paper_shifted_representation.hpp"

namespace hybridsim::paper {

namespace {

namespace hm = hybrid::models;
using hybrid::HybridArc;

struct CoulombFigures {
  Figure f4, f7, f10, f12, f13, f14, f16;
};

CoulombFigures coulomb_figures(const Settings& s) {
  const std::vector<std::string> xnames{"sigma", "phi", "v"};
  std::vector<std::vector<double>> cic;
  for (const auto& x : coulomb_initial_conditions()) cic.push_back(to_std(x));
  return {
      {"fig04", "Fig. 4: PID with Coulomb friction, no resets: s - r, v and u_PID against t.", "pid-coulomb",
       s.moreau(), cic, xnames},
      {"fig07", "Fig. 7: the solutions of Fig. 4 in the coordinates (16), and the distance |x|_A of (19).",
       "pid-coulomb", s.moreau(), cic, xnames},
      {"fig10",
       "Fig. 10: V (25) along the solutions of Fig. 7 (17), Vbar (27) along the corresponding solutions of (23) "
       "(initial q, tau: the Lemma 3 match), and q of (23).",
       "pid-coulomb; hdelta-coulomb", s.moreau() + "; " + kCvode, cic, xnames},
      {"fig12",
       "Fig. 12: two pairs of solutions from the initial conditions 1 and 2 of Fig. 7: PID (17) (first two colours) "
       "and "
       "reset PID (30) (last two colours, same order).",
       "pid-coulomb; reset-pid-coulomb",
       s.moreau(),
       {cic[0], cic[1]},
       xnames},
      {"fig13", "Fig. 13: solutions of the reset PID (30) from the initial conditions of Fig. 7 (tau0 = 2 delta).",
       "reset-pid-coulomb", s.moreau(), cic, xnames},
      {"fig14",
       "Fig. 14: V (25) along the solutions of Fig. 13, log V, and the inter-reset times (height: time since the "
       "previous "
       "reset).",
       "reset-pid-coulomb", s.moreau(), cic, xnames},
      {"fig16",
       "Fig. 16: solutions of (33) representing those of Fig. 13, in the coordinates (33a) (phihat = phi - a Fs), and "
       "log Vhat (35). Each starts from the state of the Fig. 13 solution after its jumps at t = 0 (a = sign v, else "
       "the "
       "direction of the next slip: sign phi if |phi| > Fs, else sign sigma; q = sign v; tau = 2 delta), or, where "
       "(33) "
       "does not follow (30) from there (a stick entered without overshoot: (30) does not reset, (33) always does), "
       "right after the first reset of (30) (start times below).",
       "hdelta-reset-coulomb-shifted",
       kCvode,
       {},
       {"sigma", "phihat", "v", "q", "tau", "a"}},
  };
}

// The rows of numbers.json the Coulomb section fills.
struct CoulombRows {
  json settle = json::array(), resets = json::array(), decay = json::array();
};

// (17) from x0 (Figs. 4, 7, V (25) of Fig. 10) and (23) from the Lemma 3
// match (q0, tau0), else q0 = sign v0, tau0 = 2 delta (Vbar (27), q of Fig. 10).
void pid_and_hdelta(PaperRun& run, CoulombFigures& f, CoulombSolutions& sol, const hybrid::Vec<3>& x0,
                    const json& matched, const std::string& n) {
  const Settings& s = run.s;
  const HybridArc pid = moreau_arc(hm::PidLoop{}, x0, s.T, s);
  run.rep.add_arc(f.f7, pid, "fig07_" + n + ".csv");
  run.rep.add_arc(f.f4, physical(pid, run.pa), "fig04_" + n + ".csv");
  sol.pid17.push_back(pid);
  run.rep.add_arc(f.f10, derived(pid, {"V"}, [&](auto x, auto y) { y[0] = V25(x); }), "fig10_V25_" + n + ".csv");
  double q0 = sgn(x0[2]), tau0 = 2.0 * run.pa.delta;
  if (matched.is_object()) {
    q0 = matched["q"].get<double>();
    tau0 = matched["tau"].get<double>();
  }
  const HybridArc aut = automaton_arc(hm::HdeltaCoulomb{}, hybrid::Vec<5>{x0[0], x0[1], x0[2], q0, tau0}, s.T);
  sol.hdelta23.push_back(aut);
  run.rep.add_arc(f.f10,
                  derived(aut, {"V", "q"},
                          [&](auto x, auto y) {
                            y[0] = V27(x);
                            y[1] = x[3];
                          }),
                  "fig10_Vbar27_" + n + ".csv");
}

// (30) from (x0, 2 delta): Figs. 13 and 14, and its resets.
HybridArc reset_pid(PaperRun& run, CoulombFigures& f, CoulombSolutions& sol, CoulombRows& rows,
                    const hybrid::Vec<3>& x0, const std::string& n) {
  const Settings& s = run.s;
  const hybrid::Vec<4> r0{x0[0], x0[1], x0[2], 2.0 * run.pa.delta};
  const HybridArc rst = moreau_arc(hm::ResetPidLoop{}, r0, s.T, s);
  run.rep.add_arc(f.f13, rst, "fig13_" + n + ".csv");
  sol.reset30.push_back(rst);
  run.rep.add_arc(f.f14, derived(rst, {"V"}, [&](auto x, auto y) { y[0] = V25(x); }), "fig14_V25_" + n + ".csv");
  const auto jt = rst.jump_times();
  run.rep.add_arc(f.f14, inter_reset_arc(jt), "fig14_inter_reset_" + n + ".csv");
  rows.resets.push_back({{"model", "reset-pid-coulomb"},
                         {"solver", "Moreau prox"},
                         {"h", s.h},
                         {"x0", to_std(r0)},
                         {"horizon", s.T},
                         {"count", jt.size()},
                         {"reset_times", jt},
                         {"inter_reset_times", inter_reset_json(jt)}});
  return rst;
}

json fit_json(const LogFit& fit) {
  return {{"rate_per_unit_time", finite_or_null(fit.slope)},
          {"t_from", finite_or_null(fit.t_from)},
          {"t_to", finite_or_null(fit.t_to)},
          {"samples", fit.samples}};
}

// (33) representing the (30) solution rst (Fig. 16), and the fitted decay
// rates of ln V (25) along rst and ln Vhat (35) along (33), each from its
// first reset on. Returns where (33) starts.
double shifted_and_decay(PaperRun& run, CoulombFigures& f, CoulombSolutions& sol, CoulombRows& rows,
                         const HybridArc& rst, const hybrid::Vec<3>& x0, const std::string& n) {
  const Settings& s = run.s;
  const auto jt = rst.jump_times();
  const LogFit fit = fit_log_decay(rst, V25, jt.empty() ? 0.0 : jt.front(), 1e-14);
  ShiftedRun sh = shifted_representation(rst, s.T, std::min(20.0, s.T), run.pa);
  sh.row["h"] = s.h;
  sh.row["inclusion_solver"] = "Moreau prox";
  f.f16.initial_conditions.push_back(to_std(sh.x0));
  const HybridArc& hat = sh.hat;
  sol.shifted33.push_back(hat);
  run.rep.add_arc(f.f16, hat, "fig16_" + n + ".csv");
  run.rep.add_arc(f.f16, derived(hat, {"V"}, [&](auto x, auto y) { y[0] = V35(x); }), "fig16_Vhat35_" + n + ".csv");
  const auto jh = hat.jump_times();
  const LogFit fit_hat = fit_log_decay(hat, V35, jh.empty() ? sh.t0 : jh.front(), 1e-14);
  json along30 = fit_json(fit), along33 = fit_json(fit_hat);
  along30.update({{"model", "reset-pid-coulomb"}, {"solver", "Moreau prox"}, {"h", s.h}});
  along33.update({{"model", "hdelta-reset-coulomb-shifted"}, {"solver", kCvode}});
  rows.decay.push_back({{"x0", to_std(x0)}, {"V25_along_30", along30}, {"Vhat35_along_33", along33}});
  sol.conjecture1_rows.push_back(sh.row);
  return sh.t0;
}

// Settling needs long horizons (plain PID settles after ~2000 s from
// (2, 0, 0)): separate runs at h = 1e-3, decimated, cheap with prox.
json settling_row(const hybrid::Vec<3>& x0, const hm::FrictionPidParameters& pa) {
  const hybrid::Vec<4> r0{x0[0], x0[1], x0[2], 2.0 * pa.delta};
  const hybrid::MoreauOptions so{.h = 1e-3, .sample_every = 100, .set_tolerance = kMoreauSetTolerance};
  const auto pid_long = hybrid::simulate_moreau(hm::PidLoop{}, x0, hybrid::Horizon{.t = 5000.0}, so);
  const auto reset_long =
      hybrid::simulate_moreau(hm::ResetPidLoop{}, r0, hybrid::Horizon{.t = 500.0, .j = 1000000}, so);
  const double tp = hybrid::verification::settling_time(pid_long.simulation.arc, dist_A, 1e-3);
  const double tr = hybrid::verification::settling_time(reset_long.simulation.arc, dist_A, 1e-3);
  return {{"x0", to_std(x0)},
          {"pid", finite_or_null(tp)},
          {"reset_pid", finite_or_null(tr)},
          {"model_pid", "pid-coulomb"},
          {"model_reset", "reset-pid-coulomb"},
          {"solver", "Moreau prox"},
          {"resets_to_settle", resets_before(reset_long.simulation.arc, tr)},
          {"horizon_pid", 5000.0},
          {"horizon_reset", 500.0},
          {"h", 1e-3},
          {"threshold", 1e-3}};
}

std::vector<std::string> every_other(const std::vector<std::string>& v, std::size_t first) {
  std::vector<std::string> r;
  for (std::size_t i = first; i < v.size(); i += 2) r.push_back(v[i]);
  return r;
}

// Figs. 10, 14 and 16 interleave two kinds of CSV per initial condition.
void draw_coulomb_figures(Report& rep, CoulombFigures& f) {
  rep.open_figure(f.f4);
  rep.draw(f.f4, "t", "s_minus_r,v,u_pid", "t", "s - r, v, u_PID");
  rep.open_figure(f.f7);
  rep.draw(f.f7, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(f.f7, "logdist", "", "logdist", "log10 |x|_A");
  rep.draw(f.f7, "phase", "sigma,phi", "phase", "phase portrait (sigma, phi)");
  rep.open_figure(f.f10);
  rep.draw(f.f10, "logdist", "V", "V25", "log10 V (25) along (17)", every_other(f.f10.csv, 0));
  rep.draw(f.f10, "logdist", "V", "Vbar27", "log10 Vbar (27) along (23)", every_other(f.f10.csv, 1));
  rep.draw(f.f10, "t", "q", "q", "q of (23)", every_other(f.f10.csv, 1));
  rep.open_figure(f.f12);
  rep.draw(f.f12, "t", "sigma,phi,v", "t", "sigma, phi, v: PID and reset PID");
  rep.draw(f.f12, "logdist", "", "logdist", "log10 |x|_A: PID and reset PID");
  rep.open_figure(f.f13);
  rep.draw(f.f13, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(f.f13, "logdist", "", "logdist", "log10 |x|_A");
  rep.open_figure(f.f14);
  rep.draw(f.f14, "t", "V", "V", "V (25)", every_other(f.f14.csv, 0));
  rep.draw(f.f14, "logdist", "V", "logV", "log10 V (25)", every_other(f.f14.csv, 0));
  rep.draw(f.f14, "t", "inter_reset_time", "inter_reset", "inter-reset times", every_other(f.f14.csv, 1));
  rep.open_figure(f.f16);
  rep.draw(f.f16, "t", "sigma,phihat,v", "t", "sigma, phihat, v of (33)", every_other(f.f16.csv, 0));
  rep.draw(f.f16, "logdist", "V", "logVhat", "log10 Vhat (35) along (33)", every_other(f.f16.csv, 1));
}

void coulomb_tables(PaperRun& run, const CoulombRows& rows) {
  auto& md = run.md();
  md << "Settling times to |x|_A <= 1e-3 (pid-coulomb / reset-pid-coulomb, Moreau prox, h = 1e-3, horizons 5000 / "
        "500):\n\n"
     << "| x0 | PID (17) | reset PID (30) | resets until settled |\n|---|---|---|---|\n";
  for (const auto& e : rows.settle) {
    md << "| " << fmt_json_vec(e["x0"]) << " | " << json_num(e["pid"]) << " | " << json_num(e["reset_pid"]) << " | "
       << e["resets_to_settle"].dump() << " |\n";
  }
  md << "\nResets of (30) in the Fig. 13 window and fitted decay rates (least-squares slope of ln V from the first "
        "reset on, "
        "samples with V > 1e-14): V (25) along (30) (reset-pid-coulomb, "
     << run.s.moreau() << ") and Vhat (35) along (33) (hdelta-reset-coulomb-shifted, " << kCvode << "):\n\n"
     << "| x0 | resets in [0, " << run.s.T
     << "] | mean inter-reset time | slope ln V (30) | slope ln Vhat (33) |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < rows.resets.size(); ++k) {
    const auto& g = rows.resets[k]["inter_reset_times"];
    double mean = 0.0;
    for (const auto& x : g) mean += x.get<double>();
    mean = g.empty() ? NAN : mean / static_cast<double>(g.size());
    md << "| " << fmt_json_vec(rows.decay[k]["x0"]) << " | " << rows.resets[k]["count"].dump() << " | " << fmt(mean)
       << " | " << json_num(rows.decay[k]["V25_along_30"]["rate_per_unit_time"]) << " | "
       << json_num(rows.decay[k]["Vhat35_along_33"]["rate_per_unit_time"]) << " |\n";
  }
  md << "\n";
}

}  // namespace

CoulombSolutions coulomb_section(PaperRun& run, const LemmaRuns& lemmas) {
  run.rep.progress("Coulomb friction: PID (17), reset PID (30), (23), (33) (Figs. 4, 7, 10, 12, 13, 14, 16)");
  const auto& coulomb_x0 = coulomb_initial_conditions();
  CoulombFigures f = coulomb_figures(run.s);
  CoulombSolutions sol;
  CoulombRows rows;
  std::string start_times;
  for (std::size_t k = 0; k < coulomb_x0.size(); ++k) {
    const auto& x0 = coulomb_x0[k];
    const std::string n = std::to_string(k);
    pid_and_hdelta(run, f, sol, x0, lemmas.matched3[k], n);
    const HybridArc rst = reset_pid(run, f, sol, rows, x0, n);
    const double t0 = shifted_and_decay(run, f, sol, rows, rst, x0, n);
    start_times += (k ? ", " : "") + fmt(t0);
    rows.settle.push_back(settling_row(x0, run.pa));
  }
  f.f16.caption += " Start times: " + start_times + ".";
  f.f12.csv = {f.f7.csv[0], f.f7.csv[1], f.f13.csv[0], f.f13.csv[1]};
  run.numbers["settling_time_coulomb"] = rows.settle;
  run.numbers["resets_30_fig13"] = rows.resets;
  run.numbers["decay_rate_log_V"] = rows.decay;
  run.md() << "## Coulomb friction\n\n";
  draw_coulomb_figures(run.rep, f);
  coulomb_tables(run, rows);
  for (const Figure* fig : {&f.f4, &f.f7, &f.f10, &f.f12, &f.f13, &f.f14, &f.f16}) run.add_figure(*fig);
  return sol;
}

void conjecture1_resets(PaperRun& run) {
  const Settings& s = run.s;
  const auto r = hybrid::simulate_moreau(hm::ResetPidLoop{}, hybrid::Vec<4>{2.0, 1.0, 0.0, 0.02},
                                         hybrid::Horizon{.t = 30.0, .j = 1000000},
                                         {.h = s.h, .sample_every = s.every, .set_tolerance = kMoreauSetTolerance});
  const auto jt = r.simulation.arc.jump_times();
  run.numbers["resets_30"] = {{"model", "reset-pid-coulomb"},
                              {"solver", "Moreau prox"},
                              {"x0", {2.0, 1.0, 0.0, 0.02}},
                              {"h", s.h},
                              {"horizon", 30.0},
                              {"count", jt.size()},
                              {"reset_times", jt},
                              {"inter_reset_times", inter_reset_json(jt)}};
  // ln |x|_A between the first and the last reset, per unit time.
  double rate = NAN;
  if (jt.size() >= 3) {
    const auto idx = r.simulation.arc.jump_sample_indices();
    const double l0 = std::log(dist_A(r.simulation.arc.x(idx.front())));
    const double l1 = std::log(dist_A(r.simulation.arc.x(idx.back())));
    rate = (l1 - l0) / (jt.back() - jt.front());
  }
  run.numbers["decay_rate_log_distA_30"] = finite_or_null(rate);
  run.md() << "Conjecture 1: along (30) from (sigma, phi, v) = (2, Fs, 0) (reset-pid-coulomb, " << s.moreau()
           << "): " << jt.size() << " resets in [0, 30], inter-reset times " << inter_reset_json(jt).dump()
           << "; ln |x|_A falls by " << fmt(rate) << " per unit time between the first and the last reset.\n\n";
}

}  // namespace hybridsim::paper
