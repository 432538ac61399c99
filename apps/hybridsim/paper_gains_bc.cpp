#include "hybridsim/paper_gains_bc.hpp"

#include "hybrid/models/pid_loops.hpp"
#include "hybridsim/paper_arc_measures.hpp"
#include "hybridsim/paper_format.hpp"
#include "hybridsim/paper_table2.hpp"

namespace hybridsim::paper {

namespace {

namespace hm = hybrid::models;
using hybrid::HybridArc;

// One gain case: the figure of (30) (fig_c) and of (39) (fig_s).
struct GainCase {
  const Table2Gains& gains;
  std::string fig_c, fig_s, title_c, title_s;
};

// The initial conditions of Figs. 7 and 8 in physical coordinates (x_c,
// s - r, v), mapped to (16) with the new gains.
struct GainInitialConditions {
  std::vector<std::vector<double>> coulomb, stribeck;
};
GainInitialConditions mapped_initial_conditions(const hm::FrictionPidParameters& pa,
                                                const hm::FrictionPidParameters& pg) {
  GainInitialConditions ic;
  for (std::size_t k = 0; k < 5; ++k) {
    const hybrid::Vec<3> xc = pg.x_from_z(pa.z_from_x(coulomb_initial_conditions()[k]));
    ic.coulomb.push_back({xc[0], xc[1], xc[2], 2.0 * pa.delta});
    const hybrid::Vec<3> xs = pg.x_from_z(pa.z_from_x(stribeck_initial_state(stribeck_sigma0()[k], pa)));
    ic.stribeck.push_back({xs[0], xs[1], xs[2], 1.0});
  }
  return ic;
}

void gains_table(std::ostringstream& md, const std::string& name, double T, const json& rows) {
  md << "Gains (" << name << "), horizon " << T
     << ":\n\n| IC | resets of (30) | |x|_A(T) (30) | resets of (39) | |x|_A(T) (39) |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    md << "| " << (k + 1) << " | " << rows[k]["resets_30"].dump() << " | " << json_num(rows[k]["distA_end_30"]) << " | "
       << rows[k]["resets_39"].dump() << " | " << json_num(rows[k]["distA_end_39"]) << " |\n";
  }
  md << "\n";
}

// (30) and (39) with the case's gains from the mapped initial conditions:
// the two figures, the table, and the case's entry of resets_gains_bc.
json gain_case(PaperRun& run, const GainCase& c) {
  const Settings& s = run.s;
  const auto& [name, g] = c.gains;
  hm::FrictionPidParameters pg{.kp = g[0], .ki = g[1], .kd = g[2]};
  hm::ResetPidLoop rc;
  rc.p = pg;
  hm::TwoStepResetPid rs;
  rs.p = pg;
  const GainInitialConditions ic = mapped_initial_conditions(run.pa, pg);
  const std::string gtxt = " (kp, ki, kd) = (" + fmt(g[0]) + ", " + fmt(g[1]) + ", " + fmt(g[2]) + ")";
  Figure fc{c.fig_c,
            c.title_c + ": reset PID (30), Coulomb friction, gains (" + name + ")" + gtxt + ".",
            "reset-pid-coulomb",
            s.moreau(),
            ic.coulomb,
            {"sigma", "phi", "v", "tau"}};
  Figure fst{c.fig_s,
             c.title_s + ": reset PID (39), Stribeck friction, gains (" + name + ")" + gtxt + ".",
             "reset-pid-stribeck",
             s.moreau(),
             ic.stribeck,
             {"sigma", "phi", "v", "b"}};
  json rows = json::array();
  for (std::size_t k = 0; k < 5; ++k) {
    const HybridArc ac = moreau_arc(rc, Eigen::Map<const hybrid::Vec<4>>(ic.coulomb[k].data()), s.T, s);
    const HybridArc as = moreau_arc(rs, Eigen::Map<const hybrid::Vec<4>>(ic.stribeck[k].data()), s.T, s);
    run.rep.add_arc(fc, ac, c.fig_c + "_" + std::to_string(k) + ".csv");
    run.rep.add_arc(fst, as, c.fig_s + "_" + std::to_string(k) + ".csv");
    rows.push_back({{"x0_30", ic.coulomb[k]},
                    {"resets_30", ac.jump_count()},
                    {"reset_times_30", ac.jump_times()},
                    {"distA_end_30", dist_A(ac.x(ac.size() - 1))},
                    {"x0_39", ic.stribeck[k]},
                    {"resets_39", as.jump_count()},
                    {"distA_end_39", dist_A(as.x(as.size() - 1))}});
  }
  run.rep.open_figure(fc);
  run.rep.draw(fc, "t", "sigma,phi,v", "t", "sigma, phi, v");
  run.rep.draw(fc, "logdist", "", "logdist", "log10 |x|_A");
  run.rep.open_figure(fst);
  run.rep.draw(fst, "t", "sigma,phi,v", "t", "sigma, phi, v");
  run.rep.draw(fst, "logdist", "", "logdist", "log10 |x|_A");
  gains_table(run.md(), name, s.T, rows);
  run.add_figure(fc);
  run.add_figure(fst);
  return {{"kp", g[0]},
          {"ki", g[1]},
          {"kd", g[2]},
          {"models", {"reset-pid-coulomb", "reset-pid-stribeck"}},
          {"solver", "Moreau prox"},
          {"h", s.h},
          {"horizon", s.T},
          {"runs", rows}};
}

// Section 8 says of (30): case (b) "only three of the considered solutions
// experience a jump", case (c) "none of the considered solutions jumps more
// than once".
std::vector<std::string> section8_notes(const json& gains_bc) {
  std::vector<std::string> notes;
  for (const auto& [name, g] : gains_bc.items()) {
    long with_jumps = 0;
    for (std::size_t k = 0; k < g["runs"].size(); ++k) {
      const auto& r = g["runs"][k];
      with_jumps += r["resets_30"].get<long>() > 0 ? 1 : 0;
      if (r["resets_30"].get<long>() > 1) {
        notes.push_back(
            "gains (" + name + "), IC " + std::to_string(k + 1) + ": (30) resets " + r["resets_30"].dump() +
            " times, at t = " + r["reset_times_30"].dump() +
            " (a burst during the first slip, one reset every delta: (30c) holds during slip when "
            "phi sigma <= 0 and phi v <= 0; docs/paper_notes.md) where Section 8 says no solution resets more "
            "than once");
      }
    }
    notes.push_back("gains (" + name + "): " + std::to_string(with_jumps) +
                    " of 5 solutions of (30) reset at all (Section 8" +
                    (name == "b" ? std::string(", case (b): 'only three of the considered solutions experience a jump'")
                                 : std::string(", case (c): 'some resets are triggered ... none of the considered "
                                               "solutions jumps more than once'")) +
                    "; the paper's initial conditions are not given)");
  }
  return notes;
}

}  // namespace

std::vector<std::string> gains_bc_section(PaperRun& run) {
  run.rep.progress("Section 8: gains (b) and (c) (Figs. 29-32)");
  run.md()
      << "## Section 8: gains (b) and (c) of Table 2\n\nThe initial conditions are those of Figs. 7 and 8 in physical "
         "coordinates (x_c, s - r, v) (the same masses, positions and integrator states), mapped to (16) with the new "
         "gains.\n\n";
  const auto& gains = table2_gains();
  json gains_bc = json::object();
  gains_bc["b"] = gain_case(run, {gains[1], "fig29", "fig30", "Fig. 29", "Fig. 30"});
  gains_bc["c"] = gain_case(run, {gains[2], "fig31", "fig32", "Fig. 31", "Fig. 32"});
  run.numbers["resets_gains_bc"] = gains_bc;
  return section8_notes(gains_bc);
}

}  // namespace hybridsim::paper
