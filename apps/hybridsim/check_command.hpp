#pragma once
// `hybridsim check MODEL --lyapunov NAME [--samples N] [--seed S] [--rate c]`:
// the paper's named certificates (V25, Vbar27, Vhat35, Vinf37, Ve47) checked
// on seeded samples of the model's C and D (verification/lyapunov_check.hpp).
// JSON on stdout; exit 0 when the certificate holds, 1 when it fails, 3
// when undecided. With --prove, a proof on whole regions (check_prove.hpp).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "hybridsim/memory_budget.hpp"

namespace hybridsim {

struct CheckArguments {
  std::string model, lyapunov;
  std::vector<std::string> params;
  long samples = 100000;
  unsigned long seed = 1;
  double rate = -1.0;       // c in ⟨∇V, f⟩ ≤ −c w(x); negative: the certificate's own c
  double tolerance = 1e-9;  // relative to the size of the terms that cancel
  // --no-refine: the samples alone, without the local search from the worst
  // of them in the set (check_refinement.hpp).
  bool no_refine = false;
  // --along X0 (repeatable): check along the solutions from these initial
  // states instead of on samples (check_along.hpp), over --tspan, with
  // Moreau (--dt, --moreau-variant) for a relay inclusion, CVODE (--rtol,
  // --atol) for the other models.
  std::vector<std::string> along;
  std::string tspan = "0,20";
  double dt = 1e-3;
  std::string moreau_variant = "prox";
  double rtol = 1e-10, atol = 1e-12;
  // --prove: decide the conditions on all of C ∩ box and D ∩ box
  // (check_prove.hpp), examining at most --prove-boxes cells per region.
  bool prove = false;
  long prove_boxes = 400000;
  // --box NAME=LO,HI (repeatable): the box of one component, in place of
  // the certificate's, for the samples and the proof.
  std::vector<std::string> box;
  std::uint64_t memory_budget = kDefaultMemoryBudget;  // the samples of C and D, held at once
};

CLI::App* add_check_command(CLI::App& app, CheckArguments& a);
int run_check(const CheckArguments& a, std::ostream& out);

}  // namespace hybridsim
