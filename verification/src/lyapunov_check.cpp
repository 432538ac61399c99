#include "hybrid/verification/lyapunov_check.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <type_traits>

#include "gradient_source.hpp"
#include "hybrid/errors.hpp"
#include "hybrid/model_error.hpp"

namespace hybrid::verification {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::GradientSource;
using detail::user_code;

// Running sup / inf of a violation, with NaN counted as +∞ (never passes),
// and the kWorstKept largest violations with their samples.
constexpr std::size_t kWorstKept = 8;
struct Tally {
  CheckReport r;
  std::vector<double> top;  // the violations of r.worst_samples, largest first
  void add(double violation, std::span<const double> x) {
    if (std::isnan(violation)) violation = kInf;
    ++r.samples;
    if (violation > r.worst || r.counterexample.empty()) {
      if (violation > r.worst) r.worst = violation;
      r.counterexample.assign(x.begin(), x.end());
    }
    r.least = std::min(r.least, violation);
    if (top.size() < kWorstKept || violation > top.back()) keep(violation, x);
  }
  void keep(double violation, std::span<const double> x) {
    const auto at =
        static_cast<std::size_t>(std::upper_bound(top.begin(), top.end(), violation, std::greater<>()) - top.begin());
    top.insert(top.begin() + static_cast<std::ptrdiff_t>(at), violation);
    r.worst_samples.insert(r.worst_samples.begin() + static_cast<std::ptrdiff_t>(at),
                           std::vector<double>(x.begin(), x.end()));
    if (top.size() > kWorstKept) {
      top.pop_back();
      r.worst_samples.pop_back();
    }
  }
  // User code threw at sample x: no verdict but a failing one, at x.
  void fault(const ModelError& e, std::span<const double> x) {
    r.model_error = e.what();
    r.worst = kInf;
    r.counterexample.assign(x.begin(), x.end());
  }
  CheckReport finish(double tolerance, const std::string& what) {
    r.tolerance = tolerance;
    r.holds = r.worst <= tolerance && r.model_error.empty();
    r.what = what;
    return std::move(r);
  }
};

std::string number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

void require_samples(const StateSamples& s, int dim, const char* check) {
  if (s.size() == 0) throw InvalidArgument(std::string(check) + ": no samples (a check on nothing is no evidence)");
  if (s.dim != dim) {
    throw InvalidArgument(std::string(check) + ": samples have dimension " + std::to_string(s.dim) + ", the model " +
                          std::to_string(dim));
  }
}

// A check that compared nothing proves nothing: undecided, not "holds"
// (the sup over no sample is −∞, below any tolerance).
CheckReport undecided_if_empty(CheckReport r) {
  if (r.samples == 0 && r.model_error.empty()) {
    r.undecided = true;
    r.holds = false;
  }
  return r;
}

// A verdict's tolerance is finite and ≥ 0: ∞ would pass every violation,
// NaN compare false with all of them (a failing certificate "holds" either
// way), and a negative one fail an exact certificate.
void require_tolerance(double tolerance, const char* check) {
  if (std::isfinite(tolerance) && tolerance >= 0.0) return;
  std::ostringstream os;
  os << check << ": the tolerance must be finite and >= 0 (got " << tolerance << ")";
  throw InvalidArgument(os.str());
}

void require_member(const StateSet& set, std::span<const double> x, double tol, std::size_t k, const char* check,
                    const char* set_name) {
  if (tol < 0.0 || user_code([&] { return set.contains(x.data(), tol); })) return;
  std::ostringstream os;
  os.precision(17);
  os << check << ": sample " << k << " (";
  for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << x[i];
  os << ") is not in " << set_name << " (tolerance " << tol << "): " << set.describe();
  throw InvalidArgument(os.str());
}

struct FlowData {
  int dim;
  const StateSet* C;
  const void* context;
  void (*flow)(const void*, const double*, double*);  // a relay model's smooth f(x)
  // relay part (F = 0: none)
  const double* B = nullptr;
  const double* c = nullptr;
  double F = 0.0;
  // An ErasedModel's f(x, t, j) (flow == nullptr): the samples are states
  // without hybrid time, so a map of (x, t, j) is checked at (t, j) = (0, 0).
  void (*timed_flow)(const void*, double, long, const double*, double*) = nullptr;
};

// On the switching surface, for the velocity of the solution through x
// (SurfaceVelocities::solutions): sup over ζ of ⟨ζ, f − B F s⟩ + W with s
// the stick's s* or the side the solution leaves to, ζ from that piece.
double solution_velocity_violation(const FlowData& m, GradientSource& grad, std::span<const double> x,
                                   std::vector<double>& f, double W, const FlowCheckOptions& o) {
  double cf = 0.0, cB = 0.0, y = 0.0;
  for (int i = 0; i < m.dim; ++i) {
    cf += m.c[i] * f[i];
    cB += m.c[i] * m.B[i];
    y += m.c[i] * x[i];
  }
  const bool stick = std::abs(cf) <= m.F * cB;
  const double s = stick ? cf / (m.F * cB) : (cf > 0.0 ? 1.0 : -1.0);
  // The side's piece: its gradient just past the surface (cᵀx' = σ times
  // more than the surface's tolerance), so close that the gradient is its
  // limit at x to the last bit for any V smooth on that side.
  std::vector<double> side(x.begin(), x.end());
  if (!stick) {
    const double eps = (2.0 * (std::abs(y) + o.relay_zero_tolerance) + 1e-300) / cB;
    for (int i = 0; i < m.dim; ++i) side[i] += s * eps * m.B[i];
  }
  const auto& Z = grad.at(side);
  double best = -kInf;
  for (std::size_t z = 0; z < Z.size(); z += static_cast<std::size_t>(m.dim)) {
    double a = 0.0, mag = 0.0;
    for (int i = 0; i < m.dim; ++i) {
      const double vel = f[i] - m.B[i] * m.F * s;
      a += Z[z + i] * vel;
      mag += std::abs(Z[z + i] * f[i]) + std::abs(Z[z + i] * m.B[i]) * m.F;
    }
    double value = a + W;
    if (o.relative) value /= 1.0 + mag + std::abs(W);
    if (std::isnan(value)) value = kInf;
    best = std::max(best, value);
  }
  return best;
}

// sup over ζ ∈ ∂V(x) and s ∈ Sign(cᵀx) of ⟨ζ, f⟩ − F⟨ζ, B⟩s + W at one
// sample; `on_surface` counts the samples on the switching surface.
double flow_violation(const FlowData& m, GradientSource& grad, std::span<const double> x, std::vector<double>& f,
                      const FlowCheckOptions& o, long& on_surface) {
  user_code([&] {
    if (m.flow) {
      m.flow(m.context, x.data(), f.data());
    } else {
      m.timed_flow(m.context, 0.0, 0, x.data(), f.data());
    }
  });
  double s_fixed = 0.0;
  bool set_valued = false;
  if (m.B) {
    double cx = 0.0;
    for (int i = 0; i < m.dim; ++i) cx += m.c[i] * x[i];
    if (std::abs(cx) <= o.relay_zero_tolerance) {
      set_valued = true;
      ++on_surface;
    } else {
      s_fixed = cx > 0.0 ? 1.0 : -1.0;
    }
  }
  const double W = o.rate ? user_code([&] { return o.rate(x); }) : 0.0;
  if (set_valued && o.on_surface == SurfaceVelocities::solutions)
    return solution_velocity_violation(m, grad, x, f, W, o);
  const auto& Z = grad.at(x);
  double best = -kInf;
  for (std::size_t z = 0; z < Z.size(); z += static_cast<std::size_t>(m.dim)) {
    double a = 0.0, mag = 0.0, zB = 0.0;
    for (int i = 0; i < m.dim; ++i) {
      a += Z[z + i] * f[i];
      mag += std::abs(Z[z + i] * f[i]);
      if (m.B) zB += Z[z + i] * m.B[i];
    }
    // sup over s ∈ Sign(cᵀx) of a − F (ζ·B) s.
    const double relay = m.B ? (set_valued ? m.F * std::abs(zB) : -m.F * zB * s_fixed) : 0.0;
    double value = a + relay + W;
    if (o.relative) value /= 1.0 + mag + m.F * std::abs(zB) + std::abs(W);
    if (std::isnan(value)) value = kInf;
    best = std::max(best, value);
  }
  return best;
}

CheckReport flow_check(const FlowData& m, const Certificate& cert, const StateSamples& samples,
                       const FlowCheckOptions& o, const char* kind) {
  require_samples(samples, m.dim, "check_flow");
  require_tolerance(o.tolerance, "check_flow");
  GradientSource grad(cert, m.dim);
  std::vector<double> f(static_cast<std::size_t>(m.dim));
  Tally tally;
  long on_surface = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto x = samples[k];
    try {
      require_member(*m.C, x, o.membership_tolerance, k, "check_flow", "C");
      tally.add(flow_violation(m, grad, x, f, o, on_surface), x);
    } catch (const ModelError& e) {
      tally.fault(e, x);  // the samples after it are not checked
      break;
    }
  }
  std::ostringstream what;
  what << "flow condition sup <dV, f> + W <= " << number(o.tolerance) << (o.relative ? " (relative)" : "") << " of '"
       << cert.name << "' on " << kind << " samples [" << samples.source << "]; " << grad.kind();
  if (m.B) {
    what << "; " << on_surface << " samples on the switching surface ("
         << (o.on_surface == SurfaceVelocities::all ? "support function over Sign"
                                                    : "the solution's velocity: stick or the side it leaves to")
         << ")";
  }
  return undecided_if_empty(tally.finish(o.tolerance, what.str()));
}

