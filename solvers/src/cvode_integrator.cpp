#include "hybrid/solvers/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "hybrid/solvers/sundials_compat.hpp"

namespace hybrid {

namespace {
// CVodeGetReturnFlagName returns a malloc'ed string the caller must free
// (SUNDIALS 6.4); a leak under LeakSanitizer otherwise.
std::string flag_name(long flag) {
  char* p = CVodeGetReturnFlagName(flag);
  std::string s = p ? p : "unknown CVODE flag";
  std::free(p);
  return s;
}

// The failure kind of a CVode() return flag. The RHSFUNC flags are all
// non-finite f: the right-hand side wrapper fails for nothing else.
FlowFailure failure_of(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return FlowFailure::too_much_work;
    case CV_ERR_FAILURE:
      return FlowFailure::error_test;
    case CV_CONV_FAILURE:
      return FlowFailure::convergence;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return FlowFailure::nonfinite_rhs;
    default:
      return FlowFailure::other;
  }
}
}  // namespace

struct CvodeIntegrator::Impl {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector ytmp = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  int dim = -1;
  FlowMethod method = FlowMethod::bdf;

  FlowProblem problem;
  double t_stop = std::numeric_limits<double>::infinity();
  double t_start = 0.0;
  long max_steps = 0;
  std::string last_error;
  bool nonfinite_rhs = false;  // f(x) was not finite at some evaluation of this segment
  // Root functions registered with CVodeRootInit (their count; −1: none yet).
  // CVodeReInit keeps them and their directions, so they are registered again
  // only when the problem's event functions change.
  int roots_registered = -1;
  const void* roots_for = nullptr;
  std::vector<int> root_directions;
  std::vector<int> roots_found;
  long roots_in_segment = 0;
  // The last step's end and size (CVodeGetCurrentTime, CVodeGetLastStep);
  // NaN until a step of this segment is taken.
  double step_end = std::numeric_limits<double>::quiet_NaN();
  double step_size = 0.0;
  // The Nordsieck column z_1's data (CVodeGetNonlinearSystemData, once per
  // CVODE memory: CVodeInit allocates the history, CVodeReInit keeps it).
  const double* z1 = nullptr;

  ~Impl() { release(); }

  SolverStats current() const {
    SolverStats st;
    long v = 0;
    CVodeGetNumSteps(mem, &v);
    st.steps = v;
    CVodeGetNumRhsEvals(mem, &v);
    st.rhs_evaluations = v;
    if (method == FlowMethod::bdf) {
      CVodeGetNumLinRhsEvals(mem, &v);  // finite-difference Jacobians cost rhs calls too
      st.rhs_evaluations += v;
    }
    CVodeGetNumErrTestFails(mem, &v);
    st.error_test_failures = v;
    CVodeGetNumNonlinSolvIters(mem, &v);
    st.nonlinear_iterations = v;
    if (roots_registered > 0) {
      CVodeGetNumGEvals(mem, &v);
      st.guard_evaluations = v;
    }
    st.integrator_roots = roots_in_segment;
    return st;
  }

