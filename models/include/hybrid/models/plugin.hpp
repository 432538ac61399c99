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
// add_model returns the entry, to add the model's description in words
// (`hybridsim describe`) and older names it also answers to:
//
//     registrar.add_model<Thermostat>(...).with_description("flow: ...\n").with_alias("thermo");
//
// The built-in models register through these same calls
// (models/src/builtin_models.cpp).
//
// The library and hybridsim exchange C++ objects (std::function, RunnableModel),
// so both must be built by the same compiler with the same headers: the
// loader checks `kPluginAbiVersion` and refuses a mismatch by name.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "hybrid/piecewise_affine.hpp"
#include "hybrid/runnable_interconnection.hpp"
#include "hybrid/runnable_model.hpp"
#include "hybrid/runnable_relay_model.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::plugin {

// Bumped whenever RunnableModel, ErasedModel or the types below change layout
// (2: ModelEntry's description and aliases; CertificateEntry's label,
// leading_components and sampling; CertificateFunctions' generalized gradient).
// 3: RunnableModelT and RunnableRelayModelT share the base CatalogueModel.
// 4: ErasedModel's flow and jump (and ErasedRelayModel's jump) take (t, j).
// 5: RunnableModel::set_parameters (a whole set, validated once), and
// TerminationCause::model_error: a plugin's models run in the plugin's own
// copy of the engine, which must contain their faults (model_error.hpp).
// 6: RunnableModel::piecewise_affine, CertificateFunctions::pieces, the
// rate forms of CertificateDomain and ModelSampling (check --prove).
inline constexpr int kPluginAbiVersion = 6;

struct ModelEntry {
  std::string name;
  std::string summary;
  std::function<std::unique_ptr<RunnableModel>()> make;
  // The sets and maps in words, several lines each ending in '\n' (empty:
  // describe prints only the evaluated formulas).
  std::string description{};
  // Other names the model answers to (the snake_case spellings of before the
  // kebab-case names); never listed as models of their own.
  std::vector<std::string> aliases{};

  ModelEntry& with_description(std::string text) {
    description = std::move(text);
    return *this;
  }
  ModelEntry& with_alias(std::string old_name) {
    aliases.push_back(std::move(old_name));
    return *this;
  }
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
  // `rate` as a quadratic form W(x) = xᵀHx + hᵀx + h0, for --prove (which
  // refuses a rate it cannot see as one).
  std::optional<QuadraticForm> rate_form{};
  // Sets components of a candidate drawn in the box before the membership
  // test, drawing from `uniform` (values in [0, 1)), after `discrete`: for
  // thin parts of C or D the formula does not show (an atom written as a
  // general function). Empty: the thin parts are read from the sets'
  // formulas (equalities, and bounds at the box's edge:
  // verification::thin_parts_of).
  std::function<void(std::span<double> x, const std::function<double()>& uniform)> project{};
};

// V and ∇V of a candidate Lyapunov function (the same fields as
// verification::Certificate: models/ does not depend on verification/, so
// the program converts). An empty gradient: central differences.
struct CertificateFunctions {
  std::function<double(std::span<const double> x)> value;
  std::function<void(std::span<const double> x, std::span<double> gradient)> gradient;
  // A Lipschitz V: the gradients of the pieces active at x, appended to `out`
  // one after the other (verification::Certificate::generalized_gradient).
  std::function<void(std::span<const double> x, std::vector<double>& out)> generalized_gradient{};
  // V as quadratic pieces (piecewise_affine.hpp), for --prove: from the
  // struct's `quadratic_pieces()` when it has one.
  std::function<PiecewiseQuadratic()> pieces{};
};

// Sampling that depends on the model as configured (the paper's
// certificates: the timer's box is [0, 2 delta], the decrease is c v^2 with
// c = 2 (kp kd - ki)). `project` sets components of a candidate before the
// membership test, drawing from `uniform` (the sampler's own generator,
// values in [0, 1)); `rate` is W in <grad V, f> <= -W(x); `rate_constant` is
// the c reported by `hybridsim check`.
struct ModelSampling {
  std::vector<double> lo{}, hi{};
  std::function<void(std::span<double> x, const std::function<double()>& uniform)> project{};
  // Components `project` draws from a finite set (modes such as q): held by
  // counterexample refinement.
  std::vector<int> discrete{};
  std::function<double(std::span<const double> x)> rate{};
  double rate_constant = 0.0;
  std::optional<QuadraticForm> rate_form{};  // `rate` as a quadratic form, for --prove
};

