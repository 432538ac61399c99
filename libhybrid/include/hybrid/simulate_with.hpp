#pragma once
// simulate_with(model, x0, horizon, options, integrator): the event-driven
// simulation of a HybridModel with a given flow integrator back end.
//
// Semantics (hybrid inclusions, Goebel–Sanfelice–Teel; HyEQ rules):
//
//   loop
//     if x not finite                                  → state_not_finite
//     if x ∈ D and (jump priority or x ∉ C or flow impossible)
//        if j = J                                      → j_reached
//        x ← G(x), j ← j + 1  (one sample with the same t)
//        if many jumps without flow time               → zeno_suspected
//     else if x ∉ C or flow impossible                 → left_C_and_D
//     else if t = T                                    → t_reached
//     else flow until an atom of C turns false or an atom of D turns true;
//          re-check membership just past the crossing: stop there when a jump
//          is due or x has left C, continue otherwise.
//
// "Flow impossible" is found, not assumed: a flow that leaves C within the
// root-time resolution of its start is no flow (flow priority on the
// boundary of C with an outward vector field jumps or ends).
#include <span>
#include <vector>

#include "hybrid/erased_model.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/flow_integrator.hpp"
#include "hybrid/horizon.hpp"
#include "hybrid/model.hpp"
#include "hybrid/simulation_options.hpp"
#include "hybrid/simulation_result.hpp"

namespace hybrid {

// The simulation loop on a type-erased model (compiled once).
SimulationResult simulate_erased(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                                 const SimulationOptions& options, FlowIntegrator& integrator);

namespace detail {
// Successor choices for explore(): the n-th jump whose G(x) has several
// elements takes choices[n] (0 beyond the end of choices); `counts` receives
// the number of successors of every such jump, in order.
struct BranchPlan {
  enum class Kind { successor, priority };
  std::vector<int> choices;
  std::vector<int> counts;
  std::vector<Kind> kinds;  // what each branch point was
  std::vector<int> taken;   // the choice the run made at each branch point
  // Also branch on every visit of C ∩ D (flow or jump), the other choice of
  // a hybrid inclusion without a priority rule.
  bool branch_on_priority = false;
};
SimulationResult simulate_planned(const ErasedModel& model, std::span<const double> x0, const Horizon& horizon,
                                  const SimulationOptions& options, FlowIntegrator& integrator, BranchPlan* plan);
}  // namespace detail

template <HybridModel M>
ErasedModel erase(const M& model) {
  constexpr int n = M::dim;
  ErasedModel e;
  e.dim = n;
  e.component_names = component_names<M>();
  e.flow_set = model.flow_set();
  e.jump_set = model.jump_set();
  e.context = &model;
  e.sets_read_hybrid_time = e.flow_set.reads_hybrid_time() || e.jump_set.reads_hybrid_time();
  // One thunk per form of f: flow(x) is called as before, without t or j.
  e.flow = [](const void* ctx, double t, long j, const double* x, double* dxdt) {
    const Vec<n> dx = flow_at(*static_cast<const M*>(ctx), Vec<n>(Eigen::Map<const Vec<n>>(x)), t, j);
    Eigen::Map<Vec<n>> out(dxdt);
    out = dx;
  };
  e.jump = [](const void* ctx, double t, long j, const double* x, std::vector<double>& out) {
    for (const Vec<n>& y : jump_successors(*static_cast<const M*>(ctx), Vec<n>(Eigen::Map<const Vec<n>>(x)), t, j)) {
      out.insert(out.end(), y.data(), y.data() + n);
    }
  };
  if constexpr (requires(const M& m, const Vec<n>& x) { m.check_initial_state(x); }) {
    e.check_initial = [](const void* ctx, const double* x) {
      static_cast<const M*>(ctx)->check_initial_state(Vec<n>(Eigen::Map<const Vec<n>>(x)));
    };
  }
  if constexpr (requires(const M& m, const Vec<n>& x) {
                  { m.prefers_jump(x) } -> std::convertible_to<bool>;
                }) {
    e.prefers_jump = [](const void* ctx, const double* x) {
      return static_cast<bool>(static_cast<const M*>(ctx)->prefers_jump(Vec<n>(Eigen::Map<const Vec<n>>(x))));
    };
  }
  return e;
}

template <HybridModel M>
SimulationResult simulate_with(const M& model, const Vec<M::dim>& x0, const Horizon& horizon,
                               const SimulationOptions& options, FlowIntegrator& integrator) {
  return simulate_erased(erase(model), std::span<const double>(x0.data(), M::dim), horizon, options, integrator);
}

}  // namespace hybrid
