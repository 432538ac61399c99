#include "hybrid/solvers/odeint_integrator.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hybrid {

namespace {

namespace odeint = boost::numeric::odeint;

// std::vector state: odeint sizes its temporaries once per stepper (see
// build()) and do_step/calc_state only run algebra over them, so advance()
// and interpolate() do not allocate; only a failure message does, once, at
// the end of a solution.
using State = std::vector<double>;
using Dopri5 = odeint::runge_kutta_dopri5<State>;
using DenseStepper = odeint::result_of::make_dense_output<Dopri5>::type;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Thrown by the right-hand side wrapper; odeint's controller cannot reject a
// NaN step (its error norm is max(init, |e_i|), and std::max drops a NaN), so
// the step has to be abandoned before odeint sees the value.
struct NonFiniteDerivative {
  int component;
  double value;
  double stage_time;
};

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

struct OdeintIntegrator::Impl {
  DenseStepper dense;
  bool built = false;
  int dim = -1;
  // Settings the stepper was built with: odeint fixes them at construction.
  double atol = 0.0, rtol = 0.0, max_dt = 0.0;

  FlowProblem problem;
  double t_stop = std::numeric_limits<double>::infinity();
  long max_steps = 0;
  long steps = 0;
  long rhs_calls = 0;
  bool stepped = false;  // dense output exists only after the first step
  State x;               // start state, clip restart state, state at t_stop
  State tmp;             // interpolate()
  State deriv_point;     // interpolate_derivative()
  State f0, x1, f1;      // initial step-size estimate

  // odeint's system concept: sys(x, dxdt, t), t the stage time (f may read
  // it: f(x, t, j)).
  struct Rhs {
    Impl* self;
    void operator()(const State& xs, State& dxdt, double t) const { self->eval(xs.data(), dxdt.data(), t); }
  };

  void eval(const double* xs, double* dxdt, double t) {
    ++rhs_calls;
    problem.rhs(problem.rhs_context, t, problem.j, xs, dxdt);
    for (int i = 0; i < dim; ++i) {
      if (!std::isfinite(dxdt[i])) throw NonFiniteDerivative{i, dxdt[i], t};
    }
  }

  // Odeint fixes tolerances and max_dt at construction, and its resizers
  // (`initially_resizer`) size the temporaries once and never again, so a
  // stepper is bound to one dimension: build() runs when the dimension or
  // those settings change (a new simulation), never between the segments of
  // one. make_dense_output(atol, rtol, max_dt, dopri5) is spelled out as its
  // factory does it, so that the controller's and Dopri5's temporaries are
  // sized here and the first do_step() does not allocate either.
  void build(int n, double a, double r, double m) {
    if (n != dim) {
      x.resize(n);
      tmp.resize(n);
      f0.resize(n);
      x1.resize(n);
      f1.resize(n);
      deriv_point.resize(n);
    }
    auto controlled = odeint::make_controlled(a, r, m, Dopri5());
    controlled.adjust_size(x);
    controlled.stepper().adjust_size(x);
    dense = DenseStepper(controlled);
    dim = n;
    atol = a;
    rtol = r;
    max_dt = m;
    built = true;
  }