struct JumpData {
  int dim;
  const StateSet* D;
  std::function<void(const double*, std::vector<double>&)> jump;
};

// sup over g ∈ G(x) of V(g) − V(x) (relative: / (1 + |V(x)|)); nullopt
// when x has no successor. `succ` is scratch (the successors on return).
std::optional<double> jump_violation(const JumpData& m, const Certificate& cert, std::span<const double> x,
                                     std::vector<double>& succ, const JumpCheckOptions& o) {
  const auto n = static_cast<std::size_t>(m.dim);
  succ.clear();
  user_code([&] { m.jump(x.data(), succ); });
  if (succ.empty()) return std::nullopt;
  const double Vx = user_code([&] { return cert.V(x); });
  double best = -kInf;
  for (std::size_t s = 0; s + n <= succ.size(); s += n) {
    double value = user_code([&] { return cert.V(std::span<const double>(succ.data() + s, n)); }) - Vx;
    if (o.relative) value /= 1.0 + std::abs(Vx);
    if (std::isnan(value)) value = kInf;
    best = std::max(best, value);
  }
  return best;
}

CheckReport jump_check(const JumpData& m, const Certificate& cert, const StateSamples& samples,
                       const JumpCheckOptions& o) {
  require_samples(samples, m.dim, "check_jump");
  require_tolerance(o.tolerance, "check_jump");
  if (!cert.V) throw InvalidArgument("certificate '" + cert.name + "' has no V");
  Tally tally;
  std::vector<double> succ;
  long successors = 0, without = 0;
  const auto n = static_cast<std::size_t>(m.dim);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto x = samples[k];
    try {
      require_member(*m.D, x, o.membership_tolerance, k, "check_jump", "D");
      const auto value = jump_violation(m, cert, x, succ, o);
      if (!value) {
        ++without;
        continue;
      }
      successors += static_cast<long>(succ.size() / n);
      tally.add(*value, x);
    } catch (const ModelError& e) {
      tally.fault(e, x);  // the samples after it are not checked
      break;
    }
  }
  std::ostringstream what;
  what << "jump condition sup V(g) - V(x) <= " << number(o.tolerance) << (o.relative ? " (relative)" : "") << " of '"
       << cert.name << "' on D samples [" << samples.source << "]; " << successors << " successors";
  if (without > 0) what << "; " << without << " samples without a successor (skipped)";
  return undecided_if_empty(tally.finish(o.tolerance, what.str()));
}

