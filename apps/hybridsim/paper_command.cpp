// `hybridsim paper --out DIR [--quick]`: the counterparts of the paper's
// Figures 4, 5, 7, 8, 10, 12, 13, 14, 16, 19, 20, 21, 24, 29-32 (five initial
// conditions each, CSV + PNG), DIR/numbers.json and DIR/report.md.
//
//   paper_report.hpp            output folder, progress, figures, fits
//   paper_lyapunov_checks.hpp   sampled checks (run_check) and along-solution checks
//   paper_representation.hpp    Lemmas 3 and 7 (run_compare)
#include "hybridsim/paper_command.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <tuple>
#include <nlohmann/json.hpp>

#include "hybrid/arc_operations.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/paper_certificates.hpp"
#include "hybrid/models/pid_loops.hpp"
#include "hybrid/simulate.hpp"
#include "hybrid/solvers/moreau_solver.hpp"
#include "hybrid/verification/arc_distance.hpp"
#include "hybrid/verification/convergence_metrics.hpp"
#include "hybrid/verification/coulomb_reference.hpp"
#include "hybrid/verification/representation_check.hpp"
#include "hybridsim/paper_lyapunov_checks.hpp"
#include "hybridsim/paper_report.hpp"
#include "hybridsim/paper_representation.hpp"

