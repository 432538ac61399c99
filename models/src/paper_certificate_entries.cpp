// The paper's Lyapunov functions (paper_certificates.hpp) as certificates of
// `hybridsim check`, registered like a plugin's, with the models each is
// stated for (the paper's statements) and their sampling:
//
//   a box of ±3 per component and τ ∈ [0, 2δ]; logic components drawn from
//   their values; the thin sets (v = 0 stick, σ = 0 resets) hit by setting
//   the component to 0 exactly with probability ½, so both the thin parts
//   and the rest are sampled;  decrease ⟨∇V, f⟩ ≤ −c v², c = 2(k_p k_d − k_i)
//   of (26) unless --rate gives c.
//
// V (25) is discontinuous at v = 0 and Proposition 1 is a statement along
// solutions: on v = 0 the inclusion's set of velocities contains directions
// no solution takes (in stick the solution keeps v = 0), so its flow check
// there takes the solution's velocity (stick with v' = 0 while |φ| ≤ F_s
// allows it, else the slip it starts) with the gradient of V's piece on that
// side (along_solutions_on_switching_surface); v = 0 is sampled like the
// automata's thin sets.
#include <cmath>
#include <string>

#include "builtin_models.hpp"
#include "hybrid/models/hdelta_automata.hpp"
#include "hybrid/models/paper_certificates.hpp"
#include "hybrid/models/pid_loops.hpp"

namespace hybrid::models::builtin {

namespace {

template <class M, class... Rest>
const FrictionPidParameters& parameters_of(const RunnableModel& m) {
  if (const M* typed = plugin::typed_model<M>(m)) return typed->p;
  if constexpr (sizeof...(Rest) > 0) {
    return parameters_of<Rest...>(m);
  } else {
    throw InvalidArgument("model " + m.name() + " is not one of the paper's friction loops");
  }
}

void project_paper_components(const std::vector<std::string>& names, bool thin_v, std::span<double> x,
                              const std::function<double()>& uniform) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n == "q") x[i] = std::floor(3.0 * uniform()) - 1.0;
    if (n == "a" || n == "b") x[i] = uniform() < 0.5 ? -1.0 : 1.0;
    if (((n == "v" && thin_v) || n == "sigma") && uniform() < 0.5) x[i] = 0.0;
  }
}

template <class... Ms>
std::function<plugin::ModelSampling(const RunnableModel&, double)> paper_sampling(bool thin_v) {
  return [thin_v](const RunnableModel& model, double requested_rate) {
    const FrictionPidParameters& p = parameters_of<Ms...>(model);
    const std::vector<std::string> names = model.component_names();
    plugin::ModelSampling s;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& n = names[i];
      const double hi = n == "tau" ? 2.0 * p.delta : 3.0;
      s.lo.push_back(n == "tau" ? 0.0 : -hi);
      s.hi.push_back(hi);
      if (n == "q" || n == "a" || n == "b") s.discrete.push_back(static_cast<int>(i));
    }
    s.project = [names, thin_v](std::span<double> x, const std::function<double()>& uniform) {
      project_paper_components(names, thin_v, x, uniform);
    };
    const double c = requested_rate >= 0.0 ? requested_rate : dissipation_rate(p);
    const int v = static_cast<int>(std::find(names.begin(), names.end(), "v") - names.begin());
    s.rate = [c, v](std::span<const double> x) { return c * x[v] * x[v]; };
    s.rate_constant = c;
    s.rate_form = QuadraticForm::zero(static_cast<int>(names.size()));
    s.rate_form->H(v, v) = c;
    return s;
  };
}

}  // namespace

void register_paper_certificates(plugin::Registrar& r) {
  auto& v25 = r.add_certificate_on_leading_components<PidLoop, ResetPidLoop>(
      "V25", {"pid-coulomb", "reset-pid-coulomb", "pid-stribeck", "reset-pid-coulomb-stribeck"}, {},
      [](const auto& m) { return PidLyapunov25{m.p}; });
  v25.label = "V (25)";
  v25.sampling = paper_sampling<PidLoop, ResetPidLoop>(true);
  v25.along_solutions_on_switching_surface = true;

  auto& v27 = r.add_certificate<HdeltaCoulomb>("Vbar27", {"hdelta-coulomb"}, {},
                                               [](const HdeltaCoulomb& m) { return HdeltaLyapunov27{m.p}; });
  v27.label = "Vbar (27)";
  v27.sampling = paper_sampling<HdeltaCoulomb>(true);

  auto& v35 = r.add_certificate<HdeltaResetCoulombShifted>(
      "Vhat35", {"hdelta-reset-coulomb-shifted"}, {},
      [](const HdeltaResetCoulombShifted& m) { return ShiftedLyapunov35{m.p}; });
  v35.label = "Vhat (35)";
  v35.sampling = paper_sampling<HdeltaResetCoulombShifted>(true);

  auto& v37 = r.add_certificate<HdeltaCoulomb>("Vinf37", {"hdelta-stribeck-limit"}, {}, [](const HdeltaCoulomb& m) {
    return HdeltaLyapunov27{m.p, true};
  });
  v37.label = "Vbar_inf (37)";
  v37.sampling = paper_sampling<HdeltaCoulomb>(true);

  auto& v47 = r.add_certificate<HdeltaResetStribeck>(
      "Ve47", {"hdelta-reset-stribeck"}, {}, [](const HdeltaResetStribeck& m) { return ResetStribeckLyapunov47{m.p}; });
  v47.label = "Vbar_e (47)";
  v47.sampling = paper_sampling<HdeltaResetStribeck>(true);
}

}  // namespace hybrid::models::builtin