struct CertificateEntry {
  std::string name;
  std::vector<std::string> models;
  int dim = 0;
  // Built from the model as configured (its parameters may enter V).
  std::function<CertificateFunctions(const RunnableModel& model)> bind;
  CertificateDomain domain;
  // The name in check reports (e.g. "V (25)"); empty: `name`.
  std::string label{};
  // V reads the first `dim` components of a longer state (V (25) on the
  // loops with a timer); false: the model's dimension must be `dim`.
  bool leading_components = false;
  // For a relay inclusion whose V is discontinuous across the switching
  // surface cᵀx = 0 and whose claim is a decrease along solutions (V (25)
  // at v = 0, Prop. 1): on the surface the flow check takes only the
  // velocity of the solution through x, stick or the side it leaves to
  // (verification SurfaceVelocities::solutions). false: every velocity of
  // f − B F Sign(0), the strong condition.
  bool along_solutions_on_switching_surface = false;
  // When set, replaces `domain`: the box, projection and rate from the model
  // and --rate c (negative: the certificate's own c).
  std::function<ModelSampling(const RunnableModel& model, double requested_rate)> sampling{};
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
  if constexpr (requires(const C& c, const X& x) {
                  { c.gradient(x) } -> std::convertible_to<X>;
                }) {
    f.gradient = [certificate](std::span<const double> x, std::span<double> g) {
      Eigen::Map<X>(g.data()) = certificate.gradient(X(Eigen::Map<const X>(x.data())));
    };
  }
  if constexpr (requires(const C& c) {
                  { c.quadratic_pieces() } -> std::convertible_to<PiecewiseQuadratic>;
                }) {
    f.pieces = [certificate] { return static_cast<PiecewiseQuadratic>(certificate.quadratic_pieces()); };
  }
  if constexpr (requires(const C& c, const X& x) { c.generalized_gradient(x); }) {
    f.generalized_gradient = [certificate](std::span<const double> x, std::vector<double>& out) {
      for (const X& g : certificate.generalized_gradient(X(Eigen::Map<const X>(x.data())))) {
        out.insert(out.end(), g.data(), g.data() + C::dim);
      }
    };
  }
  return f;
}

// The struct behind an erased model, when it is a RunnableModelT<M> or a
// RunnableRelayModelT<M>; nullptr otherwise.
template <class M>
const M* typed_model(const RunnableModel& m) {
  if constexpr (HybridModel<M>) {
    if (const auto* t = dynamic_cast<const RunnableModelT<M>*>(&m)) return &t->model();
  }
  if constexpr (RelayModel<M>) {
    if (const auto* t = dynamic_cast<const RunnableRelayModelT<M>*>(&m)) return &t->model();
  }
  return nullptr;
}

template <class M>
concept RegistrableModel = HybridModel<M> || RelayModel<M>;

// The add_* calls return the entry just added, to chain with_description,
// with_alias or set a certificate's fields; the reference is valid until
// the next add.
class Registrar {
 public:
  // M: a HybridModel struct; params: its parameters as {name, &M::member,
  // meaning}; x0: the default initial state.
  template <HybridModel M>
  ModelEntry& add_model(std::string name, std::string summary, std::vector<ParamSpec<M>> params, std::vector<double> x0,
                        M model = {}) {
    return add_factory(name, summary,
                       [=] { return std::make_unique<RunnableModelT<M>>(name, summary, params, x0, model); });
  }
  // A relay inclusion (time-stepped by Moreau), with |x|_A when it has a
  // stated attractor.
  template <RelayModel M>
  requires(!HybridModel<M>) ModelEntry& add_model(std::string name, std::string summary,
                                                  std::vector<ParamSpec<M>> params, std::vector<double> x0,
                                                  M model = {},
                                                  typename RunnableRelayModelT<M>::Distance distance = {}) {
    return add_factory(name, summary, [=] {
      return std::make_unique<RunnableRelayModelT<M>>(name, summary, params, x0, model, distance);
    });
  }
  // Any RunnableModel (an interconnection); `make` must name it `name` and
  // summarize it as `summary`.
  ModelEntry& add_factory(std::string name, std::string summary, std::function<std::unique_ptr<RunnableModel>()> make) {
    models.push_back({std::move(name), std::move(summary), std::move(make)});
    return models.back();
  }

