#include "hybrid/solvers/solver_registry.hpp"

#include "hybrid/errors.hpp"
#include "hybrid/solvers/cvode_integrator.hpp"
#include "hybrid/solvers/odeint_integrator.hpp"

namespace hybrid {

namespace {

template <class Integrator>
std::unique_ptr<FlowIntegrator> make() {
  return std::make_unique<Integrator>();
}

constexpr SolverBackend kBackends[] = {
    {"cvode", "BDF or Adams; events located by CVODE's rootfinding", "cvode-rootfinding", SolverKind::flow_integrator,
     &make<CvodeIntegrator>, &CvodeIntegrator::name_for},
    {"odeint", "Dormand-Prince; events bracketed by the engine on its dense output", "engine-bracketing",
     SolverKind::flow_integrator, &make<OdeintIntegrator>, &OdeintIntegrator::name_for},
    {"moreau", "relay inclusions; time-stepping, no event location", "time-stepping", SolverKind::time_stepping,
     nullptr, nullptr},
};

}  // namespace

std::span<const SolverBackend> solver_backends() { return kBackends; }

const SolverBackend& solver_backend(std::string_view name) {
  for (const auto& b : kBackends) {
    if (b.name == name) return b;
  }
  std::string known;
  for (const auto& b : kBackends) known += (known.empty() ? "" : ", ") + std::string(b.name);
  throw InvalidArgument("unknown solver '" + std::string(name) + "' (known: " + known + ")");
}

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const auto& b : kBackends) names.emplace_back(b.name);
  return names;
}

std::string solver_choices_text() {
  std::string text;
  const std::size_t n = std::size(kBackends);
  for (std::size_t i = 0; i < n; ++i) {
    text += i == 0 ? "" : i + 1 == n ? ", or " : ", ";
    text += std::string(kBackends[i].name) + " (" + std::string(kBackends[i].description) + ")";
  }
  return text;
}

}  // namespace hybrid
