#pragma once
// The representation distances of `hybridsim paper` (Lemmas 3 and 7), each
// one a `hybridsim compare` run (compare_command.hpp, run_compare itself):
// the relay inclusion by Moreau time-stepping, the automaton by CVODE with
// all jump branches explored over a grid of its free initial components (q,
// tau), the best complete match reported as a sup distance at the samples
// and as the (tau, eps)-closeness eps (the graphical distance, which allows
// the O(h) shift of the jump times of time-stepping).
// Header-only: one translation unit (paper_command.cpp) uses it.
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hybridsim/compare_command.hpp"
#include "hybridsim/paper_report.hpp"

namespace hybridsim::paper {

struct RepresentationCase {
  std::string lemma, inclusion, automaton;
  std::vector<double> x0;  // in the inclusion's components
  double T = 20.0, h = 1e-3;
  std::string variant = "prox";
};

inline CompareArguments compare_arguments(const RepresentationCase& c) {
  CompareArguments a;
  a.inclusion = c.inclusion;
  a.automaton = c.automaton;
  std::ostringstream x;
  x.precision(17);
  for (std::size_t i = 0; i < c.x0.size(); ++i) x << (i ? "," : "") << c.x0[i];
  a.x0 = x.str();
  std::ostringstream span;
  span.precision(17);
  span << "0," << c.T;
  a.tspan = span.str();
  a.dt = c.h;
  a.moreau_variant = c.variant;
  return a;
}

// One compare run; the JSON of run_compare plus the settings.
inline json representation_distance(const RepresentationCase& c) {
  const CompareArguments a = compare_arguments(c);
  std::ostringstream out;
  json e{{"lemma", c.lemma},        {"inclusion", c.inclusion}, {"automaton", c.automaton}, {"x0", c.x0},
         {"T", c.T},                {"h", c.h},                 {"moreau_variant", c.variant},
         {"cvode_rtol", a.rtol},    {"cvode_atol", a.atol},     {"cvode_max_step", 2e-3}};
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

inline void representation_table(const json& rows, std::ostringstream& md) {
  md << "| lemma | inclusion (Moreau) | automaton (CVODE) | x0 | h | matched automaton x0 | complete / solutions | sup distance | (tau, eps) eps |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  const auto num = [](const json& v) { return v.is_number() ? fmt(v.get<double>(), 3) : std::string("—"); };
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
       << " | " << num(r["sup_distance"]) << " | " << num(r["tau_eps"]) << " |\n";
  }
  md << "\n";
}

}  // namespace hybridsim::paper