  void release() {
    if (mem) CVodeFree(&mem);
    if (NLS) SUNNonlinSolFree(NLS);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ytmp) N_VDestroy(ytmp);
    mem = nullptr;
    NLS = nullptr;
    LS = nullptr;
    A = nullptr;
    y = ytmp = nullptr;
    z1 = nullptr;
    dim = -1;
    roots_registered = -1;
    roots_for = nullptr;
  }

  // An exception from the model, caught in a callback (CVODE is C: nothing
  // may unwind through it) and rethrown by advance() once CVode() returned.
  std::exception_ptr fault;

  [[gnu::hot]] static int rhs(sunrealtype t, N_Vector x, N_Vector dxdt, void* user) {
    auto* self = static_cast<Impl*>(user);
    double* out = N_VGetArrayPointer(dxdt);  // once: each call goes through the vector's ops table
    try {
      self->problem.rhs(self->problem.rhs_context, t, self->problem.j, N_VGetArrayPointer(x), out);
    } catch (...) {
      self->fault = std::current_exception();
      return -1;  // unrecoverable: CVode() returns at once
    }
    for (int i = 0; i < self->dim; ++i) {
      if (!std::isfinite(out[i])) {
        self->nonfinite_rhs = true;  // remembered: CVODE's final flag may be a convergence failure
        return 1;                    // recoverable: CVODE cuts the step
      }
    }
    return 0;
  }
  // CVODE's root function: the problem's event functions at y.
  [[gnu::hot]] static int root_values(sunrealtype t, N_Vector x, sunrealtype* r, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->problem.events(self->problem.event_context, t, N_VGetArrayPointer(x), r);
    } catch (...) {  // a set's atom threw: as in rhs()
      self->fault = std::current_exception();
      return -1;
    }
    return 0;
  }

  // CVodeRootInit once per set of event functions: CVodeReInit keeps the
  // functions, their directions and CVODE's inactive-root bookkeeping (which
  // it recomputes at the first step of every segment: a function exactly
  // zero at the start is inactive until it moves away from zero, and its
  // leaving zero is never reported; the engine's own check of truths at
  // step ends sees that change).
  void register_roots(const FlowProblem& p) {
    const int count = p.events ? p.event_count : 0;
    const bool same = count == roots_registered && p.event_context == roots_for &&
                      std::equal(root_directions.begin(), root_directions.end(), p.event_directions);
    if (same) return;
    check(CVodeRootInit(mem, count, count > 0 ? &root_values : nullptr), "CVodeRootInit");
    root_directions.assign(p.event_directions, p.event_directions + count);
    if (count > 0) {
      check(CVodeSetRootDirection(mem, root_directions.data()), "CVodeSetRootDirection");
      // Zero at the start is expected (a state on a boundary after a jump):
      // no warning for it.
      check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
    }
    roots_found.assign(count, 0);
    roots_registered = count;
    roots_for = p.event_context;
  }

  static void on_error(int code, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<Impl*>(user);
    std::ostringstream os;
    os << module << "::" << function << " (" << code << "): " << msg;
    self->last_error = os.str();
  }

  void check(int flag, const char* call) {
    if (flag < 0) {
      throw std::runtime_error(std::string("CVODE set-up failed in ") + call + ": " + flag_name(flag) +
                               (last_error.empty() ? "" : " — " + last_error));
    }
  }

  void build(const FlowProblem& p, FlowMethod m, double t0) {
    release();
    dim = p.dim;
    method = m;
    y = N_VNew_Serial(dim, ctx);
    ytmp = N_VNew_Serial(dim, ctx);
    mem = CVodeCreate(m == FlowMethod::bdf ? CV_BDF : CV_ADAMS, ctx);
    if (!y || !ytmp || !mem) throw std::runtime_error("CVODE: out of memory");
    check(CVodeSetErrHandlerFn(mem, &on_error, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem, &rhs, t0, y), "CVodeInit");
    check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    if (m == FlowMethod::bdf) {
      A = SUNDenseMatrix(dim, dim, ctx);
      LS = SUNLinSol_Dense(y, A, ctx);
      check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
    } else {
      // Adams without a linear solver needs a fixed-point nonlinear solver,
      // else the first call fails (docs/numerics.md).
      NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
      check(CVodeSetNonlinearSolver(mem, NLS), "CVodeSetNonlinearSolver");
    }
  }
};