  // Starting step size of Hairer–Nørsett–Wanner (Solving ODEs I, II.4), in
  // odeint's error weights (atol + rtol |x_i|, max norm): odeint leaves dt0
  // to the caller, and a dt0 far too large wastes rejected steps or
  // evaluates f at absurd trial states (a blow-up overflows there). Direct
  // calls, no throw: a non-finite f(x0) is reported by the first step.
  double initial_step(double t0, double cap) {
    const int n = dim;
    problem.rhs(problem.rhs_context, t0, problem.j, x.data(), f0.data());
    ++rhs_calls;
    double d0 = 0.0, d1 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double sc = atol + rtol * std::abs(x[i]);
      d0 = std::max(d0, std::abs(x[i]) / sc);
      d1 = std::max(d1, std::abs(f0[i]) / sc);
    }
    const double fallback = std::min(1e-6 * std::max(1.0, std::abs(t0)), cap);
    if (!std::isfinite(d0) || !std::isfinite(d1)) return fallback;
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, cap);
    for (int i = 0; i < n; ++i) x1[i] = x[i] + h0 * f0[i];
    problem.rhs(problem.rhs_context, t0 + h0, problem.j, x1.data(), f1.data());
    ++rhs_calls;
    double d2 = 0.0;
    for (int i = 0; i < n; ++i) d2 = std::max(d2, std::abs(f1[i] - f0[i]) / (atol + rtol * std::abs(x[i])));
    d2 /= h0;
    if (!std::isfinite(d2)) return h0;
    const double dm = std::max(d1, d2);
    // The embedded error estimate of Dopri5(4) is O(h^5): exponent 1/5, as in
    // Hairer's DOPRI5 code.
    const double h1 = dm <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dm, 1.0 / 5.0);
    return std::min({100.0 * h0, h1, cap});
  }

  StepReport failure(FlowFailure why, std::string message) {
    StepReport r;
    r.kind = StepReport::Kind::failure;
    r.failure = why;
    r.t = dense.current_time();
    r.step_begin = stepped ? dense.previous_time() : r.t;
    r.x = dense.current_state().data();
    r.message = std::move(message);
    return r;
  }
};

OdeintIntegrator::OdeintIntegrator() : impl_(std::make_unique<Impl>()) {}

OdeintIntegrator::~OdeintIntegrator() = default;

void OdeintIntegrator::start(const FlowProblem& problem, const SimulationOptions& options, double t0, const double* x0,
                             double t_stop) {
  Impl& s = *impl_;
  s.problem = problem;
  // max_dt = 0 is odeint's "no limit".
  const double max_dt = std::isfinite(options.max_step) ? options.max_step : 0.0;
  if (!s.built || s.dim != problem.dim || s.atol != options.atol || s.rtol != options.rtol || s.max_dt != max_dt) {
    s.build(problem.dim, options.atol, options.rtol, max_dt);
  }
  std::copy(x0, x0 + problem.dim, s.x.begin());
  s.t_stop = t_stop;
  s.max_steps = options.max_internal_steps;
  s.steps = 0;
  s.rhs_calls = 0;
  s.stepped = false;
  double cap = std::numeric_limits<double>::infinity();
  if (max_dt > 0.0) cap = max_dt;
  if (std::isfinite(t_stop)) cap = std::min(cap, t_stop - t0);
  s.dense.initialize(s.x, t0, s.initial_step(t0, cap));
}

