#pragma once
// Boost.Odeint 1.74 as a FlowIntegrator: explicit Dormand–Prince 5(4) with
// step-size control and its free 4th-order dense output
// (make_dense_output(atol, rtol, max_dt, runge_kutta_dopri5)). Non-stiff
// flows only; options.method (bdf/adams) is a CVODE choice and is ignored.
//
// Odeint has no event support (docs/numerics.md): locates_events() is
// false, and the engine compares every guard's truth at step ends (and
// interior samples) and brackets a change on interpolate(), which is
// calc_state() on the last step.
//
// Pitfalls handled here: odeint steps past any end time it is not told
// about, so the step is clipped to land on t_stop and t_stop is reported
// exactly; NaN error estimates are accepted by odeint's controller
// (`err > 1` is false), so a non-finite derivative is stopped in the
// right-hand side instead; odeint's exceptions (step_adjustment_error after
// 500 rejections) become failure reports, each with its FlowFailure kind; its integrate_* step limits are
// per call, so the engine's per-segment max_internal_steps is counted here.
#include <memory>
#include <string>

#include "hybrid/flow_integrator.hpp"
#include "hybrid/simulate_with.hpp"

namespace hybrid {

class OdeintIntegrator final : public FlowIntegrator {
 public:
  OdeintIntegrator();
  ~OdeintIntegrator() override;
  OdeintIntegrator(const OdeintIntegrator&) = delete;
  OdeintIntegrator& operator=(const OdeintIntegrator&) = delete;

  void start(const FlowProblem& problem, const SimulationOptions& options, double t0, const double* x0,
             double t_stop) override;
  StepReport advance() override;
  void interpolate(double t, double* x) override;
  void interpolate_derivative(double t, double* dxdt) override;
  bool locates_events() const override;
  SolverStats segment_stats() const override;
  std::string name() const override;
  // The name a run with `options` reports (the same for every option).
  static std::string name_for(const SimulationOptions& options);

 private:
  struct Impl;  // keeps the odeint headers out of every includer
  std::unique_ptr<Impl> impl_;
};

// hybrid::simulate with the Odeint back end instead of CVODE.
template <HybridModel M>
SimulationResult simulate_odeint(const M& model, const Vec<M::dim>& x0, const Horizon& horizon,
                                 const SimulationOptions& options = {}) {
  OdeintIntegrator odeint;
  return simulate_with(model, x0, horizon, options, odeint);
}

}  // namespace hybrid