CvodeIntegrator::CvodeIntegrator() : impl_(std::make_unique<Impl>()) {
  if (sundials::create_context(&impl_->ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
}

CvodeIntegrator::~CvodeIntegrator() {
  impl_->release();
  if (impl_->ctx) SUNContext_Free(&impl_->ctx);
}

void CvodeIntegrator::start(const FlowProblem& problem, const SimulationOptions& options, double t0, const double* x0,
                            double t_stop) {
  Impl& s = *impl_;
  s.problem = problem;
  s.last_error.clear();
  const bool rebuild = !s.mem || s.dim != problem.dim || s.method != options.method;
  if (rebuild) s.build(problem, options.method, t0);
  std::copy(x0, x0 + problem.dim, N_VGetArrayPointer(s.y));
  s.check(CVodeReInit(s.mem, t0, s.y), "CVodeReInit");
  s.check(CVodeSStolerances(s.mem, options.rtol, options.atol), "CVodeSStolerances");
  s.check(CVodeSetMaxStep(s.mem, std::isfinite(options.max_step) ? options.max_step : 0.0), "CVodeSetMaxStep");
  // CV_ONE_STEP takes one step per call, so CVODE's own per-call limit (500
  // by default) never binds; the per-segment limit is counted in advance().
  s.check(CVodeSetMaxNumSteps(s.mem, 1000), "CVodeSetMaxNumSteps");
  s.max_steps = options.max_internal_steps;
  s.register_roots(problem);
  s.roots_in_segment = 0;
  s.step_end = std::numeric_limits<double>::quiet_NaN();
  s.nonfinite_rhs = false;
  s.t_stop = t_stop;
  s.t_start = t0;
  if (std::isfinite(t_stop)) s.check(CVodeSetStopTime(s.mem, t_stop), "CVodeSetStopTime");
}

[[gnu::hot]] StepReport CvodeIntegrator::advance() {
  Impl& s = *impl_;
  StepReport r;
  long nst_before = 0;
  CVodeGetNumSteps(s.mem, &nst_before);
  if (nst_before >= s.max_steps) {
    r.kind = StepReport::Kind::failure;
    r.failure = FlowFailure::too_much_work;
    CVodeGetCurrentTime(s.mem, &r.t);
    r.message = "CV_TOO_MUCH_WORK: more than max_internal_steps = " + std::to_string(s.max_steps) +
                " internal steps in one flow segment";
    return r;
  }
  // With CV_ONE_STEP, tout only fixes the direction and bounds CVODE's first
  // step estimate; an unbounded TSPAN gets a far but finite one.
  const double tout = std::isfinite(s.t_stop) ? s.t_stop : s.t_start + 1e6 * (1.0 + std::abs(s.t_start));
  sunrealtype tret = 0.0;
  const int flag = CVode(s.mem, tout, s.y, &tret, CV_ONE_STEP);
  if (s.fault) std::rethrow_exception(std::exchange(s.fault, nullptr));  // the engine ends the solution: model_error
  r.t = tret;
  r.x = N_VGetArrayPointer(s.y);
  sunrealtype hu = 0.0;
  CVodeGetLastStep(s.mem, &hu);
  // A step return of CV_ONE_STEP is at the step's end (tret = t_n); a root
  // or stop-time return may be inside the step.
  sunrealtype tn = tret;
  if (flag != CV_SUCCESS) CVodeGetCurrentTime(s.mem, &tn);
  r.step_begin = tn - hu;
  s.step_end = tn;
  s.step_size = hu;
  if (flag == CV_TSTOP_RETURN) {
    r.kind = StepReport::Kind::stop_reached;
  } else if (flag == CV_ROOT_RETURN) {
    // tret is the after-crossing end of CVODE's final bracket, inside the
    // last step [tn − hu, tn]; y is the dense output there.
    r.kind = StepReport::Kind::root;
    CVodeGetRootInfo(s.mem, s.roots_found.data());
    r.roots = s.roots_found.data();
    ++s.roots_in_segment;
  } else if (flag == CV_SUCCESS) {
    r.kind = StepReport::Kind::step;
  } else {
    r.kind = StepReport::Kind::failure;
    r.failure = s.nonfinite_rhs ? FlowFailure::nonfinite_rhs : failure_of(flag);
    r.message = flag_name(flag);
    if (!s.last_error.empty()) r.message += " (" + s.last_error + ")";
    if (s.nonfinite_rhs) r.message += "; RHSFUNC: the flow map returned a non-finite value during the step";
  }
  return r;
}

// Dense output of order k (0: x, 1: x') at t, valid on the last step only.
void CvodeIntegrator::dky(double t, int k, double* out) {
  Impl& s = *impl_;
  const int flag = CVodeGetDky(s.mem, t, k, s.ytmp);
  if (flag < 0) {
    throw std::runtime_error(std::string("CVodeGetDky (order ") + std::to_string(k) +
                             ") outside the last step: " + flag_name(flag));
  }
  const double* v = N_VGetArrayPointer(s.ytmp);
  std::copy(v, v + s.dim, out);
}

void CvodeIntegrator::interpolate(double t, double* x) { dky(t, 0, x); }

// At the step's end t = t_n, CVodeGetDky(t_n, 1) sums the Nordsieck history
// z_j with coefficients j s^(j−1), s = (t − t_n)/h = 0: every term but z_1's
// is an exact zero, and the sum is z_1 times 1/h (SUNRpowerI(h, −1)), h the
// step just taken (CVODE changes h only when the next step starts). The
// same doubles without the loop over the history: the engine asks for ẋ at
// every step's end (cvode_derivative_test.cpp checks they are equal).
[[gnu::hot]] void CvodeIntegrator::interpolate_derivative(double t, double* dxdt) {
  Impl& s = *impl_;
  if (t == s.step_end && s.step_size != 0.0) {
    if (!s.z1) {
      sunrealtype tcur = 0.0, gamma = 0.0, rl1 = 0.0;
      N_Vector ypred = nullptr, yn = nullptr, fn = nullptr, zn1 = nullptr;
      void* user_data = nullptr;
      if (CVodeGetNonlinearSystemData(s.mem, &tcur, &ypred, &yn, &fn, &gamma, &rl1, &zn1, &user_data) == CV_SUCCESS &&
          zn1) {
        s.z1 = N_VGetArrayPointer(zn1);
      }
    }
    if (s.z1) {
      const double r = 1.0 / s.step_size;
      for (int i = 0; i < s.dim; ++i) dxdt[i] = r * s.z1[i];
      return;
    }
  }
  dky(t, 1, dxdt);
}

bool CvodeIntegrator::locates_events() const { return true; }

SolverStats CvodeIntegrator::segment_stats() const {
  const Impl& s = *impl_;
  if (!s.mem) return {};
  return s.current();
}

std::string CvodeIntegrator::name_for(const SimulationOptions& options) {
  return options.method == FlowMethod::adams ? "cvode-adams" : "cvode-bdf";
}

std::string CvodeIntegrator::name() const { return name_for(SimulationOptions{.method = impl_->method}); }

}  // namespace hybrid
