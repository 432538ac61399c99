#pragma once
// CVODE (SUNDIALS 6.4) as a FlowIntegrator: BDF with a dense direct linear
// solver (stiff-safe default) or Adams with a fixed-point nonlinear solver,
// CV_ONE_STEP stepping with a stop time, dense output through CVodeGetDky,
// and CVODE's rootfinding on the problem's event functions (CVodeRootInit,
// CVodeSetRootDirection): a sign change is reported as StepReport::Kind::root
// at CVODE's after-crossing end of the bracket (docs/numerics.md).
//
// One CVODE memory block lives as long as the integrator and is re-used with
// CVodeReInit after every jump; CVodeReInit resets CVODE's counters, so
// segment_stats() reports one segment and the engine accumulates.
//
// Pitfalls handled here (docs/numerics.md): CVODE's 500-step default (the
// engine's per-segment limit `max_internal_steps` replaces it), Adams needs a
// fixed-point nonlinear solver, error messages are captured instead of
// printed, a non-finite f(x) is a recoverable right-hand-side error (CVODE
// cuts the step) remembered so the failure is reported as nonfinite_rhs
// whatever flag CVODE ends with.
#include <memory>
#include <string>

#include "hybrid/flow_integrator.hpp"

namespace hybrid {

class CvodeIntegrator final : public FlowIntegrator {
 public:
  CvodeIntegrator();
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void start(const FlowProblem& problem, const SimulationOptions& options, double t0, const double* x0,
             double t_stop) override;
  StepReport advance() override;
  void interpolate(double t, double* x) override;
  void interpolate_derivative(double t, double* dxdt) override;
  bool locates_events() const override;
  SolverStats segment_stats() const override;
  std::string name() const override;
  // The name a run with `options` reports (name() after start()).
  static std::string name_for(const SimulationOptions& options);
  // CVodeGetDky of order k at t (valid on the last step): what interpolate
  // and interpolate_derivative return, the latter by a shortcut at the
  // step's end that tests compare with this.
  void dky(double t, int k, double* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hybrid
