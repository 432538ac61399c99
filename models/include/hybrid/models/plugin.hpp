#pragma once
// User models as plugins: a shared library compiled against the installed
// package registers its models (and optionally Lyapunov certificates for
// them); `hybridsim --plugin libmine.so list|describe|run|check ...` then
// uses them like the built-in ones.
//
//   struct Thermostat { ... a plain HybridModel struct ... };
//   HYBRID_REGISTER_MODEL(Thermostat, "thermostat", "a heater with hysteresis",
//                         {{"a", &Thermostat::a, "cooling rate"}}, {20.0, 1.0})
//
// or, for several models and certificates in one library:
//
//   HYBRID_PLUGIN(registrar) {
//     registrar.add_model<Thermostat>("thermostat", "...", {...}, {20.0, 1.0});
//     registrar.add_certificate<Thermostat>("Vtherm", {"thermostat"}, {.lo = {...}, .hi = {...}},
//                                           [](const Thermostat& m) { return BandDistance{m.z_min, m.z_max}; });
//   }
//
// The library and hybridsim exchange C++ objects (std::function, RunnableModel),
// so both must be built by the same compiler with the same headers: the
// loader checks `kPluginAbiVersion` and refuses a mismatch by name.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hybrid/runnable_model.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::plugin {

// Bumped whenever RunnableModel, ErasedModel or the types below change layout.
inline constexpr int kPluginAbiVersion = 1;

struct ModelEntry {
  std::string name;
  std::string summary;
  std::function<std::unique_ptr<RunnableModel>()> make;
};

// The box that `hybridsim check` samples C and D in (one interval per state
// component; a discrete component lists its values instead), and the
// decrease asked of V during flow: <∇V(x), f> ≤ −rate(x) (empty: rate 0, V
// non-increasing).
struct DiscreteComponent {
  int component = 0;
  std::vector<double> values{};
};
struct CertificateDomain {
  std::vector<double> lo{}, hi{};
  std::vector<DiscreteComponent> discrete{};
  std::function<double(std::span<const double> x)> rate{};
};

// V and ∇V of a candidate Lyapunov function (the same fields as
// verification::Certificate: models/ does not depend on verification/, so
// the program converts). An empty gradient: central differences.
struct CertificateFunctions {
  std::function<double(std::span<const double> x)> value;
  std::function<void(std::span<const double> x, std::span<double> gradient)> gradient;
};

struct CertificateEntry {
  std::string name;
  std::vector<std::string> models;
  int dim = 0;
  // Built from the model as configured (its parameters may enter V).
  std::function<CertificateFunctions(const RunnableModel& model)> bind;
  CertificateDomain domain;
};

// V from a struct C with `static constexpr int dim`, `double value(const
// Vec<dim>&) const` and optionally `Vec<dim> gradient(const Vec<dim>&) const`.
template <class C>
CertificateFunctions certificate_functions(const C& certificate) {
  using X = Vec<C::dim>;
  CertificateFunctions f;
  f.value = [certificate](std::span<const double> x) {
    return static_cast<double>(certificate.value(X(Eigen::Map<const X>(x.data()))));
  };
  if constexpr (requires(const C& c, const X& x) { { c.gradient(x) } -> std::convertible_to<X>; }) {
    f.gradient = [certificate](std::span<const double> x, std::span<double> g) {
      Eigen::Map<X>(g.data()) = certificate.gradient(X(Eigen::Map<const X>(x.data())));
    };
  }
  return f;
}

class Registrar {
 public:
  // M: a HybridModel struct; params: its parameters as {name, &M::member,
  // meaning}; x0: the default initial state.
  template <HybridModel M>
  void add_model(std::string name, std::string summary, std::vector<ParamSpec<M>> params, std::vector<double> x0,
                 M model = {}) {
    models.push_back({name, summary, [=] { return std::make_unique<RunnableModelT<M>>(name, summary, params, x0, model); }});
  }

  // A certificate that depends on the model's parameters: `of_model(const M&)`
  // returns the certificate struct C for the model as configured.
  template <HybridModel M, class OfModel>
  void add_certificate(std::string name, std::vector<std::string> for_models, CertificateDomain domain, OfModel of_model) {
    using C = decltype(of_model(std::declval<const M&>()));
    static_assert(C::dim == M::dim, "the certificate and the model must have the same state dimension");
    std::string label = name;
    auto bind = [of_model, label](const RunnableModel& m) {
      const auto* typed = dynamic_cast<const RunnableModelT<M>*>(&m);
      if (!typed) throw InvalidArgument("certificate " + label + " is not stated for model " + m.name());
      return certificate_functions(of_model(typed->model()));
    };
    certificates.push_back({std::move(name), std::move(for_models), M::dim, bind, std::move(domain)});
  }
  // A certificate with no parameters of the model in it.
  template <class C>
  void add_certificate(std::string name, std::vector<std::string> for_models, CertificateDomain domain, C certificate = {}) {
    auto bind = [certificate](const RunnableModel&) { return certificate_functions(certificate); };
    certificates.push_back({std::move(name), std::move(for_models), C::dim, bind, std::move(domain)});
  }

  std::vector<ModelEntry> models;
  std::vector<CertificateEntry> certificates;
};

}  // namespace hybrid::plugin

// The two C entry points the loader looks up with dlsym.
#define HYBRID_PLUGIN(registrar)                                                              \
  static void hybrid_plugin_body(::hybrid::plugin::Registrar&);                               \
  extern "C" int hybrid_plugin_abi_version() { return ::hybrid::plugin::kPluginAbiVersion; } \
  extern "C" void hybrid_plugin_register(::hybrid::plugin::Registrar& r) { hybrid_plugin_body(r); } \
  static void hybrid_plugin_body(::hybrid::plugin::Registrar& registrar)

// One model, one line.
#define HYBRID_REGISTER_MODEL(Type, name, summary, ...) \
  HYBRID_PLUGIN(hybrid_registrar) { hybrid_registrar.add_model<Type>(name, summary, __VA_ARGS__); }
