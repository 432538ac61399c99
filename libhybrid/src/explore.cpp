#include "hybrid/explore.hpp"

#include <algorithm>

namespace hybrid {

void ExploreLimits::validate() const {
  if (max_solutions <= 0) {
    throw InvalidArgument("max_solutions = " + std::to_string(max_solutions) + " is invalid: must be > 0");
  }
}

ExploreResult explore_erased(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                             const SimulationOptions& options, FlowIntegrator& integrator,
                             const ExploreLimits& limits) {
  limits.validate();
  ExploreResult out;
  std::vector<std::vector<int>> pending{{}};  // choice prefixes still to run
  while (!pending.empty()) {
    if (static_cast<long>(out.solutions.size()) >= limits.max_solutions) {
      out.truncated = true;
      out.message = "stopped at max_solutions = " + std::to_string(limits.max_solutions) + " with " +
                    std::to_string(pending.size()) + " branches unexplored";
      return out;
    }
    detail::BranchPlan plan;
    plan.branch_on_priority = limits.branch_on_priority;
    plan.choices = std::move(pending.back());
    pending.pop_back();
    SimulationResult r = detail::simulate_planned(model, x0, horizon, options, integrator, &plan);
    // Beyond the prefix the run took successor 0, or the options' priority
    // on C ∩ D: every other choice there starts a new solution. Pushed in
    // reverse so the stack pops them in order.
    const std::size_t fixed = plan.choices.size();
    std::vector<int> taken = plan.taken;
    for (std::size_t i = plan.counts.size(); i-- > fixed;) {
      for (int c = plan.counts[i] - 1; c >= 0; --c) {
        if (c == taken[i]) continue;
        std::vector<int> prefix(taken.begin(), taken.begin() + static_cast<std::ptrdiff_t>(i));
        prefix.push_back(c);
        pending.push_back(std::move(prefix));
      }
    }
    out.solutions.push_back({std::move(r), std::move(taken)});
  }
  out.message = "all " + std::to_string(out.solutions.size()) + " maximal solutions within the horizon";
  return out;
}

}  // namespace hybrid
