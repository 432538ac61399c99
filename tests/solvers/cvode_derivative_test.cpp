// CvodeIntegrator::interpolate_derivative at a step's end takes CVODE's
// Nordsieck column z_1 times 1/h instead of calling CVodeGetDky(t_n, 1),
// claiming the same doubles (cvode_integrator.cpp says why). Checked here
// against CVodeGetDky itself (CvodeIntegrator::dky) at every step end of
// nonlinear problems, BDF and Adams, across restarts and with a root
// function, bit for bit: the engine's grazing and location decisions read
// these rates, so "close" would not keep its results unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hybrid/flow_integrator.hpp"
#include "hybrid/simulation_options.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"

namespace hybrid {
namespace {

// Van der Pol with μ = 5 (stiff enough for BDF to change order and step
// size often) and a third component x3' = sin(x1 x2), so no component is
// linear in t.
void van_der_pol(const void*, double, long, const double* x, double* dxdt) {
  constexpr double mu = 5.0;
  dxdt[0] = x[1];
  dxdt[1] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
  dxdt[2] = std::sin(x[0] * x[1]);
}

void x0_crossings(const void*, double, const double* x, double* r) { r[0] = x[0]; }

// Steps until t_end; at every step end, the two derivatives. Returns the
// number of step ends compared.
int compare_step_ends(CvodeIntegrator& cvode, const SimulationOptions& o, const FlowProblem& p, double t0,
                      std::vector<double> x0, double t_end) {
  cvode.start(p, o, t0, x0.data(), t_end);
  std::vector<double> fast(3), reference(3);
  int compared = 0;
  for (int k = 0; k < 100000; ++k) {
    const StepReport rep = cvode.advance();
    if (rep.kind == StepReport::Kind::failure) {
      ADD_FAILURE() << rep.message;
      break;
    }
    cvode.interpolate_derivative(rep.t, fast.data());
    cvode.dky(rep.t, 1, reference.data());
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(std::memcmp(&fast[i], &reference[i], sizeof(double)), 0)
          << "t = " << rep.t << ", component " << i << ": " << fast[i] << " vs CVodeGetDky " << reference[i];
    }
    ++compared;
    if (rep.kind == StepReport::Kind::stop_reached) break;
  }
  return compared;
}

void check_method(FlowMethod method) {
  SimulationOptions o;
  o.method = method;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.max_internal_steps = 100000;
  FlowProblem p;
  p.dim = 3;
  p.rhs = &van_der_pol;
  CvodeIntegrator cvode;
  // Two segments (the second a restart at another point, as after a jump),
  // then one with a root function: its root returns are compared as well
  // (they fall inside the step, where the fast path does not apply).
  EXPECT_GT(compare_step_ends(cvode, o, p, 0.0, {2.0, 0.0, 0.0}, 20.0), 200);
  EXPECT_GT(compare_step_ends(cvode, o, p, 20.0, {-1.0, 3.0, 0.5}, 35.0), 100);
  const int direction = 0;
  p.event_count = 1;
  p.events = &x0_crossings;
  p.event_directions = &direction;
  EXPECT_GT(compare_step_ends(cvode, o, p, 0.0, {2.0, 0.0, 0.0}, 20.0), 200);
}

TEST(CvodeDerivative, StepEndDerivativeIsCVodeGetDkyBitForBitBdf) { check_method(FlowMethod::bdf); }
TEST(CvodeDerivative, StepEndDerivativeIsCVodeGetDkyBitForBitAdams) { check_method(FlowMethod::adams); }

}  // namespace
}  // namespace hybrid
