#include "hybridsim/paper_lyapunov_section.hpp"

#include "hybrid/models/pid_loops.hpp"
#include "hybridsim/paper_certificate_values.hpp"
#include "hybridsim/paper_format.hpp"
#include "hybridsim/paper_lyapunov_checks.hpp"

namespace hybridsim::paper {

namespace {

namespace hm = hybrid::models;

// Fig. 10's PID (17) solutions again with the theta variant, whose V (25)
// only moves by round-off, so every step can be checked.
std::vector<hybrid::HybridArc> pid_theta_arcs(const Settings& s) {
  std::vector<hybrid::HybridArc> arcs;
  for (const auto& x0 : coulomb_initial_conditions()) {
    arcs.push_back(hybrid::simulate_moreau(hm::PidLoop{}, x0, hybrid::Horizon{.t = s.T},
                                           {.h = s.h, .variant = hybrid::MoreauVariant::theta, .sample_every = s.every})
                       .simulation.arc);
  }
  return arcs;
}

// Moreau data: Algorithm 1 / prox is explicit in the smooth part and
// raises V (25) by O(h) in the step where a slip starts from v = 0 with
// |phi| > Fs (measured from (1, 2.5, 0): 7.8e-4 V at h = 1e-3, 7.8e-5 V at
// 1e-4; the theta variant: round-off only), so those checks allow h
// (relative) and skip the first kept sample interval (the start from v = 0).
json along_solution_checks(const Settings& s, const CoulombSolutions& c, const StribeckSolutions& st) {
  const double allowance = s.h;
  const std::string cv = kCvode;
  const std::string moreau_note =
      "; Moreau data: tolerance h for the scheme's O(h) error, first sample interval not checked (prox raises V by "
      "O(h) in "
      "the step where slip starts from v = 0, |phi| > Fs)";
  json along = json::array();
  along.push_back(along_solution_check(
      {"V25", "fig10", "pid-coulomb", s.moreau(), "holds", "Prop. 1 (26)" + moreau_note, allowance, 1}, c.pid17, V25));
  along.push_back(
      along_solution_check({"V25", "fig10 (theta)", "pid-coulomb", "Moreau theta 1/2, h = " + fmt(s.h), "holds",
                            "Prop. 1 (26): the same initial conditions, the theta variant, every step checked", 1e-9},
                           pid_theta_arcs(s), V25));
  along.push_back(
      along_solution_check({"Vbar27", "fig10", "hdelta-coulomb", cv, "holds", "Prop. 2", 1e-8}, c.hdelta23, V27));
  along.push_back(along_solution_check(
      {"V25", "fig14", "reset-pid-coulomb", s.moreau(), "holds", "Theorem 2, Prop. 3" + moreau_note, allowance, 1},
      c.reset30, V25));
  along.push_back(along_solution_check({"Vhat35", "fig16", "hdelta-reset-coulomb-shifted", cv, "holds",
                                        "(35); in C_stick <grad Vhat, f> = 2 sigma phihat, which is <= 0 along these "
                                        "solutions (sign sigma = a after a reset) "
                                        "though not on all of C_stick",
                                        1e-8},
                                       c.shifted33, V35));
  along.push_back(along_solution_check({"Vinf37", "fig19", "hdelta-stribeck-limit", cv, "fails",
                                        "Section 6.1: Vbar_inf rises while sticking with |phi| in (Finf, Fs)", 1e-8},
                                       st.limit23, V37));
  along.push_back(along_solution_check(
      {"Vinf37", "fig20", "reset-pid-coulomb-stribeck", s.moreau(), "fails",
       "Section 6.2: Vbar_inf (q = sign v) increases during stick, hunting persists" + moreau_note, allowance, 1},
      st.coulomb_reset38, Vinf_of_loop));
  along.push_back(
      along_solution_check({"Vbar27", "fig24", "hdelta-reset-stribeck", cv, "fails",
                            "Section 6.5: Vbar (27) rises along (44); Vbar_e (47) was built for that", 1e-8},
                           st.hdelta44, V27_of_44));
  along.push_back(
      along_solution_check({"Ve47", "fig24", "hdelta-reset-stribeck", cv, "holds", "Prop. 4", 1e-8}, st.hdelta44, V47));
  return along;
}

}  // namespace

LyapunovResults lyapunov_section(PaperRun& run, const CoulombSolutions& coulomb, const StribeckSolutions& stribeck) {
  const Settings& s = run.s;
  run.rep.progress("Lyapunov checks on samples: hybridsim check x " + std::to_string(certificate_claims().size()) +
                   " (" + std::to_string(s.check_samples) + " samples per set)");
  LyapunovResults r;
  r.sampled = sampled_lyapunov_checks({.samples = s.check_samples, .seed = 1}, run.rep);
  run.rep.progress("Lyapunov checks along the figures' solutions");
  r.along = along_solution_checks(s, coulomb, stribeck);
  along_solution_table(r.along, run.md());
  run.numbers["lyapunov_checks"] = r.sampled;
  run.numbers["lyapunov_along_solutions"] = r.along;
  return r;
}

}  // namespace hybridsim::paper