namespace hybridsim {

namespace {

using namespace hybridsim::paper;
namespace hm = hybrid::models;
using hybrid::HybridArc;

double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

template <int N>
std::vector<double> to_std(const hybrid::Vec<N>& x) {
  return {x.data(), x.data() + N};
}

// The run's steps and horizons.
struct Settings {
  bool quick = false;
  double h = 1e-4;        // Moreau step of the figures
  long every = 100;       // keep every N-th Moreau step
  double T = 100.0;       // figure horizon
  double T_conv = 100.0;  // (39), (48): |x|_A at t = 50 and 100
  long check_samples = 100000;
  double T_rep = 20.0;
  std::vector<double> rep_steps{1e-3, 1e-4};
  std::string moreau() const { return "Moreau prox, h = " + fmt(h); }
};

// Event-driven runs of the automata (CVODE).
hybrid::SimulationOptions automaton_options() {
  return {.priority = hybrid::Priority::model, .rtol = 1e-10, .atol = 1e-12, .max_step = 1e-2};
}
const char* kCvode = "CVODE BDF, rtol 1e-10, atol 1e-12, max step 1e-2";

// Membership of D for the time-stepped loops: the default 1e-9 (absolute,
// in atom units) lets (30) reset every delta once |phi sigma| < 1e-9 near the
// ends of A (an artifact: in exact arithmetic phi sigma > 0 there), and
// (39) likewise; 1e-15 keeps the timer's round-off (tau = 0.00999...98 at
// delta) inside D and pushes the artifact to the rounding level.
constexpr double kMoreauSetTolerance = 1e-15;

template <class M>
HybridArc moreau_arc(const M& model, const hybrid::Vec<M::dim>& x0, double T, const Settings& s) {
  return hybrid::simulate_moreau(model, x0, hybrid::Horizon{.t = T, .j = 1000000},
                                 {.h = s.h, .sample_every = s.every, .set_tolerance = kMoreauSetTolerance})
      .simulation.arc;
}
template <class M>
HybridArc automaton_arc(const M& model, const hybrid::Vec<M::dim>& x0, double T) {
  return hybrid::simulate(model, x0, hybrid::Horizon{.t = T}, automaton_options()).arc;
}

// (σ, φ, v) → (s − r, v, u_PID) of Figs. 4 and 5 (m = 1, alpha_v = 0:
// u_PID = −kp(s − r) − ki x_c − kd v = φ − kd v).
HybridArc physical(const HybridArc& arc, const hm::FrictionPidParameters& p) {
  return derived(arc, {"s_minus_r", "v", "u_pid"}, [&](std::span<const double> x, std::span<double> y) {
    y[0] = -x[0] / p.ki;
    y[1] = x[2];
    y[2] = p.m * (x[1] - p.kd * x[2]);
  });
}

// The reset instants of an arc as a plot-able arc (t, gap since the previous one).
HybridArc inter_reset_arc(const std::vector<double>& times) {
  HybridArc a(1, {"inter_reset_time"});
  for (std::size_t k = 1; k < times.size(); ++k) {
    const double g = times[k] - times[k - 1];
    a.push_back(times[k], 0, &g);
  }
  if (a.empty()) {
    const double z = 0.0;
    a.push_back(0.0, 0, &z);
  }
  return a;
}

json inter_reset_json(const std::vector<double>& jt) {
  json gaps = json::array();
  for (std::size_t k = 1; k < jt.size(); ++k) gaps.push_back(jt[k] - jt[k - 1]);
  return gaps;
}

// |x|_A at time t (after the jumps at t).
double dist_at(const HybridArc& arc, double t) {
  const Eigen::VectorXd x = arc.at(t, arc.J(t));
  return dist_A(std::span<const double>(x.data(), 3));
}

// Jumps at times <= t (a settled (30) keeps toggling phi on A every delta).
long resets_before(const HybridArc& arc, double t) {
  long n = 0;
  for (double tj : arc.jump_times()) n += tj <= t ? 1 : 0;
  return n;
}

// (τ, ε)-closeness ε as a number, or a string saying why it is infinite.
json closeness_json(const hybrid::verification::ClosenessReport& c) {
  if (std::isfinite(c.epsilon)) return c.epsilon;
  return "infinite: " + c.reason;
}

std::string json_num(const json& v, int digits = 4) {
  return v.is_number() ? fmt(v.get<double>(), digits) : (v.is_string() ? v.get<std::string>() : v.dump());
}


// The samples k0, k0 + 1, ... of an arc, with j counted from sample k0 (so
// that two arcs starting at the same t can be compared by (τ, ε)-closeness).
HybridArc tail_from(const HybridArc& arc, std::size_t k0) {
  HybridArc out(arc.dim(), arc.component_names());
  if (k0 >= arc.size()) return out;
  const long j0 = arc.j(k0);
  for (std::size_t k = k0; k < arc.size(); ++k) out.push_back(arc.t(k), arc.j(k) - j0, arc.x(k).data());
  return out;
}

// (30)'s state (σ, φ, v, τ) in the coordinates (33a): a = sign v in slip,
// else the direction of the next slip (sign φ if |φ| > F_s, else sign σ);
// q = sign v; τ = 2δ (free in the representation, as in Lemma 3).
hybrid::Vec<6> shifted_state(std::span<const double> x, const hm::FrictionPidParameters& p) {
  const double a = x[2] != 0.0 ? sgn(x[2]) : (std::abs(x[1]) > p.Fs ? sgn(x[1]) : (x[0] != 0.0 ? sgn(x[0]) : 1.0));
  return {x[0], x[1] - a * p.Fs, x[2], sgn(x[2]), 2.0 * p.delta, a};
}

// Fig. 16: (33) representing the Fig. 13 solution `rst` of (30). Start
// from rst's state after its jumps at t = 0; if the projected (33) solution
// does not follow rst there (Conjecture 1 assumes every slip-to-stick
// transition to be a reset; (30) skips the reset when it sticks without
// overshoot), start again right after rst's first reset with t > 0.
struct ShiftedRun {
  HybridArc hat;
  hybrid::Vec<6> x0;
  double t0 = 0.0;
  json row;
};
ShiftedRun shifted_representation(const HybridArc& rst, double T, double window, const hm::FrictionPidParameters& p,
                                  const char* cvode) {
  namespace hv = hybrid::verification;
  const std::vector<std::string> names{"sigma", "phi", "v"};
  const auto identity3 = [](std::span<const double> xa, std::span<double> xi) {
    for (int c = 0; c < 3; ++c) xi[c] = xa[c];
  };
  const auto unshift = [&](std::span<const double> xa, std::span<double> xi) {
    xi[0] = xa[0];
    xi[1] = xa[1] + xa[5] * p.Fs;
    xi[2] = xa[2];
  };
  const HybridArc inc = hv::project_arc(rst, identity3, names);  // identity jumps (phi = 0 resets) dropped
  ShiftedRun best;
  std::string why;
  for (int attempt = 0; attempt < 2; ++attempt) {
    double t0 = 0.0;
    std::size_t k0 = 0;
    if (attempt == 0) {
      while (k0 + 1 < inc.size() && inc.t(k0 + 1) == inc.t(0)) ++k0;  // after the jumps at t = 0
    } else {
      std::size_t k = 0;
      while (k + 1 < inc.size() && !(inc.t(k) > 0.0 && inc.is_jump(k))) ++k;
      if (k + 1 >= inc.size()) break;
      k0 = k + 1;
      t0 = inc.t(k0);
    }
    std::vector<double> xs(rst.dim());
    {
      const Eigen::VectorXd x = rst.at(t0, rst.J(t0));  // after the jumps at t0
      for (int c = 0; c < rst.dim(); ++c) xs[c] = x[c];
    }
    ShiftedRun run;
    run.t0 = t0;
    run.x0 = shifted_state(xs, p);
    run.hat = hybrid::simulate(hm::HdeltaResetCoulombShifted{p}, run.x0, hybrid::Horizon{.t0 = t0, .t = T}, automaton_options()).arc;
    const HybridArc proj = hv::project_arc(run.hat, unshift, names);
    const HybridArc incw = tail_from(inc, k0);
    const auto close = hv::tau_epsilon_closeness(proj, incw, t0 + window);
    const HybridArc pw = hybrid::restrict_t(proj, t0, t0 + window), iw = hybrid::restrict_t(incw, t0, t0 + window);
    run.row = {{"inclusion", "reset-pid-coulomb"}, {"automaton", "hdelta-reset-coulomb-shifted"},
               {"automaton_solver", cvode}, {"x0_inclusion", xs}, {"start_time", t0}, {"x0_automaton", to_std(run.x0)},
               {"window", {t0, t0 + window}}, {"resets_inclusion", iw.jump_count()},
               {"resets_automaton", pw.jump_count()},
               {"sup_distance", hv::sup_distance_at_samples(pw, iw)}, {"tau_eps", closeness_json(close)}};
    if (!why.empty()) run.row["why_restarted"] = why;
    best = std::move(run);
    if (std::isfinite(close.epsilon) && close.epsilon < 0.05) break;
    why = "from t = " + fmt(t0) + " the (33) solution does not follow (30) (" +
          (std::isfinite(close.epsilon) ? "eps = " + fmt(close.epsilon) : close.reason) + ")";
  }
  return best;
}

}  // namespace

CLI::App* add_paper_command(CLI::App& app, PaperArguments& a) {
  auto* c = app.add_subcommand("paper", "reproduce the paper's figures and numbers into a folder");
  c->add_option("--out", a.out, "output folder (created)")->required();
  c->add_flag("--quick", a.quick, "shorter horizons, coarser steps, fewer samples (for tests)");
  return c;
}

int run_paper(const PaperArguments& a, std::ostream& out) {
  Settings s;
  s.quick = a.quick;
  if (a.quick) {
    s.h = 1e-3;
    s.every = 10;
    s.T = 30.0;
    s.check_samples = 10000;
    s.T_rep = 10.0;
    s.rep_steps = {1e-3};
  }
  Report rep(fs::path(a.out), out);
  json numbers, figures = json::object(), along = json::array();
  auto& md = rep.md();
  const hm::FrictionPidParameters pa;  // Table 1 = Table 2 (a)
  md << "# The paper, reproduced\n\nGenerated by `hybridsim paper" << (a.quick ? " --quick" : "")
     << "`. Parameters of Table 1 (m = 1, kp = 3, ki = 4, kd = 6.4, Fs = 1, L2 = 13.1, eps_v = 1e-3, Finf = 1/3, "
        "kappa = 20, alpha = 1, alpha_v = 0) and delta = 0.01 (the paper states none) unless stated. Relay inclusions "
        "(17), (30), (38), (39), (48) are time-stepped by Moreau's scheme, prox variant (the exact implicit step of "
        "Remark 4) with h = "
     << s.h << " (every " << s.every << "th step kept; membership of D to 1e-15: with the solver's default 1e-9, (30) "
        "resets every delta once |phi sigma| < 1e-9, an artifact of the tolerance); the automata (23), (23)+(36), (33), (44) are simulated "
     << "event-driven with " << kCvode << ". Each figure says its model, solver and initial conditions; "
     << "each number in numbers.json carries its model, solver and step.\n\n";

  // ------------------------------------------------------------------ Table 2
  rep.progress("Table 2 eigenvalues");
  md << "## Table 2: eigenvalues of A in (17)\n\n";
  const std::vector<std::pair<std::string, std::array<double, 3>>> gains{
      {"a", {3.0, 4.0, 6.4}}, {"b", {5.94, 2.16, 4.5}}, {"c", {11.4, 5.4, 4.6}}};
  for (const auto& [name, g] : gains) {
    hm::FrictionPidParameters p{.kp = g[0], .ki = g[1], .kd = g[2]};
    const Eigen::EigenSolver<Eigen::Matrix3d> es(p.A());
    json ev = json::array();
    md << "- (" << name << ") kp = " << g[0] << ", ki = " << g[1] << ", kd = " << g[2] << ":";
    for (int i = 0; i < 3; ++i) {
      ev.push_back({{"re", es.eigenvalues()[i].real()}, {"im", es.eigenvalues()[i].imag()}});
      md << " " << fmt(es.eigenvalues()[i].real()) << (es.eigenvalues()[i].imag() >= 0 ? "+" : "")
         << fmt(es.eigenvalues()[i].imag()) << "i";
    }
    md << "\n";
    numbers["eigenvalues_A"][name] = ev;
  }
  md << "\n(Eigen::EigenSolver on A of (17); paper: (a) -6.01, -0.19 ± 0.79i; (b) -2.4, -1.5, -0.6; (c) -2 ± 2.24i, -0.6.)\n\n";

  // ------------------------------------------------------- Representation
  // First, because Figs. 10 and 24 start the automata from the matched
  // initial logic states (q0, tau0) of Lemmas 3 and 7.
  const std::vector<hybrid::Vec<3>> coulomb_x0{
      {2.0, 0.0, 0.0}, {-1.5, 0.3, 0.0}, {1.0, 2.5, 0.0}, {0.5, 0.2, 0.8}, {-0.5, -1.2, -0.3}};
  const std::vector<double> sig0{1.0, -1.0, 2.0, 0.5, -1.5};
  const double k_a = pa.kp / pa.ki;
  rep.progress("Representation distances (Lemmas 3, 7): hybridsim compare x " +
               std::to_string(10 * s.rep_steps.size()));
  json lemma3 = json::array(), lemma7 = json::array();
  std::vector<json> matched3(5), matched7(5);
  for (double hh : s.rep_steps) {
    for (std::size_t k = 0; k < 5; ++k) {
      const auto& x0 = coulomb_x0[k];
      auto r = representation_distance(
          {.lemma = "Lemma 3", .inclusion = "pid-coulomb", .automaton = "hdelta-coulomb", .x0 = to_std(x0), .T = s.T_rep, .h = hh});
      if (hh == s.rep_steps.front()) matched3[k] = r.value("matched_automaton_x0", json());
      lemma3.push_back(r);
      const double sg = sig0[k];
      auto r7 = representation_distance({.lemma = "Lemma 7", .inclusion = "reset-pid-stribeck", .automaton = "hdelta-reset-stribeck",
                                         .x0 = {sg, k_a * sg, 0.0, 1.0}, .T = s.T_rep, .h = hh});
      if (hh == s.rep_steps.front()) matched7[k] = r7.value("matched_automaton_x0", json());
      lemma7.push_back(r7);
    }
  }

  // ------------------------------------------------------------ Coulomb
  rep.progress("Coulomb friction: PID (17), reset PID (30), (23), (33) (Figs. 4, 7, 10, 12, 13, 14, 16)");
  const std::vector<std::string> xnames{"sigma", "phi", "v"};
  std::vector<std::vector<double>> cic;
  for (const auto& x : coulomb_x0) cic.push_back(to_std(x));
  Figure f4{"fig04", "Fig. 4: PID with Coulomb friction, no resets: s - r, v and u_PID against t.", "pid-coulomb", s.moreau(), cic, xnames};
  Figure f7{"fig07", "Fig. 7: the solutions of Fig. 4 in the coordinates (16), and the distance |x|_A of (19).", "pid-coulomb",
            s.moreau(), cic, xnames};
  Figure f10{"fig10",
             "Fig. 10: V (25) along the solutions of Fig. 7 (17), Vbar (27) along the corresponding solutions of (23) "
             "(initial q, tau: the Lemma 3 match), and q of (23).",
             "pid-coulomb; hdelta-coulomb", s.moreau() + "; " + kCvode, cic, xnames};
  Figure f12{"fig12",
             "Fig. 12: two pairs of solutions from the initial conditions 1 and 2 of Fig. 7: PID (17) (first two colours) and "
             "reset PID (30) (last two colours, same order).",
             "pid-coulomb; reset-pid-coulomb", s.moreau(), {cic[0], cic[1]}, xnames};
  Figure f13{"fig13", "Fig. 13: solutions of the reset PID (30) from the initial conditions of Fig. 7 (tau0 = 2 delta).",
             "reset-pid-coulomb", s.moreau(), cic, xnames};
  Figure f14{"fig14", "Fig. 14: V (25) along the solutions of Fig. 13, log V, and the inter-reset times (height: time since the previous reset).",
             "reset-pid-coulomb", s.moreau(), cic, xnames};
  std::vector<std::vector<double>> hat_ic;
  std::vector<double> hat_t0;
  Figure f16{"fig16",
             "Fig. 16: solutions of (33) representing those of Fig. 13, in the coordinates (33a) (phihat = phi - a Fs), and "
             "log Vhat (35). Each starts from the state of the Fig. 13 solution after its jumps at t = 0 (a = sign v, else the "
             "direction of the next slip: sign phi if |phi| > Fs, else sign sigma; q = sign v; tau = 2 delta), or, where (33) "
             "does not follow (30) from there (a stick entered without overshoot: (30) does not reset, (33) always does), "
             "right after the first reset of (30) (start times below).",
             "hdelta-reset-coulomb-shifted", kCvode, {}, {"sigma", "phihat", "v", "q", "tau", "a"}};
  json settle = json::array(), resets = json::array(), decay = json::array(), rep33 = json::array();
  std::vector<HybridArc> arcs_V17, arcs_Vbar23, arcs_V30, arcs_Vhat33;
  const hm::PidLyapunov25 v25{pa};
  const hm::HdeltaLyapunov27 v27{pa}, v37{pa, true};
  const hm::ShiftedLyapunov35 v35{pa};
  const hm::ResetStribeckLyapunov47 v47{pa};
  const auto V25 = [&](std::span<const double> x) { return v25.value(hybrid::Vec<3>(x[0], x[1], x[2])); };
  const auto V27 = [&](std::span<const double> x) { return v27.value(Eigen::Map<const hybrid::Vec<5>>(x.data())); };
  const auto V35 = [&](std::span<const double> x) { return v35.value(Eigen::Map<const hybrid::Vec<6>>(x.data())); };
  for (std::size_t k = 0; k < coulomb_x0.size(); ++k) {
    const auto& x0 = coulomb_x0[k];
    const std::string n = std::to_string(k);
    // (17)
    const HybridArc pid = moreau_arc(hm::PidLoop{}, x0, s.T, s);
    rep.add_arc(f7, pid, "fig07_" + n + ".csv");
    rep.add_arc(f4, physical(pid, pa), "fig04_" + n + ".csv");
    arcs_V17.push_back(pid);
    rep.add_arc(f10, derived(pid, {"V"}, [&](auto x, auto y) { y[0] = V25(x); }), "fig10_V25_" + n + ".csv");
    // (23) from the Lemma 3 match (q0, tau0), else q0 = sign v0, tau0 = 2 delta.
    double q0 = sgn(x0[2]), tau0 = 2.0 * pa.delta;
    if (matched3[k].is_object()) {
      q0 = matched3[k]["q"].get<double>();
      tau0 = matched3[k]["tau"].get<double>();
    }
    const HybridArc aut = automaton_arc(hm::HdeltaCoulomb{}, hybrid::Vec<5>{x0[0], x0[1], x0[2], q0, tau0}, s.T);
    arcs_Vbar23.push_back(aut);
    rep.add_arc(f10, derived(aut, {"V", "q"}, [&](auto x, auto y) { y[0] = V27(x); y[1] = x[3]; }), "fig10_Vbar27_" + n + ".csv");
    // (30)
    const hybrid::Vec<4> r0{x0[0], x0[1], x0[2], 2.0 * pa.delta};
    const HybridArc rst = moreau_arc(hm::ResetPidLoop{}, r0, s.T, s);
    rep.add_arc(f13, rst, "fig13_" + n + ".csv");
    arcs_V30.push_back(rst);
    rep.add_arc(f14, derived(rst, {"V"}, [&](auto x, auto y) { y[0] = V25(x); }), "fig14_V25_" + n + ".csv");
    const auto jt = rst.jump_times();
    rep.add_arc(f14, inter_reset_arc(jt), "fig14_inter_reset_" + n + ".csv");
    const LogFit fit = fit_log_decay(rst, V25, jt.empty() ? 0.0 : jt.front(), 1e-14);
    resets.push_back({{"model", "reset-pid-coulomb"}, {"solver", "Moreau prox"}, {"h", s.h}, {"x0", to_std(r0)},
                      {"horizon", s.T}, {"count", jt.size()}, {"reset_times", jt}, {"inter_reset_times", inter_reset_json(jt)}});
    // (33), representing the Fig. 13 solution.
    ShiftedRun sh = shifted_representation(rst, s.T, std::min(20.0, s.T), pa, kCvode);
    sh.row["h"] = s.h;
    sh.row["inclusion_solver"] = "Moreau prox";
    hat_ic.push_back(to_std(sh.x0));
    hat_t0.push_back(sh.t0);
    const HybridArc& hat = sh.hat;
    arcs_Vhat33.push_back(hat);
    rep.add_arc(f16, hat, "fig16_" + n + ".csv");
    rep.add_arc(f16, derived(hat, {"V"}, [&](auto x, auto y) { y[0] = V35(x); }), "fig16_Vhat35_" + n + ".csv");
    const auto jh = hat.jump_times();
    const LogFit fit_hat = fit_log_decay(hat, V35, jh.empty() ? sh.t0 : jh.front(), 1e-14);
    decay.push_back({{"x0", to_std(x0)},
                     {"V25_along_30", {{"model", "reset-pid-coulomb"}, {"solver", "Moreau prox"}, {"h", s.h},
                                       {"rate_per_unit_time", finite_or_null(fit.slope)}, {"t_from", finite_or_null(fit.t_from)},
                                       {"t_to", finite_or_null(fit.t_to)}, {"samples", fit.samples}}},
                     {"Vhat35_along_33", {{"model", "hdelta-reset-coulomb-shifted"}, {"solver", kCvode},
                                          {"rate_per_unit_time", finite_or_null(fit_hat.slope)},
                                          {"t_from", finite_or_null(fit_hat.t_from)}, {"t_to", finite_or_null(fit_hat.t_to)},
                                          {"samples", fit_hat.samples}}}});
    rep33.push_back(sh.row);
    // Settling needs long horizons (plain PID settles after ~2000 s from
    // (2, 0, 0)): separate runs at h = 1e-3, decimated, cheap with prox.
    const hybrid::MoreauOptions so{.h = 1e-3, .sample_every = 100, .set_tolerance = kMoreauSetTolerance};
    const auto pid_long = hybrid::simulate_moreau(hm::PidLoop{}, x0, hybrid::Horizon{.t = 5000.0}, so);
    const auto reset_long = hybrid::simulate_moreau(hm::ResetPidLoop{}, r0, hybrid::Horizon{.t = 500.0, .j = 1000000}, so);
    const double tp = hybrid::verification::settling_time(pid_long.simulation.arc, dist_A, 1e-3);
    const double tr = hybrid::verification::settling_time(reset_long.simulation.arc, dist_A, 1e-3);
    settle.push_back({{"x0", to_std(x0)}, {"pid", finite_or_null(tp)}, {"reset_pid", finite_or_null(tr)},
                      {"model_pid", "pid-coulomb"}, {"model_reset", "reset-pid-coulomb"}, {"solver", "Moreau prox"},
                      {"resets_to_settle", resets_before(reset_long.simulation.arc, tr)},
                      {"horizon_pid", 5000.0}, {"horizon_reset", 500.0}, {"h", 1e-3}, {"threshold", 1e-3}});
  }
  f16.initial_conditions = hat_ic;
  {
    std::string st;
    for (std::size_t k = 0; k < hat_t0.size(); ++k) st += (k ? ", " : "") + fmt(hat_t0[k]);
    f16.caption += " Start times: " + st + ".";
  }
  f12.csv = {f7.csv[0], f7.csv[1], f13.csv[0], f13.csv[1]};
  numbers["settling_time_coulomb"] = settle;
  numbers["resets_30_fig13"] = resets;
  numbers["decay_rate_log_V"] = decay;
  md << "## Coulomb friction\n\n";
  const auto every_other = [](const std::vector<std::string>& v, std::size_t first) {
    std::vector<std::string> r;
    for (std::size_t i = first; i < v.size(); i += 2) r.push_back(v[i]);
    return r;
  };
  rep.open_figure(f4);
  rep.draw(f4, "t", "s_minus_r,v,u_pid", "t", "s - r, v, u_PID");
  rep.open_figure(f7);
  rep.draw(f7, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(f7, "logdist", "", "logdist", "log10 |x|_A");
  rep.draw(f7, "phase", "sigma,phi", "phase", "phase portrait (sigma, phi)");
  rep.open_figure(f10);
  rep.draw(f10, "logdist", "V", "V25", "log10 V (25) along (17)", every_other(f10.csv, 0));
  rep.draw(f10, "logdist", "V", "Vbar27", "log10 Vbar (27) along (23)", every_other(f10.csv, 1));
  rep.draw(f10, "t", "q", "q", "q of (23)", every_other(f10.csv, 1));
  rep.open_figure(f12);
  rep.draw(f12, "t", "sigma,phi,v", "t", "sigma, phi, v: PID and reset PID");
  rep.draw(f12, "logdist", "", "logdist", "log10 |x|_A: PID and reset PID");
  rep.open_figure(f13);
  rep.draw(f13, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(f13, "logdist", "", "logdist", "log10 |x|_A");
  rep.open_figure(f14);
  rep.draw(f14, "t", "V", "V", "V (25)", every_other(f14.csv, 0));
  rep.draw(f14, "logdist", "V", "logV", "log10 V (25)", every_other(f14.csv, 0));
  rep.draw(f14, "t", "inter_reset_time", "inter_reset", "inter-reset times", every_other(f14.csv, 1));
  rep.open_figure(f16);
  rep.draw(f16, "t", "sigma,phihat,v", "t", "sigma, phihat, v of (33)", every_other(f16.csv, 0));
  rep.draw(f16, "logdist", "V", "logVhat", "log10 Vhat (35) along (33)", every_other(f16.csv, 1));
  md << "Settling times to |x|_A <= 1e-3 (pid-coulomb / reset-pid-coulomb, Moreau prox, h = 1e-3, horizons 5000 / 500):\n\n"
     << "| x0 | PID (17) | reset PID (30) | resets until settled |\n|---|---|---|---|\n";
  for (const auto& e : settle) {
    md << "| " << fmt_json_vec(e["x0"]) << " | " << json_num(e["pid"]) << " | " << json_num(e["reset_pid"]) << " | "
       << e["resets_to_settle"].dump() << " |\n";
  }
  md << "\nResets of (30) in the Fig. 13 window and fitted decay rates (least-squares slope of ln V from the first reset on, "
        "samples with V > 1e-14): V (25) along (30) (reset-pid-coulomb, "
     << s.moreau() << ") and Vhat (35) along (33) (hdelta-reset-coulomb-shifted, " << kCvode << "):\n\n"
     << "| x0 | resets in [0, " << s.T << "] | mean inter-reset time | slope ln V (30) | slope ln Vhat (33) |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < resets.size(); ++k) {
    const auto& g = resets[k]["inter_reset_times"];
    double mean = 0.0;
    for (const auto& x : g) mean += x.get<double>();
    mean = g.empty() ? NAN : mean / static_cast<double>(g.size());
    md << "| " << fmt_json_vec(decay[k]["x0"]) << " | " << resets[k]["count"].dump() << " | " << fmt(mean) << " | "
       << json_num(decay[k]["V25_along_30"]["rate_per_unit_time"]) << " | "
       << json_num(decay[k]["Vhat35_along_33"]["rate_per_unit_time"]) << " |\n";
  }
  md << "\n";

  // Resets and inter-reset times along (30) from (2, Fs, 0) (Conjecture 1).
  {
    const auto r = hybrid::simulate_moreau(hm::ResetPidLoop{}, hybrid::Vec<4>{2.0, 1.0, 0.0, 0.02},
                                           hybrid::Horizon{.t = 30.0, .j = 1000000},
                                           {.h = s.h, .sample_every = s.every, .set_tolerance = kMoreauSetTolerance});
    const auto jt = r.simulation.arc.jump_times();
    numbers["resets_30"] = {{"model", "reset-pid-coulomb"}, {"solver", "Moreau prox"}, {"x0", {2.0, 1.0, 0.0, 0.02}},
                            {"h", s.h},                     {"horizon", 30.0},         {"count", jt.size()},
                            {"reset_times", jt},            {"inter_reset_times", inter_reset_json(jt)}};
    double rate = NAN;
    if (jt.size() >= 3) {
      const auto idx = r.simulation.arc.jump_sample_indices();
      const double l0 = std::log(dist_A(r.simulation.arc.x(idx.front())));
      const double l1 = std::log(dist_A(r.simulation.arc.x(idx.back())));
      rate = (l1 - l0) / (jt.back() - jt.front());
    }
    numbers["decay_rate_log_distA_30"] = finite_or_null(rate);
    md << "Conjecture 1: along (30) from (sigma, phi, v) = (2, Fs, 0) (reset-pid-coulomb, " << s.moreau() << "): " << jt.size()
       << " resets in [0, 30], inter-reset times " << inter_reset_json(jt).dump() << "; ln |x|_A falls by "
       << fmt(rate) << " per unit time between the first and the last reset.\n\n";
  }

  // ----------------------------------------------------------- Stribeck
  rep.progress("Stribeck friction: PID (17), (23)+(36), (38), (39), (44), (48) (Figs. 5, 8, 19, 20, 21, 24)");
  std::vector<std::vector<double>> sic, sic39, sic44;
  for (double sg : sig0) {
    sic.push_back({sg, k_a * sg, 0.0});
    sic39.push_back({sg, k_a * sg, 0.0, 1.0});
  }
  Figure f5{"fig05", "Fig. 5: PID with Stribeck friction, no resets (hunting): s - r, v and u_PID against t.", "pid-stribeck",
            s.moreau(), sic, xnames};
  Figure f8{"fig08", "Fig. 8: the solutions of Fig. 5 in the coordinates (16), and |x|_A (hunting).", "pid-stribeck", s.moreau(),
            sic, xnames};
  Figure f19{"fig19",
             "Fig. 19: Vbar_inf (37) along the solutions of the limit automaton (23)+(36) (the steepest Stribeck curve of Fig. "
             "17), with q, phi and sigma (q0 = 0, tau0 = 2 delta).",
             "hdelta-stribeck-limit", kCvode, sic, xnames};
  Figure f20{"fig20",
             "Fig. 20: the Coulomb reset law (30) on the Stribeck plant, (38): sigma and Vbar_inf (37) evaluated with q = sign v "
             "(tau0 = 2 delta).",
             "reset-pid-coulomb-stribeck", s.moreau(), sic, xnames};
  Figure f21{"fig21", "Fig. 21: the two-step reset PID (39) with (41)-(42) from the initial conditions of Fig. 8 (b0 = 1), and |x|_A.",
             "reset-pid-stribeck", s.moreau(), sic39, {"sigma", "phi", "v", "b"}};
  Figure f24{"fig24",
             "Fig. 24: Vbar (27) (on the subcomponent (sigma, phi, v, q, tau)) and Vbar_e (47) along the solutions of (44) that "
             "represent those of Fig. 21 (initial q, tau: the Lemma 7 match).",
             "hdelta-reset-stribeck", kCvode, {}, {"sigma", "phi", "v", "b", "q", "tau"}};
  Figure fcl{"clegg48",
             "Not a paper figure (Fig. 28 is experimental): the Clegg integrator with dwell time (48) on the Stribeck plant, "
             "simulated from the initial conditions of Fig. 8 (tau0 = 0).",
             "clegg-pid", s.moreau(), sic, xnames};
  json hunting = json::array(), conv = json::array();
  std::vector<HybridArc> arcs_Vinf23, arcs_38, arcs_44;
  const auto Vinf_of_loop = [&](std::span<const double> x) {
    return v37.value(hybrid::Vec<5>(x[0], x[1], x[2], sgn(x[2]), 0.0));
  };
  const auto V37 = [&](std::span<const double> x) { return v37.value(Eigen::Map<const hybrid::Vec<5>>(x.data())); };
  const auto V47 = [&](std::span<const double> x) { return v47.value(Eigen::Map<const hybrid::Vec<6>>(x.data())); };
  const auto V27_of_44 = [&](std::span<const double> x) { return v27.value(hybrid::Vec<5>(x[0], x[1], x[2], x[4], x[5])); };
  for (std::size_t i = 0; i < sig0.size(); ++i) {
    const double sg = sig0[i];
    const std::string n = std::to_string(i);
    const hybrid::Vec<3> x0{sg, k_a * sg, 0.0};
    hm::PidLoop pid;
    pid.stribeck = true;
    const HybridArc rp = moreau_arc(pid, x0, s.T, s);
    rep.add_arc(f8, rp, "fig08_" + n + ".csv");
    rep.add_arc(f5, physical(rp, pa), "fig05_" + n + ".csv");
    // (23)+(36)
    hm::HdeltaCoulomb limit;
    limit.slip_friction_is_Finf = true;
    const HybridArc lim = automaton_arc(limit, hybrid::Vec<5>{x0[0], x0[1], x0[2], 0.0, 2.0 * pa.delta}, s.T);
    arcs_Vinf23.push_back(lim);
    rep.add_arc(f19, derived(lim, {"V", "q", "phi", "sigma"}, [&](auto x, auto y) {
                  y[0] = V37(x);
                  y[1] = x[3];
                  y[2] = x[1];
                  y[3] = x[0];
                }),
                "fig19_Vinf37_" + n + ".csv");
    // (38)
    hm::ResetPidLoop r38;
    r38.stribeck = true;
    const HybridArc a38 = moreau_arc(r38, hybrid::Vec<4>{x0[0], x0[1], x0[2], 2.0 * pa.delta}, s.T, s);
    arcs_38.push_back(a38);
    rep.add_arc(f20, derived(a38, {"sigma", "V"}, [&](auto x, auto y) { y[0] = x[0]; y[1] = Vinf_of_loop(x); }),
                "fig20_" + n + ".csv");
    // (39)
    const HybridArc r39 = moreau_arc(hm::TwoStepResetPid{}, hybrid::Vec<4>{x0[0], x0[1], x0[2], 1.0}, s.T_conv, s);
    rep.add_arc(f21, r39, "fig21_" + n + ".csv");
    // (44) from the Lemma 7 match, else q0 = 0, tau0 = 2 delta.
    double q0 = 0.0, tau0 = 2.0 * pa.delta;
    if (matched7[i].is_object()) {
      q0 = matched7[i]["q"].get<double>();
      tau0 = matched7[i]["tau"].get<double>();
    }
    const hybrid::Vec<6> xi0{x0[0], x0[1], x0[2], 1.0, q0, tau0};
    sic44.push_back(to_std(xi0));
    const HybridArc a44 = automaton_arc(hm::HdeltaResetStribeck{}, xi0, s.T);
    arcs_44.push_back(a44);
    rep.add_arc(f24, derived(a44, {"Vbar", "Ve"}, [&](auto x, auto y) { y[0] = V27_of_44(x); y[1] = V47(x); }),
                "fig24_" + n + ".csv");
    // (48)
    const HybridArc r48 = moreau_arc(hm::CleggPid{}, hybrid::Vec<4>{x0[0], x0[1], x0[2], 0.0}, s.T_conv, s);
    rep.add_arc(fcl, r48, "clegg48_" + n + ".csv");
    // Hunting amplitude and period of s − r = −σ/k_i over [100, 200] (the
    // limit cycle; a separate, longer run).
    const auto hunt = hybrid::simulate_moreau(pid, x0, hybrid::Horizon{.t = 200.0}, {.h = 1e-3, .sample_every = 10});
    const auto late = hybrid::restrict_t(hunt.simulation.arc, 100.0, 200.0);
    double amp = 0.0;
    std::vector<double> ups;
    for (std::size_t q = 0; q < late.size(); ++q) {
      amp = std::max(amp, std::abs(late.x(q)[0]) / pa.ki);
      if (q && late.x(q - 1)[0] < 0.0 && late.x(q)[0] >= 0.0) ups.push_back(late.t(q));
    }
    const double period = ups.size() >= 2 ? (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1) : NAN;
    hunting.push_back({{"x0", to_std(x0)}, {"model", "pid-stribeck"}, {"solver", "Moreau prox"}, {"h", 1e-3},
                       {"window", {100.0, 200.0}}, {"amplitude_s_minus_r", amp}, {"period", finite_or_null(period)}});
    conv.push_back({{"x0", to_std(x0)}, {"solver", "Moreau prox"}, {"h", s.h},
                    {"reset_pid_39", {{"model", "reset-pid-stribeck"}, {"b0", 1.0}, {"distA_t50", dist_at(r39, 50.0)},
                                      {"distA_t100", dist_at(r39, 100.0)}, {"resets", r39.jump_count()}}},
                    {"clegg_48", {{"model", "clegg-pid"}, {"tau0", 0.0}, {"distA_t50", dist_at(r48, 50.0)},
                                  {"distA_t100", dist_at(r48, 100.0)}, {"resets", r48.jump_count()}}}});
  }
  f24.initial_conditions = sic44;
  numbers["hunting_pid_stribeck"] = hunting;
  numbers["distA_39_48"] = conv;
  md << "## Stribeck friction\n\n";
  rep.open_figure(f5);
  rep.draw(f5, "t", "s_minus_r,v,u_pid", "t", "s - r, v, u_PID");
  rep.open_figure(f8);
  rep.draw(f8, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(f8, "logdist", "", "logdist", "log10 |x|_A");
  rep.open_figure(f19);
  rep.draw(f19, "t", "V,q,phi,sigma", "t", "Vbar_inf, q, phi, sigma");
  rep.open_figure(f20);
  rep.draw(f20, "t", "sigma,V", "t", "sigma and Vbar_inf (37)");
  rep.open_figure(f21);
  rep.draw(f21, "t", "sigma,phi,v,b", "t", "sigma, phi, v, b");
  rep.draw(f21, "logdist", "", "logdist", "log10 |x|_A");
  rep.open_figure(f24);
  rep.draw(f24, "t", "Vbar,Ve", "t", "Vbar (27) and Vbar_e (47)");
  rep.draw(f24, "logdist", "Ve", "logVe", "log10 Vbar_e (47)");
  rep.open_figure(fcl);
  rep.draw(fcl, "t", "sigma,phi,v", "t", "sigma, phi, v");
  rep.draw(fcl, "logdist", "", "logdist", "log10 |x|_A");
  md << "Hunting with plain PID (pid-stribeck, Moreau prox, h = 1e-3, over [100, 200]; amplitude = max |s - r|, period = mean "
        "time between upward zero crossings of sigma):\n\n| x0 | amplitude | period |\n|---|---|---|\n";
  for (const auto& e : hunting) md << "| " << fmt_json_vec(e["x0"]) << " | " << json_num(e["amplitude_s_minus_r"]) << " | " << json_num(e["period"]) << " |\n";
  md << "\n|x|_A at t = 50 and 100 (" << s.moreau() << "):\n\n"
     << "| x0 | (39) t = 50 | (39) t = 100 | (39) resets | (48) t = 50 | (48) t = 100 | (48) resets |\n|---|---|---|---|---|---|---|\n";
  for (const auto& e : conv) {
    md << "| " << fmt_json_vec(e["x0"]) << " | " << json_num(e["reset_pid_39"]["distA_t50"]) << " | "
       << json_num(e["reset_pid_39"]["distA_t100"]) << " | " << e["reset_pid_39"]["resets"].dump() << " | "
       << json_num(e["clegg_48"]["distA_t50"]) << " | " << json_num(e["clegg_48"]["distA_t100"]) << " | "
       << e["clegg_48"]["resets"].dump() << " |\n";
  }
  md << "\nEqual values at t = 50 and 100 mean the solution sticks through [50, 100]: in stick |x|_A = |sigma| and phi ramps "
        "at the rate sigma, so the stick phases grow as |sigma| shrinks (the non-exponential convergence of Section 6.3).\n\n";

  // -------------------------------------------------- Section 8: gains (b), (c)
  rep.progress("Section 8: gains (b) and (c) (Figs. 29-32)");
  json gains_bc = json::object();
  md << "## Section 8: gains (b) and (c) of Table 2\n\nThe initial conditions are those of Figs. 7 and 8 in physical coordinates "
        "(x_c, s - r, v) (the same masses, positions and integrator states), mapped to (16) with the new gains.\n\n";
  for (const auto& [name, fig_c, fig_s] : {std::tuple{std::string("b"), std::string("fig29"), std::string("fig30")},
                                           std::tuple{std::string("c"), std::string("fig31"), std::string("fig32")}}) {
    const auto& g = name == "b" ? gains[1].second : gains[2].second;
    hm::FrictionPidParameters pg{.kp = g[0], .ki = g[1], .kd = g[2]};
    hm::ResetPidLoop rc;
    rc.p = pg;
    hm::TwoStepResetPid rs;
    rs.p = pg;
    std::vector<std::vector<double>> ic_c, ic_s;
    std::vector<HybridArc> arcs_c, arcs_s;
    for (std::size_t k = 0; k < 5; ++k) {
      const hybrid::Vec<3> xc = pg.x_from_z(pa.z_from_x(coulomb_x0[k]));
      ic_c.push_back({xc[0], xc[1], xc[2], 2.0 * pa.delta});
      const hybrid::Vec<3> xs = pg.x_from_z(pa.z_from_x(hybrid::Vec<3>(sic[k][0], sic[k][1], sic[k][2])));
      ic_s.push_back({xs[0], xs[1], xs[2], 1.0});
    }
    const std::string gtxt = " (kp, ki, kd) = (" + fmt(g[0]) + ", " + fmt(g[1]) + ", " + fmt(g[2]) + ")";
    Figure fc{fig_c, (fig_c == "fig29" ? "Fig. 29" : "Fig. 31") + std::string(": reset PID (30), Coulomb friction, gains (") + name +
                         ")" + gtxt + ".",
              "reset-pid-coulomb", s.moreau(), ic_c, {"sigma", "phi", "v", "tau"}};
    Figure fst{fig_s, (fig_s == "fig30" ? "Fig. 30" : "Fig. 32") + std::string(": reset PID (39), Stribeck friction, gains (") + name +
                         ")" + gtxt + ".",
              "reset-pid-stribeck", s.moreau(), ic_s, {"sigma", "phi", "v", "b"}};
    json rows = json::array();
    for (std::size_t k = 0; k < 5; ++k) {
      const HybridArc ac = moreau_arc(rc, Eigen::Map<const hybrid::Vec<4>>(ic_c[k].data()), s.T, s);
      const HybridArc as = moreau_arc(rs, Eigen::Map<const hybrid::Vec<4>>(ic_s[k].data()), s.T, s);
      rep.add_arc(fc, ac, fig_c + "_" + std::to_string(k) + ".csv");
      rep.add_arc(fst, as, fig_s + "_" + std::to_string(k) + ".csv");
      rows.push_back({{"x0_30", ic_c[k]}, {"resets_30", ac.jump_count()}, {"reset_times_30", ac.jump_times()},
                      {"distA_end_30", dist_A(ac.x(ac.size() - 1))},
                      {"x0_39", ic_s[k]}, {"resets_39", as.jump_count()}, {"distA_end_39", dist_A(as.x(as.size() - 1))}});
    }
    gains_bc[name] = {{"kp", g[0]}, {"ki", g[1]}, {"kd", g[2]}, {"models", {"reset-pid-coulomb", "reset-pid-stribeck"}},
                      {"solver", "Moreau prox"}, {"h", s.h}, {"horizon", s.T}, {"runs", rows}};
    rep.open_figure(fc);
    rep.draw(fc, "t", "sigma,phi,v", "t", "sigma, phi, v");
    rep.draw(fc, "logdist", "", "logdist", "log10 |x|_A");
    rep.open_figure(fst);
    rep.draw(fst, "t", "sigma,phi,v", "t", "sigma, phi, v");
    rep.draw(fst, "logdist", "", "logdist", "log10 |x|_A");
    md << "Gains (" << name << "), horizon " << s.T << ":\n\n| IC | resets of (30) | |x|_A(T) (30) | resets of (39) | |x|_A(T) (39) |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      md << "| " << (k + 1) << " | " << rows[k]["resets_30"].dump() << " | " << json_num(rows[k]["distA_end_30"]) << " | "
         << rows[k]["resets_39"].dump() << " | " << json_num(rows[k]["distA_end_39"]) << " |\n";
    }
    md << "\n";
    figures[fc.id] = rep.figure_json(fc);
    figures[fst.id] = rep.figure_json(fst);
  }
  numbers["resets_gains_bc"] = gains_bc;
  std::vector<std::string> section8_notes;
  for (const auto& [name, g] : gains_bc.items()) {
    long with_jumps = 0;
    for (std::size_t k = 0; k < g["runs"].size(); ++k) {
      const auto& r = g["runs"][k];
      with_jumps += r["resets_30"].get<long>() > 0 ? 1 : 0;
      if (r["resets_30"].get<long>() > 1) {
        section8_notes.push_back("gains (" + name + "), IC " + std::to_string(k + 1) + ": (30) resets " + r["resets_30"].dump() +
                                 " times, at t = " + r["reset_times_30"].dump() +
                                 " (a burst during the first slip, one reset every delta: (30c) holds during slip when "
                                 "phi sigma <= 0 and phi v <= 0; NOTES.md) where Section 8 says no solution resets more than once");
      }
    }
    section8_notes.push_back("gains (" + name + "): " + std::to_string(with_jumps) + " of 5 solutions of (30) reset at all (Section 8" +
                             (name == "b" ? std::string(", case (b): 'only three of the considered solutions experience a jump'")
                                          : std::string(", case (c): 'some resets are triggered ... none of the considered "
                                                        "solutions jumps more than once'")) +
                             "; the paper's initial conditions are not given)");
  }

  // ---------------------------------------------------- Lyapunov checks
  rep.progress("Lyapunov checks on samples: hybridsim check x " + std::to_string(certificate_claims().size()) + " (" +
               std::to_string(s.check_samples) + " samples per set)");
  const json sampled = sampled_lyapunov_checks({.samples = s.check_samples, .seed = 1}, rep);
  rep.progress("Lyapunov checks along the figures' solutions");
  const std::string cv = kCvode;
  // Moreau data: Algorithm 1 / prox is explicit in the smooth part and
  // raises V (25) by O(h) in the step where a slip starts from v = 0 with
  // |phi| > Fs (measured from (1, 2.5, 0): 7.8e-4 V at h = 1e-3, 7.8e-5 V at
  // 1e-4; the theta variant: round-off only), so those checks allow h
  // (relative) and skip the first kept sample interval (the start from v = 0).
  const double allowance = s.h;
  const std::string moreau_note =
      "; Moreau data: tolerance h for the scheme's O(h) error, first sample interval not checked (prox raises V by O(h) in "
      "the step where slip starts from v = 0, |phi| > Fs)";
  std::vector<HybridArc> arcs_V17_theta;
  for (const auto& x0 : coulomb_x0) {
    arcs_V17_theta.push_back(hybrid::simulate_moreau(hm::PidLoop{}, x0, hybrid::Horizon{.t = s.T},
                                                     {.h = s.h, .variant = hybrid::MoreauVariant::theta, .sample_every = s.every})
                                 .simulation.arc);
  }
  along.push_back(along_solution_check({"V25", "fig10", "pid-coulomb", s.moreau(), "holds", "Prop. 1 (26)" + moreau_note,
                                        allowance, 1},
                                       arcs_V17, V25));
  along.push_back(along_solution_check({"V25", "fig10 (theta)", "pid-coulomb", "Moreau theta 1/2, h = " + fmt(s.h), "holds",
                                        "Prop. 1 (26): the same initial conditions, the theta variant, every step checked", 1e-9},
                                       arcs_V17_theta, V25));
  along.push_back(along_solution_check({"Vbar27", "fig10", "hdelta-coulomb", cv, "holds", "Prop. 2", 1e-8}, arcs_Vbar23, V27));
  along.push_back(along_solution_check({"V25", "fig14", "reset-pid-coulomb", s.moreau(), "holds",
                                        "Theorem 2, Prop. 3" + moreau_note, allowance, 1},
                                       arcs_V30, V25));
  along.push_back(along_solution_check(
      {"Vhat35", "fig16", "hdelta-reset-coulomb-shifted", cv, "holds",
       "(35); in C_stick <grad Vhat, f> = 2 sigma phihat, which is <= 0 along these solutions (sign sigma = a after a reset) "
       "though not on all of C_stick",
       1e-8},
      arcs_Vhat33, V35));
  along.push_back(along_solution_check({"Vinf37", "fig19", "hdelta-stribeck-limit", cv, "fails",
                                        "Section 6.1: Vbar_inf rises while sticking with |phi| in (Finf, Fs)", 1e-8},
                                       arcs_Vinf23, V37));
  along.push_back(along_solution_check({"Vinf37", "fig20", "reset-pid-coulomb-stribeck", s.moreau(), "fails",
                                        "Section 6.2: Vbar_inf (q = sign v) increases during stick, hunting persists" + moreau_note,
                                        allowance, 1},
                                       arcs_38, Vinf_of_loop));
  along.push_back(along_solution_check({"Vbar27", "fig24", "hdelta-reset-stribeck", cv, "fails",
                                        "Section 6.5: Vbar (27) rises along (44); Vbar_e (47) was built for that", 1e-8},
                                       arcs_44, V27_of_44));
  along.push_back(along_solution_check({"Ve47", "fig24", "hdelta-reset-stribeck", cv, "holds", "Prop. 4", 1e-8}, arcs_44, V47));
  along_solution_table(along, md);
  numbers["lyapunov_checks"] = sampled;
  numbers["lyapunov_along_solutions"] = along;

  // ----------------------------------------------------- Representation
  md << "## Representation distances\n\n"
     << "Lemma 3 (pid-coulomb vs hdelta-coulomb) and Lemma 7 (reset-pid-stribeck, i.e. (39), vs hdelta-reset-stribeck, i.e. "
        "(44)), each a `hybridsim compare` run over [0, "
     << s.T_rep << "]: Moreau prox at step h against CVODE (rtol 1e-10, atol 1e-12, max step 2e-3) with every jump branch "
        "explored from the candidate initial q in {-1, 0, 1} and tau in {0, delta/2, delta, 3 delta/2, 2 delta}; the best "
        "complete match. sup distance: max over the automaton's samples of |x_a(t) - x(t)|; (tau, eps): the graphical "
        "distance (jump times may differ by eps). The lemmas claim exact equality: the distances are the time-stepping "
        "error, and shrink with h.\n\n";
  representation_table(lemma3, md);
  representation_table(lemma7, md);
  md << "For Lemma 7 the sup distance stays near 2 |phi| for every h: time-stepping detects sigma = 0 (41) one step after "
        "the crossing, so the phi+ = -phi and b+ = -b jumps of the two solutions are O(h) apart in t and, compared at equal t, "
        "differ by the jump itself; the (tau, eps) distance, which allows that shift, shrinks with h.\n\n";
  md << "Conjecture 1's first step, (33) as a representation of (30): the Fig. 16 solutions mapped back (phi = phihat + a Fs, "
        "identity jumps dropped) against the Fig. 13 solutions (" << s.moreau() << ") over a window of length " << std::min(20.0, s.T)
     << " from the start time (sup distance over the window; (tau, eps) with tau = end of the window):\n\n"
     << "| start t | (30) state | (33) state | resets (30) | resets (33) | sup distance | (tau, eps) eps |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rep33) {
    md << "| " << json_num(r["start_time"]) << " | " << fmt_json_vec(r["x0_inclusion"]) << " | " << fmt_json_vec(r["x0_automaton"]) << " | "
       << r["resets_inclusion"].dump() << " | " << r["resets_automaton"].dump() << " | " << json_num(r["sup_distance"])
       << " | " << json_num(r["tau_eps"]) << " |\n";
  }
  for (const auto& r : rep33) {
    if (r.contains("why_restarted")) md << "\n- " << fmt_json_vec(r["x0_inclusion"]) << ": restarted, " << r["why_restarted"].get<std::string>() << ".";
  }
  md << "\n";
  numbers["representation"] = {{"lemma3", lemma3}, {"lemma7", lemma7}, {"conjecture1_33_vs_30", rep33}};

  // ------------------------------------------------------- Moreau orders
  rep.progress("Moreau orders");
  {
    const hybrid::verification::CoulombPidReference ref({}, Eigen::Vector3d(2.0, 0.0, 0.0), 20.0);
    json orders;
    for (auto v : {hybrid::MoreauVariant::algorithm1, hybrid::MoreauVariant::prox, hybrid::MoreauVariant::theta}) {
      std::vector<double> e;
      for (double hh : {1e-2, 1e-3}) {
        const auto r = hybrid::simulate_moreau(hm::PidLoop{}, hybrid::Vec<3>{2.0, 0.0, 0.0}, hybrid::Horizon{.t = 20.0},
                                               {.h = hh, .variant = v});
        double worst = 0.0;
        for (std::size_t q = 0; q < r.simulation.arc.size(); ++q) {
          const Eigen::Vector3d ex = ref.state_at(std::min(r.simulation.arc.t(q), 20.0));
          for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(r.simulation.arc.x(q)[c] - ex[c]));
        }
        e.push_back(worst);
      }
      orders[std::string(hybrid::to_string(v))] = {{"model", "pid-coulomb"}, {"x0", {2.0, 0.0, 0.0}}, {"horizon", 20.0},
                                                   {"error_h1e-2", e[0]}, {"error_h1e-3", e[1]}, {"order", std::log10(e[0] / e[1])}};
    }
    numbers["moreau_orders_pid_coulomb"] = orders;
    md << "## Moreau orders\n\npid-coulomb from (2, 0, 0) over [0, 20], sup error at the nodes against the semi-analytic "
          "solution (verification/coulomb_reference.hpp), observed order log10(e(1e-2)/e(1e-3)):\n\n"
       << "| variant | error h = 1e-2 | error h = 1e-3 | order |\n|---|---|---|---|\n";
    for (const auto& [k, v] : orders.items()) {
      md << "| " << k << " | " << json_num(v["error_h1e-2"]) << " | " << json_num(v["error_h1e-3"]) << " | " << json_num(v["order"]) << " |\n";
    }
    md << "\n";
  }

