#include "hybridsim/memory_budget.hpp"

#include <cmath>
#include <sstream>

#include "hybrid/errors.hpp"
#include "hybrid/solvers/solver_registry.hpp"
#include "hybridsim/run_options.hpp"

namespace hybridsim {

void add_memory_budget_option(CLI::App& command, std::uint64_t& budget) {
  command.add_option("--memory-budget", budget, "refuse output larger than this many bytes (default 4 GiB)")
      ->check(CLI::PositiveNumber);
}

double arc_sample_bytes(int dim) { return 8.0 * (static_cast<double>(dim) + 2.0); }

void check_memory_budget(const std::string& what, double samples, double bytes_per_sample, std::uint64_t budget,
                         const std::string& hint) {
  const double bytes = samples * bytes_per_sample;
  if (bytes <= static_cast<double>(budget)) return;  // (NaN samples are refused too)
  std::ostringstream os;
  os.precision(3);
  os << what << " would hold about " << samples << " samples of " << bytes_per_sample << " bytes (" << bytes
     << " bytes), more than the memory budget of " << budget << " bytes (--memory-budget raises it" << hint << ")";
  throw hybrid::InvalidArgument(os.str());
}

void check_run_memory(const RunArguments& a, int dim, const hybrid::Horizon& horizon, std::size_t concurrent) {
  if (a.memory_budget == 0) throw hybrid::InvalidArgument("--memory-budget = 0 is invalid: must be > 0 bytes");
  if (a.out_csv.empty() || a.explore || !std::isfinite(horizon.t - horizon.t0)) return;
  const double span = horizon.t - horizon.t0;
  double samples = 0.0, bytes = arc_sample_bytes(dim);
  std::ostringstream os;
  os.precision(6);
  os << "run: TSPAN [" << horizon.t0 << ", " << horizon.t << "] with ";
  if (hybrid::solver_backend(a.solver).kind == hybrid::SolverKind::time_stepping) {
    if (!(a.moreau.h > 0.0) || a.moreau.sample_every <= 0) return;  // MoreauOptions::validate() says why
    // N = ⌈span / h⌉ steps (moreau_loop.hpp's expression), every
    // sample_every-th kept and the first, each with its multiplier λ.
    samples = std::ceil(span / a.moreau.h - 1e-9) / static_cast<double>(a.moreau.sample_every) + 1.0;
    bytes += 8.0;
    os << "--dt " << a.moreau.h;
  } else if (a.simulation.output_step > 0.0) {
    samples = span / a.simulation.output_step + 1.0;
    os << "--output-step " << a.simulation.output_step;
  } else {
    return;  // adaptive steps only: no size known in advance
  }
  if (concurrent > 1) os << " and " << concurrent << " solutions at once";
  check_memory_budget(os.str(), samples * static_cast<double>(concurrent), bytes, a.memory_budget,
                      "; without --out only the end is kept");
}

}  // namespace hybridsim
