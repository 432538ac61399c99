#pragma once
// `hybridsim compare --inclusion MODEL --automaton MODEL --x0 ... --dt H`:
// the representation check of verification/representation_check.hpp between
// a relay inclusion (Moreau) and an automaton (CVODE, all branches), on the
// components the two models share by name; the automaton's other components
// (q, tau, a, b) are searched. Prints the report as JSON; exit 0 when a
// complete matching automaton solution was found, 1 otherwise.
#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace hybridsim {

struct CompareArguments {
  std::string inclusion, automaton, x0, tspan = "0,20";
  std::vector<std::string> params;  // applied to both models where they exist
  double dt = 1e-3;
  std::string moreau_variant = "prox";
  double theta = 0.5;
  double tau = 1e300;
  double rtol = 1e-10, atol = 1e-12;
};

CLI::App* add_compare_command(CLI::App& app, CompareArguments& a);
int run_compare(const CompareArguments& a, std::ostream& out);

}  // namespace hybridsim