// The model's flow and jump data for a check or a violation function
// (`who` names it in refusals): one place for the refusals both need.
FlowData flow_data(const ErasedModel& model, const std::string& who) {
  if (!model.flow) throw InvalidArgument(who + ": the model has no flow map");
  if (model.sets_read_hybrid_time) throw InvalidArgument(who + ": the model's sets depend on hybrid time (t, j)");
  return {.dim = model.dim, .C = &model.flow_set, .context = model.context, .flow = nullptr, .timed_flow = model.flow};
}

FlowData flow_data(const ErasedRelayModel& model, const std::string& who) {
  if (!model.smooth_flow) throw InvalidArgument(who + ": the relay model has no smooth flow");
  if (model.B.size() != static_cast<std::size_t>(model.dim) || model.c.size() != static_cast<std::size_t>(model.dim)) {
    throw InvalidArgument(who + ": relay model B and c must have dim entries");
  }
  return {model.dim, &model.flow_set, model.context, model.smooth_flow, model.B.data(), model.c.data(), model.F};
}

// G(x) at (t, j) = (0, 0): the samples are states without hybrid time.
template <class Erased>
JumpData jump_data(const Erased& model, const std::string& who) {
  if (!model.jump) {
    throw InvalidArgument(who + (std::is_same_v<Erased, ErasedRelayModel> ? ": the relay model has no jump map"
                                                                          : ": the model has no jump map"));
  }
  if constexpr (std::is_same_v<Erased, ErasedModel>) {
    if (model.sets_read_hybrid_time) throw InvalidArgument(who + ": the model's sets depend on hybrid time (t, j)");
  }
  auto G = [&model](const double* x, std::vector<double>& out) { model.jump(model.context, 0.0, 0, x, out); };
  return {model.dim, &model.jump_set, G};
}

