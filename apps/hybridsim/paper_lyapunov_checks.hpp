#pragma once
// The Lyapunov checks of `hybridsim paper`:
//
//  - sampled: every (certificate, model) pairing `hybridsim check` accepts,
//    run through run_check itself (check_command.hpp), so the verdict, worst
//    value and counterexample are exactly what `hybridsim check MODEL
//    --lyapunov NAME --samples N --seed S` prints; next to each, what the
//    paper claims on that set (a "fails" where the paper claims nothing, or
//    states an exception, is no discrepancy; a "fails" where it claims the
//    condition holds is one, and the report says so);
//  - along solutions: the largest increase of a certificate between
//    consecutive samples of the figures' arcs beyond what the data's own
//    error allows (verification/lyapunov_check.hpp, check_along_arcs; the
//    allowances of arc_allowances.hpp and moreau_error_estimate.hpp), flow
//    and jump steps separately.
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "hybrid/hybrid_arc.hpp"
#include "hybrid/verification/lyapunov_check.hpp"
#include "hybridsim/paper_report.hpp"

namespace hybridsim::paper {

using nlohmann::json;

// A pairing and the paper's statement about it.
struct CertificateClaim {
  const char* certificate;  // --lyapunov
  const char* model;
  const char* statement;  // where the paper says what
  const char* expects;    // "holds" or "fails": what the statement implies for the sampled check
  // What the analysis of the check's set implies, where it differs from the
  // paper's statement (nullptr: the same), and the derivation.
  const char* analysis_expects = nullptr;
  const char* analysis = nullptr;
  const char* implied() const { return analysis_expects ? analysis_expects : expects; }
};

// The pairings of check_command.cpp (certificate → models) with the paper's claims.
const std::vector<CertificateClaim>& certificate_claims();

struct SampledCheckSettings {
  long samples = 100000;
  unsigned long seed = 1;
};

// Every pairing, through run_check. Appends a table to report.md.
json sampled_lyapunov_checks(const SampledCheckSettings& s, Report& rep);

// One along-solution check: the largest increase of V between consecutive
// samples of `arcs`, less what the data's own error allows for that step
// (allowance), divided by max V at their initial states, flow and jump steps
// apart, verdict against `tolerance` (V's rounding).
struct AlongSolutionCheck {
  std::string certificate, figure, model, solver, paper_expects, note;
  double tolerance = 1e-12;
  hybrid::verification::StepAllowance flow_allowance{}, jump_allowance{};
  std::string allowance;  // how the allowance is derived, for the report
  // Moreau data: the intervals without a second difference (a single step
  // between jumps), which get no allowance, counted while the check runs.
  std::shared_ptr<long> incomparable{};
};

json along_solution_check(const AlongSolutionCheck& c, std::span<const hybrid::HybridArc> arcs,
                          const hybrid::verification::StateFunction& V);

// report.md: the table of along-solution checks, then their notes.
void along_solution_table(const json& checks, std::ostringstream& md);

}  // namespace hybridsim::paper
