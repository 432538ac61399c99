#include "hybridsim/paper_discrepancies.hpp"

#include "hybridsim/paper_format.hpp"

namespace hybridsim::paper {

namespace {

// Vhat (35) fails on samples of C_stick: say why, at the counterexample.
void vhat35_explanation(const json& x, std::ostringstream& md) {
  md << " There q = " << json_num(x[3]) << ", v = " << json_num(x[2]) << ": in C_stick the flow (33c) has v' = 0, so "
     << "<grad Vhat, f> = 2 phihat phihat' = 2 sigma phihat = " << fmt(2.0 * x[0].get<double>() * x[1].get<double>())
     << " > 0 = -c v^2; (35a) holds on C_slip (where f = A x̂) but on C_stick only where sigma phihat <= 0, which the "
        "solutions of interest satisfy (after a reset sign sigma = a and a phihat <= 0), see the along-solution check "
        "of fig16.";
}

int sampled_disagreements(const json& sampled, std::ostringstream& md) {
  int n = 0;
  for (const auto& c : sampled) {
    if (c["agrees_with_paper"].get<bool>()) continue;
    ++n;
    md << "- Sampled check " << c["certificate"].get<std::string>() << " on `" << c["model"].get<std::string>()
       << "`: the paper states \"" << c["paper_statement"].get<std::string>() << "\"; `hybridsim check` finds **"
       << c["verdict"].get<std::string>() << "**, flow worst " << json_num(c.value("flow_worst", json())) << " at "
       << fmt_json_vec(c.value("flow_counterexample", json())) << ", jump worst "
       << json_num(c.value("jump_worst", json())) << " at " << fmt_json_vec(c.value("jump_counterexample", json()))
       << ".";
    if (c["certificate"] == "Vhat35" && c.value("flow_counterexample", json()).is_array()) {
      vhat35_explanation(c["flow_counterexample"], md);
    }
    md << "\n";
  }
  return n;
}

int along_disagreements(const json& along, std::ostringstream& md) {
  int n = 0;
  for (const auto& c : along) {
    if (c["agrees_with_paper"].get<bool>()) continue;
    ++n;
    md << "- Along-solution check " << c["certificate"].get<std::string>() << " on " << c["figure"].get<std::string>()
       << ": expected " << c["paper_expects"].get<std::string>() << ", found " << c["verdict"].get<std::string>()
       << " (largest rise beyond the allowance: flow " << json_num(c.value("flow_worst_excess", json())) << ", jump "
       << json_num(c.value("jump_worst_excess", json())) << ").\n";
  }
  return n;
}

}  // namespace

void discrepancies_section(PaperRun& run, const LyapunovResults& lyapunov,
                           const std::vector<std::string>& section8_notes) {
  auto& md = run.md();
  md << "## Where the numbers disagree with the paper\n\n";
  int disagreements = sampled_disagreements(lyapunov.sampled, md);
  disagreements += along_disagreements(lyapunov.along, md);
  for (const auto& n : section8_notes) md << "- Section 8, " << n << ".\n";
  md << "- Fig. 24: Vbar (27) on the subcomponent (sigma, phi, v, q, tau) of (44) jumps up by about 4 Fs^2 at the "
        "sigma-resets "
        "during slip (phi+ = -phi leaves (phi - q Fs)^2 = (2 Fs)^2); the paper mentions only increases 'just preceding "
        "a "
        "stick-to-slip transition' (docs/paper_notes.md).\n";
  if (disagreements == 0) md << "- no certificate check disagrees with the paper's statements.\n";
  md << "\n";
}

}  // namespace hybridsim::paper