// The data a violation function keeps alive: the model's erasure is the
// caller's (it must outlive the function), the rest is copied.
ViolationFunction flow_function(const FlowData& d, const Certificate& V, const FlowCheckOptions& o) {
  struct State {
    FlowData d;
    Certificate V;
    FlowCheckOptions o;
    std::unique_ptr<GradientSource> grad;
    std::vector<double> f;
    long on_surface = 0;
  };
  auto st = std::make_shared<State>(State{d, V, o, nullptr, std::vector<double>(static_cast<std::size_t>(d.dim)), 0});
  st->grad = std::make_unique<GradientSource>(st->V, d.dim);
  return [st](std::span<const double> x) { return flow_violation(st->d, *st->grad, x, st->f, st->o, st->on_surface); };
}

ViolationFunction jump_function(JumpData d, const Certificate& V, const JumpCheckOptions& o) {
  if (!V.V) throw InvalidArgument("certificate '" + V.name + "' has no V");
  auto succ = std::make_shared<std::vector<double>>();
  return [d = std::move(d), V, o, succ](std::span<const double> x) {
    return jump_violation(d, V, x, *succ, o).value_or(-kInf);
  };
}

}  // namespace

CheckReport check_flow(const ErasedModel& model, const Certificate& V, const StateSamples& samples,
                       const FlowCheckOptions& options) {
  return flow_check(flow_data(model, "check_flow"), V, samples, options, "C");
}

CheckReport check_flow(const ErasedRelayModel& model, const Certificate& V, const StateSamples& samples,
                       const FlowCheckOptions& options) {
  return flow_check(flow_data(model, "check_flow"), V, samples, options, "C (relay inclusion f - B F Sign(c'x))");
}

CheckReport check_jump(const ErasedModel& model, const Certificate& V, const StateSamples& samples,
                       const JumpCheckOptions& options) {
  return jump_check(jump_data(model, "check_jump"), V, samples, options);
}

CheckReport check_jump(const ErasedRelayModel& model, const Certificate& V, const StateSamples& samples,
                       const JumpCheckOptions& options) {
  return jump_check(jump_data(model, "check_jump"), V, samples, options);
}

ViolationFunction flow_violation_function(const ErasedModel& model, const Certificate& V,
                                          const FlowCheckOptions& options) {
  return flow_function(flow_data(model, "flow_violation_function"), V, options);
}

