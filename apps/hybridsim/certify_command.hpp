#pragma once
// `hybridsim certify MODEL [--family quadratic|piecewise-quadratic]`: a
// Lyapunov certificate searched by semidefinite programming
// (verification/certificate_synthesis.hpp, solved by CSDP:
// csdp_solver.hpp), then proved on the model's search box like `check
// --prove` (check_prove.hpp): an SDP solver's floating-point answer is not a
// proof. JSON on stdout: verdict `found` (the pieces' matrices, proved:
// true; exit 0), `infeasible` (no certificate of the family: CSDP's Farkas
// certificate checked; exit 1) or `undecided` (the solver failed, or what
// it found could not be proved; exit 3).
#include <CLI/CLI.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace hybridsim {

struct CertifyArguments {
  std::string model;
  std::vector<std::string> params;
  std::string family = "piecewise-quadratic";
  // The proof of what was found (as check --prove): absolute tolerance; the
  // declaration compared on `samples` samples of C and D.
  double tolerance = 1e-6;
  long samples = 20000;
  unsigned long seed = 1;
  long prove_boxes = 400000;
};

CLI::App* add_certify_command(CLI::App& app, CertifyArguments& a);
int run_certify(const CertifyArguments& a, std::ostream& out);

}  // namespace hybridsim