StepReport OdeintIntegrator::advance() {
  Impl& s = *impl_;
  if (s.steps >= s.max_steps) {
    return s.failure(FlowFailure::too_much_work,
                     "ODEINT_TOO_MUCH_WORK: more than max_internal_steps = " + std::to_string(s.max_steps) +
                         " internal steps in one flow segment");
  }
  const double t = s.dense.current_time();
  try {
    // Odeint does not know t_stop and would step past it, evaluating f
    // beyond the horizon (where a model may already be undefined). Its next
    // try is exactly t + current_time_step() (rejections only shrink it), so
    // when that passes t_stop the stepper is restarted with the remaining
    // time as its step. initialize() discards the FSAL derivative: one
    // extra f evaluation per segment that reaches t_stop.
    if (std::isfinite(s.t_stop) && t + s.dense.current_time_step() > s.t_stop) {
      const State& xc = s.dense.current_state();
      std::copy(xc.begin(), xc.end(), s.x.begin());  // initialize() must not alias its own buffer
      s.dense.initialize(s.x, t, s.t_stop - t);
    }
    s.dense.do_step(Impl::Rhs{&s});
  } catch (const NonFiniteDerivative& e) {
    return s.failure(FlowFailure::nonfinite_rhs, "ODEINT_RHS_NOT_FINITE: the right-hand side returned component " +
                                                     std::to_string(e.component) + " = " + number(e.value) +
                                                     " at stage time " + number(e.stage_time) +
                                                     " of a step from t = " + number(t));
  } catch (const odeint::step_adjustment_error& e) {
    return s.failure(FlowFailure::error_test, std::string("ODEINT_STEP_ADJUSTMENT_ERROR: ") + e.what());
  } catch (const odeint::odeint_error& e) {
    // Odeint's own errors only: what the model throws reaches the engine,
    // which ends the solution with model_error (model_error.hpp).
    return s.failure(FlowFailure::other, std::string("ODEINT_EXCEPTION: ") + e.what());
  }
  ++s.steps;
  s.stepped = true;
  const State& xc = s.dense.current_state();
  for (int i = 0; i < s.dim; ++i) {
    if (!std::isfinite(xc[i])) {
      return s.failure(FlowFailure::nonfinite_state, "ODEINT_STATE_NOT_FINITE: component " + std::to_string(i) + " = " +
                                                         number(xc[i]) + " after a step from t = " + number(t));
    }
  }
  StepReport r;
  r.kind = StepReport::Kind::step;
  r.t = s.dense.current_time();
  r.step_begin = s.dense.previous_time();
  r.x = xc.data();
  // A clipped step ends on t_stop up to the rounding of t + (t_stop − t);
  // report t_stop itself, with the dense output there.
  if (std::isfinite(s.t_stop) && r.t >= s.t_stop - 4.0 * kEps * (std::abs(s.t_stop) + std::abs(t))) {
    if (r.t != s.t_stop) {
      s.dense.calc_state(s.t_stop, s.x);
      r.x = s.x.data();
    }
    r.kind = StepReport::Kind::stop_reached;
    r.t = s.t_stop;
    return r;
  }
  // Odeint has no minimum step: near a finite-time escape its steps shrink
  // like 1/|x| down to an ulp of t (QuadraticBlowup: 90 steps of 1–2 ulp,
  // x growing 6% per step on a time stamp that is mostly rounding, before
  // t + h == t). Below the engine's time resolution (100 ulp, the width it
  // brackets crossings to) a step tells the engine nothing.
  if (r.t - r.step_begin < 100.0 * kEps * std::abs(r.t)) {
    StepReport f = s.failure(FlowFailure::step_too_small,
                             "ODEINT_STEP_TOO_SMALL: accepted step h = " + number(r.t - r.step_begin) +
                                 " is below the time resolution 100 ulp(t)");
    f.t = t;  // the last time that still described the state
    return f;
  }
  return r;
}

void OdeintIntegrator::interpolate(double t, double* x) {
  Impl& s = *impl_;
  const double lo = s.dense.previous_time(), hi = s.dense.current_time();
  // The same slack as CVodeGetDky: t_stop may lie a rounding error past a
  // clipped step's end.
  const double slack = 100.0 * kEps * (std::abs(hi) + std::abs(hi - lo));
  if (!s.stepped || t < lo - slack || t > hi + slack) {
    throw std::out_of_range("OdeintIntegrator::interpolate: t = " + number(t) + " is outside the last step [" +
                            number(lo) + ", " + number(hi) + "]");
  }
  if (t == hi) {
    // calc_state at θ = 1 reproduces the step end only up to rounding.
    const State& xc = s.dense.current_state();
    std::copy(xc.begin(), xc.end(), x);
    return;
  }
  s.dense.calc_state(t, s.tmp);
  std::copy(s.tmp.begin(), s.tmp.end(), x);
}

// Dopri5's dense output does not expose its derivative: f at the dense
// output point stands for it (the two differ by the interpolation error,
// O(h⁴), which the engine's grazing check, a sign test, does not see). One
// right-hand side call, counted.
void OdeintIntegrator::interpolate_derivative(double t, double* dxdt) {
  Impl& s = *impl_;
  interpolate(t, s.deriv_point.data());
  ++s.rhs_calls;
  s.problem.rhs(s.problem.rhs_context, t, s.problem.j, s.deriv_point.data(), dxdt);
}

bool OdeintIntegrator::locates_events() const { return false; }

SolverStats OdeintIntegrator::segment_stats() const {
  SolverStats st;
  st.steps = impl_->steps;
  st.rhs_evaluations = impl_->rhs_calls;
  return st;
}

std::string OdeintIntegrator::name_for(const SimulationOptions&) { return "odeint-dopri5"; }

std::string OdeintIntegrator::name() const { return name_for({}); }

}  // namespace hybrid