ViolationFunction flow_violation_function(const ErasedRelayModel& model, const Certificate& V,
                                          const FlowCheckOptions& options) {
  return flow_function(flow_data(model, "flow_violation_function"), V, options);
}

ViolationFunction jump_violation_function(const ErasedModel& model, const Certificate& V,
                                          const JumpCheckOptions& options) {
  return jump_function(jump_data(model, "jump_violation_function"), V, options);
}

ViolationFunction jump_violation_function(const ErasedRelayModel& model, const Certificate& V,
                                          const JumpCheckOptions& options) {
  return jump_function(jump_data(model, "jump_violation_function"), V, options);
}

CheckReport check_jump(int dim, const StateSet& D, const JumpFunction& G, const Certificate& V,
                       const StateSamples& samples, const JumpCheckOptions& options) {
  if (!G) throw InvalidArgument("check_jump: no jump map");
  auto g = [&G, dim](const double* x, std::vector<double>& out) {
    G(std::span<const double>(x, static_cast<std::size_t>(dim)), out);
  };
  return jump_check({dim, &D, g}, V, samples, options);
}

GradientFunction gradient_magnitudes(const Certificate& V, int dim, std::string* kind) {
  auto held = std::make_shared<std::pair<Certificate, std::unique_ptr<GradientSource>>>(V, nullptr);
  held->second = std::make_unique<GradientSource>(held->first, dim);
  if (kind) *kind = held->second->kind();
  return [held, dim](std::span<const double> x, std::span<double> g) {
    const std::vector<double>& Z = held->second->at(x);
    std::fill(g.begin(), g.end(), 0.0);
    for (std::size_t z = 0; z < Z.size(); ++z) {
      double& gi = g[z % static_cast<std::size_t>(dim)];
      gi = std::max(gi, std::abs(Z[z]));
    }
  };
}

CheckReport check_gradient(const Certificate& V, const StateSamples& samples, const std::vector<int>& components,
                           double tolerance) {
  if (samples.size() == 0) throw InvalidArgument("check_gradient: no samples");
  require_tolerance(tolerance, "check_gradient");
  if (!V.V || !(V.gradient || V.generalized_gradient)) {
    throw InvalidArgument("check_gradient: certificate '" + V.name + "' has no V or no gradient to check");
  }
  const int n = samples.dim;
  std::vector<int> idx = components;
  if (idx.empty()) {
    for (int i = 0; i < n; ++i) idx.push_back(i);
  }
  for (int i : idx) {
    if (i < 0 || i >= n) throw InvalidArgument("check_gradient: component " + std::to_string(i) + " out of range");
  }
  GradientSource given(V, n);
  Certificate fd_only{V.name, V.V, {}, {}};
  GradientSource fd(fd_only, n);
  Tally tally;
  long skipped = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto x = samples[k];
    const std::vector<double> g = given.at(x);
    if (g.size() != static_cast<std::size_t>(n)) {
      ++skipped;
      continue;
    }
    const auto& d = fd.at(x);
    double worst = 0.0;
    for (int i : idx) {
      double e = std::abs(g[i] - d[i]) / (1.0 + std::abs(g[i]));
      if (std::isnan(e)) e = kInf;
      worst = std::max(worst, e);
    }
    tally.add(worst, x);
  }
  std::ostringstream what;
  what << "gradient of '" << V.name << "' against central differences (relative to 1 + |dV/dx_i|, " << idx.size()
       << " components) on samples [" << samples.source << "]";
  if (skipped > 0) what << "; " << skipped << " samples with several active pieces skipped";
  return undecided_if_empty(tally.finish(tolerance, what.str()));
}