  // A certificate that depends on the model's parameters: `of_model(const M&)`
  // returns the certificate struct C for the model as configured. Several
  // model types may share it (`of_model` then takes `const auto&`).
  template <RegistrableModel... Ms, class OfModel>
  requires(sizeof...(Ms) > 0) CertificateEntry& add_certificate(std::string name, std::vector<std::string> for_models,
                                                                CertificateDomain domain, OfModel of_model) {
    using C = decltype(of_model(std::declval<const std::tuple_element_t<0, std::tuple<Ms...>>&>()));
    static_assert(((C::dim == Ms::dim) && ...), "the certificate and the model must have the same state dimension");
    return add_bound<C, Ms...>(std::move(name), std::move(for_models), std::move(domain), std::move(of_model));
  }
  // The same for a V of the first C::dim components of longer states (V (25)
  // of (sigma, phi, v) on the loops that add a timer).
  template <RegistrableModel... Ms, class OfModel>
  requires(sizeof...(Ms) > 0) CertificateEntry& add_certificate_on_leading_components(
      std::string name, std::vector<std::string> for_models, CertificateDomain domain, OfModel of_model) {
    using C = decltype(of_model(std::declval<const std::tuple_element_t<0, std::tuple<Ms...>>&>()));
    static_assert(((C::dim <= Ms::dim) && ...), "the certificate reads more components than the model has");
    CertificateEntry& e =
        add_bound<C, Ms...>(std::move(name), std::move(for_models), std::move(domain), std::move(of_model));
    e.leading_components = true;
    return e;
  }
  // A certificate with no parameters of the model in it.
  template <class C>
  requires(!RegistrableModel<C>) CertificateEntry& add_certificate(std::string name,
                                                                   std::vector<std::string> for_models,
                                                                   CertificateDomain domain, C certificate = {}) {
    auto bind = [certificate](const RunnableModel&) { return certificate_functions(certificate); };
    certificates.push_back({std::move(name), std::move(for_models), C::dim, bind, std::move(domain)});
    return certificates.back();
  }

  std::vector<ModelEntry> models;
  std::vector<CertificateEntry> certificates;

 private:
  template <class OfModel, class M, class... Rest>
  static std::optional<CertificateFunctions> bind_typed(const OfModel& of_model, const RunnableModel& m) {
    if (const M* typed = typed_model<M>(m)) return certificate_functions(of_model(*typed));
    if constexpr (sizeof...(Rest) > 0) {
      return bind_typed<OfModel, Rest...>(of_model, m);
    } else {
      return std::nullopt;
    }
  }
  template <class C, class... Ms, class OfModel>
  CertificateEntry& add_bound(std::string name, std::vector<std::string> for_models, CertificateDomain domain,
                              OfModel of_model) {
    std::string label = name;
    auto bind = [of_model, label](const RunnableModel& m) {
      const auto f = bind_typed<OfModel, Ms...>(of_model, m);
      if (!f) throw InvalidArgument("certificate " + label + " is not stated for model " + m.name());
      return *f;
    };
    certificates.push_back({std::move(name), std::move(for_models), C::dim, bind, std::move(domain)});
    return certificates.back();
  }
};

}  // namespace hybrid::plugin

// The two C entry points the loader looks up with dlsym.
#define HYBRID_PLUGIN(registrar)                                                                    \
  static void hybrid_plugin_body(::hybrid::plugin::Registrar&);                                     \
  extern "C" int hybrid_plugin_abi_version() { return ::hybrid::plugin::kPluginAbiVersion; }        \
  extern "C" void hybrid_plugin_register(::hybrid::plugin::Registrar& r) { hybrid_plugin_body(r); } \
  static void hybrid_plugin_body(::hybrid::plugin::Registrar& registrar)

// One model, one line.
#define HYBRID_REGISTER_MODEL(Type, name, summary, ...) \
  HYBRID_PLUGIN(hybrid_registrar) { hybrid_registrar.add_model<Type>(name, summary, __VA_ARGS__); }