  // ---------------------------------------------------- Discrepancies
  md << "## Where the numbers disagree with the paper\n\n";
  int disagreements = 0;
  for (const auto& c : sampled) {
    if (c["agrees_with_paper"].get<bool>()) continue;
    ++disagreements;
    md << "- Sampled check " << c["certificate"].get<std::string>() << " on `" << c["model"].get<std::string>()
       << "`: the paper states \"" << c["paper_statement"].get<std::string>() << "\"; `hybridsim check` finds **"
       << c["verdict"].get<std::string>() << "**, flow worst " << json_num(c.value("flow_worst", json())) << " at "
       << fmt_json_vec(c.value("flow_counterexample", json())) << ", jump worst " << json_num(c.value("jump_worst", json()))
       << " at " << fmt_json_vec(c.value("jump_counterexample", json())) << ".";
    if (c["certificate"] == "Vhat35" && c.value("flow_counterexample", json()).is_array()) {
      const auto& x = c["flow_counterexample"];
      md << " There q = " << json_num(x[3]) << ", v = " << json_num(x[2]) << ": in C_stick the flow (33c) has v' = 0, so "
         << "<grad Vhat, f> = 2 phihat phihat' = 2 sigma phihat = " << fmt(2.0 * x[0].get<double>() * x[1].get<double>())
         << " > 0 = -c v^2; (35a) holds on C_slip (where f = A x̂) but on C_stick only where sigma phihat <= 0, which the "
            "solutions of interest satisfy (after a reset sign sigma = a and a phihat <= 0), see the along-solution check of fig16.";
    }
    md << "\n";
  }
  for (const auto& c : along) {
    if (c["agrees_with_paper"].get<bool>()) continue;
    ++disagreements;
    md << "- Along-solution check " << c["certificate"].get<std::string>() << " on " << c["figure"].get<std::string>()
       << ": expected " << c["paper_expects"].get<std::string>() << ", found " << c["verdict"].get<std::string>()
       << " (flow worst " << json_num(c.value("flow_worst_relative_increase", json())) << ", jump worst "
       << json_num(c.value("jump_worst_relative_increase", json())) << ").\n";
  }
  for (const auto& n : section8_notes) md << "- Section 8, " << n << ".\n";
  md << "- Fig. 24: Vbar (27) on the subcomponent (sigma, phi, v, q, tau) of (44) jumps up by about 4 Fs^2 at the sigma-resets "
        "during slip (phi+ = -phi leaves (phi - q Fs)^2 = (2 Fs)^2); the paper mentions only increases 'just preceding a "
        "stick-to-slip transition' (NOTES.md, Observations).\n";
  if (disagreements == 0) md << "- no certificate check disagrees with the paper's statements.\n";
  md << "\n";
  numbers["figures"] = figures;
  for (const Figure* f : {&f4, &f5, &f7, &f8, &f10, &f12, &f13, &f14, &f16, &f19, &f20, &f21, &f24, &fcl}) {
    numbers["figures"][f->id] = rep.figure_json(*f);
  }
  numbers["run"] = {{"quick", a.quick}, {"h", s.h}, {"sample_every", s.every}, {"horizon", s.T},
                    {"seconds", rep.elapsed()}};

  std::ofstream(rep.dir() / "numbers.json") << numbers.dump(2) << "\n";
  std::ofstream(rep.dir() / "report.md") << md.str();
  rep.progress("done");
  out << "report: " << (rep.dir() / "report.md").string() << "\n";
  return 0;
}

}  // namespace hybridsim
