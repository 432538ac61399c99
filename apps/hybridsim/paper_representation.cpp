#include "hybridsim/paper_representation.hpp"

#include <sstream>

#include "hybridsim/compare_command.hpp"
#include "hybridsim/paper_arc_measures.hpp"
#include "hybridsim/paper_format.hpp"
#include "hybridsim/paper_shifted_representation.hpp"

namespace hybridsim::paper {

namespace {

// 17 significant digits: the compare run starts from exactly x0.
std::string exact_list(const std::vector<double>& v) {
  std::ostringstream x;
  x.precision(17);
  for (std::size_t i = 0; i < v.size(); ++i) x << (i ? "," : "") << v[i];
  return x.str();
}

CompareArguments compare_arguments(const RepresentationCase& c) {
  CompareArguments a;
  a.inclusion = c.inclusion;
  a.automaton = c.automaton;
  a.x0 = exact_list(c.x0);
  a.tspan = exact_list({0.0, c.T});
  a.dt = c.h;
  a.moreau_variant = c.variant;
  return a;
}

void representation_table(const json& rows, std::ostringstream& md) {
  md << "| lemma | inclusion (Moreau) | automaton (CVODE) | x0 | h | matched automaton x0 | complete / solutions | sup "
        "distance | (tau, eps) eps |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::string matched = "—";
    if (r.contains("matched_automaton_x0") && r["matched_automaton_x0"].is_object()) {
      matched.clear();
      for (const auto& [k, v] : r["matched_automaton_x0"].items()) {
        if (k == "q" || k == "tau") matched += (matched.empty() ? "" : ", ") + k + " = " + fmt(v.get<double>());
      }
    }
    md << "| " << r["lemma"].get<std::string>() << " | `" << r["inclusion"].get<std::string>() << "` "
       << r["moreau_variant"].get<std::string>() << " | `" << r["automaton"].get<std::string>() << "` | "
       << fmt_json_vec(r["x0"]) << " | " << fmt(r["h"].get<double>()) << " | " << matched << " | "
       << (r.contains("complete_solutions") ? r["complete_solutions"].dump() + " / " + r["automaton_solutions"].dump()
                                            : std::string("—"))
       << " | " << fmt3_or_dash(r["sup_distance"]) << " | " << fmt3_or_dash(r["tau_eps"]) << " |\n";
  }
  md << "\n";
}

}  // namespace

json representation_distance(const RepresentationCase& c) {
  const CompareArguments a = compare_arguments(c);
  std::ostringstream out;
  json e{{"lemma", c.lemma},
         {"inclusion", c.inclusion},
         {"automaton", c.automaton},
         {"x0", c.x0},
         {"T", c.T},
         {"h", c.h},
         {"moreau_variant", c.variant},
         {"cvode_rtol", a.rtol},
         {"cvode_atol", a.atol},
         {"cvode_max_step", 2e-3}};
  try {
    run_compare(a, out);
    const json r = json::parse(out.str());
    e["sup_distance"] = r.at("sup_distance");
    e["tau_eps"] = r.at("tau_eps");
    e["matched_automaton_x0"] = r.at("matched");
    e["candidates"] = r.at("candidates");
    e["automaton_solutions"] = r.at("solutions");
    e["complete_solutions"] = r.at("complete");
    e["message"] = r.at("message");
  } catch (const std::exception& ex) {
    e["sup_distance"] = nullptr;
    e["tau_eps"] = nullptr;
    e["error"] = ex.what();
  }
  return e;
}

LemmaRuns lemma_representation_runs(PaperRun& run) {
  const Settings& s = run.s;
  run.rep.progress("Representation distances (Lemmas 3, 7): hybridsim compare x " +
                   std::to_string(10 * s.rep_steps.size()));
  const auto& coulomb_x0 = coulomb_initial_conditions();
  const auto& sig0 = stribeck_sigma0();
  LemmaRuns l;
  l.matched3.resize(5);
  l.matched7.resize(5);
  for (double hh : s.rep_steps) {
    for (std::size_t k = 0; k < 5; ++k) {
      json r3 = representation_distance({.lemma = "Lemma 3",
                                         .inclusion = "pid-coulomb",
                                         .automaton = "hdelta-coulomb",
                                         .x0 = to_std(coulomb_x0[k]),
                                         .T = s.T_rep,
                                         .h = hh});
      if (hh == s.rep_steps.front()) l.matched3[k] = r3.value("matched_automaton_x0", json());
      l.lemma3.push_back(r3);
      const hybrid::Vec<3> xs = stribeck_initial_state(sig0[k], run.pa);
      json r7 = representation_distance({.lemma = "Lemma 7",
                                         .inclusion = "reset-pid-stribeck",
                                         .automaton = "hdelta-reset-stribeck",
                                         .x0 = {xs[0], xs[1], xs[2], 1.0},
                                         .T = s.T_rep,
                                         .h = hh});
      if (hh == s.rep_steps.front()) l.matched7[k] = r7.value("matched_automaton_x0", json());
      l.lemma7.push_back(r7);
    }
  }
  return l;
}

void representation_section(PaperRun& run, const LemmaRuns& lemmas, const json& conjecture1_rows) {
  auto& md = run.md();
  md << "## Representation distances\n\n"
     << "Lemma 3 (pid-coulomb vs hdelta-coulomb) and Lemma 7 (reset-pid-stribeck, i.e. (39), vs hdelta-reset-stribeck, "
        "i.e. "
        "(44)), each a `hybridsim compare` run over [0, "
     << run.s.T_rep
     << "]: Moreau prox at step h against CVODE (rtol 1e-10, atol 1e-12, max step 2e-3) with every jump branch "
        "explored from the candidate initial q in {-1, 0, 1} and tau in {0, delta/2, delta, 3 delta/2, 2 delta}; the "
        "best "
        "complete match. sup distance: max over the automaton's samples of |x_a(t) - x(t)|; (tau, eps): the graphical "
        "distance (jump times may differ by eps). The lemmas claim exact equality: the distances are the time-stepping "
        "error, and shrink with h.\n\n";
  representation_table(lemmas.lemma3, md);
  representation_table(lemmas.lemma7, md);
  md << "For Lemma 7 the sup distance stays near 2 |phi| for every h: time-stepping detects sigma = 0 (41) one step "
        "after "
        "the crossing, so the phi+ = -phi and b+ = -b jumps of the two solutions are O(h) apart in t and, compared at "
        "equal t, "
        "differ by the jump itself; the (tau, eps) distance, which allows that shift, shrinks with h.\n\n";
  conjecture1_table(run, conjecture1_rows);
  run.numbers["representation"] = {
      {"lemma3", lemmas.lemma3}, {"lemma7", lemmas.lemma7}, {"conjecture1_33_vs_30", conjecture1_rows}};
}

}  // namespace hybridsim::paper