CheckReport check_positivity(const Certificate& V, const StateSamples& samples, const StateFunction& distance,
                             double c1, double tolerance) {
  if (samples.size() == 0) throw InvalidArgument("check_positivity: no samples");
  require_tolerance(tolerance, "check_positivity");
  if (!V.V || !distance) throw InvalidArgument("check_positivity: V and distance are required");
  Tally tally;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto x = samples[k];
    const double d = distance(x);
    tally.add(c1 * d * d - V.V(x), x);
  }
  std::ostringstream what;
  what << "positivity V(x) >= " << number(c1) << " |x|_A^2 of '" << V.name
       << "' (worst = max of c1 |x|_A^2 - V) on samples [" << samples.source << "]";
  return tally.finish(tolerance, what.str());
}

// A step's allowance from the caller's function: finite and >= 0, or the
// check would be about another inequality (NaN or a negative one tightens or
// voids it silently).
double allowance_of(const StepAllowance& f, const HybridArc& arc, std::size_t k) {
  if (!f) return 0.0;
  const double a = f(arc, k);
  if (std::isfinite(a) && a >= 0.0) return a;
  throw InvalidArgument("check_along_arcs: the allowance of step " + std::to_string(k) + " is " + number(a) +
                        " (must be finite and >= 0)");
}

ArcCheckReport check_along_arcs(std::span<const HybridArc> arcs, const StateFunction& V, const ArcCheckOptions& o) {
  if (!V) throw InvalidArgument("check_along_arcs: V is required");
  if (!(o.scale > 0.0) || !std::isfinite(o.scale)) {
    throw InvalidArgument("check_along_arcs: scale = " + number(o.scale) + " must be finite and > 0");
  }
  require_tolerance(o.flow_tolerance, "check_along_arcs (flow)");
  require_tolerance(o.jump_tolerance, "check_along_arcs (jump)");
  Tally flow, jump;
  ArcCheckReport out;
  for (std::size_t a = 0; a < arcs.size(); ++a) {
    const HybridArc& arc = arcs[a];
    if (arc.size() < 2) continue;
    if (arc.size() <= o.first_step + 1) continue;
    double v_prev = V(arc.x(o.first_step));
    for (std::size_t k = o.first_step; k + 1 < arc.size(); ++k) {
      const double v_next = V(arc.x(k + 1));
      const bool is_jump = arc.is_jump(k);
      const double rise = (v_next - v_prev) / o.scale;
      const double allowance = allowance_of(is_jump ? o.jump_allowance : o.flow_allowance, arc, k) / o.scale;
      Tally& t = is_jump ? jump : flow;
      const double before = t.r.worst;
      const bool first = t.r.counterexample.empty();
      t.add(rise - allowance, arc.x(k));
      if (first || t.r.worst > before) {
        (is_jump ? out.jump_at : out.flow_at) = ArcStep{a, k, arc.t(k), arc.j(k), rise, allowance};
      }
      v_prev = v_next;
    }
  }
  auto what = [&](const char* kind, const Tally& t, bool allowed) {
    std::ostringstream os;
    os << "largest increase of V over " << kind << " steps of " << arcs.size() << " arc(s)"
       << (allowed ? ", less the step's error allowance," : "") << " divided by " << number(o.scale);
    if (o.first_step > 0) os << ", steps before sample " << o.first_step << " of each arc skipped";
    if (t.r.samples == 0) os << ": no " << kind << " steps (vacuous)";
    return os.str();
  };
  const std::string wf = what("flow", flow, bool(o.flow_allowance)), wj = what("jump", jump, bool(o.jump_allowance));
  out.flow = flow.finish(o.flow_tolerance, wf);
  out.jump = jump.finish(o.jump_tolerance, wj);
  return out;
}

std::string describe(const CheckReport& r) {
  std::ostringstream os;
  os.precision(6);
  os << r.what << ": worst = " << r.worst << ", least = " << r.least << ", at (";
  os.precision(10);
  for (std::size_t i = 0; i < r.counterexample.size(); ++i) os << (i ? ", " : "") << r.counterexample[i];
  os.precision(6);
  os << "), samples " << r.samples << ", tolerance " << r.tolerance << ", "
     << (r.undecided ? "UNDECIDED (nothing compared)"
         : r.holds   ? "holds"
                     : "FAILS");
  if (!r.model_error.empty()) os << " (model_error at that sample: " << r.model_error << ")";
  return os.str();
}

}  // namespace hybrid::verification
