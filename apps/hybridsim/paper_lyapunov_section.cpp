#include "hybridsim/paper_lyapunov_section.hpp"

#include "hybrid/models/pid_loops.hpp"
#include "hybrid/solvers/moreau_error_estimate.hpp"
#include "hybrid/verification/arc_allowances.hpp"
#include "hybridsim/paper_certificate_values.hpp"
#include "hybridsim/paper_format.hpp"
#include "hybridsim/paper_lyapunov_checks.hpp"

namespace hybridsim::paper {

namespace {

namespace hm = hybrid::models;
namespace hv = hybrid::verification;

// Fig. 10's PID (17) solutions again with the theta variant.
hybrid::MoreauOptions theta_options(const Settings& s) {
  hybrid::MoreauOptions o = figure_moreau_options(s);
  o.variant = hybrid::MoreauVariant::theta;
  return o;
}
std::vector<hybrid::HybridArc> pid_theta_arcs(const Settings& s) {
  std::vector<hybrid::HybridArc> arcs;
  for (const auto& x0 : coulomb_initial_conditions()) {
    arcs.push_back(hybrid::simulate_moreau(hm::PidLoop{}, x0, hybrid::Horizon{.t = s.T, .j = 1000000}, theta_options(s))
                       .simulation.arc);
  }
  return arcs;
}

// Moreau data: each kept interval is recomputed step by step from its
// start (solvers/moreau_error_estimate.hpp); the model is held with the
// allowance, which refers to it.
template <class M>
void moreau_allowance(AlongSolutionCheck& c, const M& model, const hybrid::MoreauOptions& o,
                      hybrid::StateGradient gradient) {
  struct Held {
    M model;
    hybrid::ErasedRelayModel erased;
  };
  auto held = std::make_shared<Held>(Held{model, {}});
  held->erased = hybrid::erase_relay(held->model);
  hybrid::MoreauAllowance a = hybrid::moreau_error_allowance(held->erased, o, std::move(gradient));
  c.flow_allowance = [held, f = a.flow_allowance](const hybrid::HybridArc& arc, std::size_t k) { return f(arc, k); };
  c.incomparable = a.without_estimate;
  c.allowance =
      "Moreau: 2 sum over the steps of |grad V| . max |second difference| of the computed states (each kept "
      "interval recomputed step by step)";
}

// CVODE data: the local error test's bound (verification/arc_allowances.hpp).
void cvode_allowance(AlongSolutionCheck& c, const hv::StateFunction& V) {
  const auto o = automaton_options();
  const hv::Certificate cert{.name = c.certificate, .V = V};
  c.flow_allowance = hv::integration_error_allowance(cert, o.rtol, o.atol);
  c.jump_allowance = c.flow_allowance;
  c.allowance = "CVODE: 10 sqrt(n) sum_i |dV/dx_i| (rtol |x_i| + atol), the local error test's bound";
}

AlongSolutionCheck row(const char* certificate, const char* figure, const char* model, std::string solver,
                       const char* expects, std::string note) {
  AlongSolutionCheck r;
  r.certificate = certificate;
  r.figure = figure;
  r.model = model;
  r.solver = std::move(solver);
  r.paper_expects = expects;
  r.note = std::move(note);
  return r;
}

json along_solution_checks(const Settings& s, const CoulombSolutions& c, const StribeckSolutions& st) {
  const std::string cv = kCvode;
  const hybrid::MoreauOptions mo = figure_moreau_options(s);
  hm::PidLoop stribeck_pid;
  stribeck_pid.stribeck = true;
  hm::ResetPidLoop stribeck_reset;
  stribeck_reset.stribeck = true;
  json along = json::array();
  const auto moreau = [&](AlongSolutionCheck row, const auto& model, const hybrid::MoreauOptions& o,
                          std::span<const hybrid::HybridArc> arcs, const hv::StateFunction& V,
                          const hybrid::StateGradient& gradient) {
    moreau_allowance(row, model, o, gradient);
    along.push_back(along_solution_check(row, arcs, V));
  };
  const auto cvode = [&](AlongSolutionCheck row, std::span<const hybrid::HybridArc> arcs, const hv::StateFunction& V) {
    cvode_allowance(row, V);
    along.push_back(along_solution_check(row, arcs, V));
  };
  moreau(row("V25", "fig10", "pid-coulomb", s.moreau(), "holds", "Prop. 1 (26)"), hm::PidLoop{}, mo, c.pid17, V25,
         V25_gradient);
  moreau(row("V25", "fig10 (theta)", "pid-coulomb", "Moreau theta 1/2, h = " + fmt(s.h), "holds",
             "Prop. 1 (26): the same initial conditions, the theta variant"),
         hm::PidLoop{}, theta_options(s), pid_theta_arcs(s), V25, V25_gradient);
  moreau(row("V25", "fig08", "pid-stribeck", s.moreau(), "fails",
             "negative control: with Stribeck friction PID hunts (Section 3.2, Fig. 8) and V (25) rises while "
             "it slips"),
         stribeck_pid, mo, st.pid17, V25, V25_gradient);
  cvode(row("Vbar27", "fig10", "hdelta-coulomb", cv, "holds", "Prop. 2"), c.hdelta23, V27);
  moreau(row("V25", "fig14", "reset-pid-coulomb", s.moreau(), "holds", "Theorem 2, Prop. 3"), hm::ResetPidLoop{}, mo,
         c.reset30, V25, V25_gradient);
  cvode(
      row("Vhat35", "fig16", "hdelta-reset-coulomb-shifted", cv, "holds",
          "(35); in C_stick <grad Vhat, f> = 2 sigma phihat, which is <= 0 along these solutions (sign sigma = a after "
          "a reset) though not on all of C_stick"),
      c.shifted33, V35);
  cvode(row("Vinf37", "fig19", "hdelta-stribeck-limit", cv, "fails",
            "Section 6.1: Vbar_inf rises while sticking with |phi| in (Finf, Fs)"),
        st.limit23, V37);
  moreau(row("Vinf37", "fig20", "reset-pid-coulomb-stribeck", s.moreau(), "fails",
             "Section 6.2: Vbar_inf (q = sign v) increases during stick, hunting persists"),
         stribeck_reset, mo, st.coulomb_reset38, Vinf_of_loop, Vinf_of_loop_gradient);
  cvode(row("Vbar27", "fig24", "hdelta-reset-stribeck", cv, "fails",
            "Section 6.5: Vbar (27) rises along (44); Vbar_e (47) was built for that"),
        st.hdelta44, V27_of_44);
  cvode(row("Ve47", "fig24", "hdelta-reset-stribeck", cv, "holds", "Prop. 4"), st.hdelta44, V47);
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
