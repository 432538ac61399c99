#pragma once
// Type erasure at the program boundary: a named model with parameters that a
// command line or a report can configure and run without knowing its type.
// The flow integrator is passed in, so models/ (the catalogue) needs no
// solver and the program chooses the back end.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <functional>
#include <optional>

#include "hybrid/errors.hpp"
#include "hybrid/piecewise_affine.hpp"
#include "hybrid/relay_model.hpp"
#include "hybrid/simulate_with.hpp"

namespace hybrid {

// The shortest text that reads back as the same double (6.4, not
// 6.4000000000000004): exact and readable.
inline std::string number_text(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

struct ParameterInfo {
  std::string name;
  double value = 0.0;
  std::string description;
  std::vector<std::string> choices;  // a named choice (value = index), e.g. reading=literal
  std::string text() const {
    if (!choices.empty()) return choices.at(static_cast<std::size_t>(value));
    return number_text(value);
  }
};

class RunnableModel {
 public:
  virtual ~RunnableModel() = default;
  virtual const std::string& name() const = 0;
  virtual const std::string& summary() const = 0;
  virtual int dim() const = 0;
  virtual std::vector<std::string> component_names() const = 0;
  virtual std::vector<ParameterInfo> parameters() const = 0;
  // Throws InvalidArgument for an unknown name, a non-finite value, or a value
  // the model rejects (its validate()).
  virtual void set_parameter(const std::string& name, double value) = 0;
  // The command-line form NAME=TEXT: a number, or one of a choice
  // parameter's names. Errors name the parameter and the accepted values.
  virtual void set_parameter_text(const std::string& name, const std::string& text) {
    set_parameter(name, parameter_value(name, text));
  }
  // Several NAME=TEXT at once: every value is read and assigned first, then
  // the model's own validation sees the whole set once, so the verdict does
  // not depend on the order (kp = 0.5 with ki = 1 is valid whichever is
  // named first; one at a time, kp = 0.5 meets the default ki). A refused
  // set leaves the model unchanged. The default, for a model without a
  // whole-set check, assigns one at a time, in order.
  virtual void set_parameters(const std::vector<std::pair<std::string, std::string>>& assignments) {
    for (const auto& [name, text] : assignments) set_parameter_text(name, text);
  }
  // TEXT as the value of parameter NAME (a number, or a choice's index);
  // throws InvalidArgument naming the parameter. NAME need not exist (the
  // assignment then says so).
  double parameter_value(const std::string& name, const std::string& text) const {
    for (const auto& p : parameters()) {
      if (p.name != name || p.choices.empty()) continue;
      for (std::size_t i = 0; i < p.choices.size(); ++i) {
        if (p.choices[i] == text) return static_cast<double>(i);
      }
      std::string known;
      for (const auto& c : p.choices) known += (known.empty() ? "" : "|") + c;
      throw InvalidArgument("parameter " + name + " = '" + text + "' is invalid: must be " + known);
    }
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) {
      throw InvalidArgument("parameter " + name + ": '" + text + "' is not a number");
    }
    return v;
  }
  virtual std::vector<double> default_initial_state() const = 0;
  virtual SimulationResult simulate(std::span<const double> x0, const Horizon& horizon,
                                    const SimulationOptions& options, FlowIntegrator& integrator) const = 0;
  // The model as function pointers (for checks on its solutions); valid as
  // long as this object lives and its parameters are unchanged.
  virtual ErasedModel erased() const = 0;
  // Relay inclusions (set-valued flow) are time-stepped, not event-driven:
  // they return their erased relay form here (valid like erased()).
  virtual std::optional<ErasedRelayModel> relay() const { return std::nullopt; }
  // The priority rule the model is meant to be simulated with, if it has one
  // (the paper's automata: Priority::model).
  virtual std::optional<Priority> default_priority() const { return std::nullopt; }
  // |x|_A when the model has a stated attractor (the paper's closed loops).
  virtual std::optional<double> distance_to_attractor(std::span<const double>) const { return std::nullopt; }
  // Its flow and jump maps as affine maps on polyhedra, when the model
  // declares them (`piecewise_affine()` on the struct): what `hybridsim
  // check --prove` proves certificates on (piecewise_affine.hpp).
  virtual std::optional<PiecewiseAffine> piecewise_affine() const { return std::nullopt; }
};

// A parameter of model M: a double data member, or any double reachable
// from the model (a member of a member).
template <class M>
struct ParamSpec {
  ParamSpec(const char* n, double M::*member, const char* d)
      : name(n), ref([member](M& m) -> double& { return m.*member; }), description(d) {}
  ParamSpec(const char* n, std::function<double&(M&)> r, const char* d, std::vector<std::string> c = {})
      : name(n), ref(std::move(r)), description(d), choices(std::move(c)) {}
  const char* name;
  std::function<double&(M&)> ref;
  const char* description;
  std::vector<std::string> choices;  // non-empty: the value is an index into these names
};

template <class M>
concept SelfValidating = requires(const M& m) {
  m.validate();
};

// The parameter table of a model struct: values read through the specs, and
// a validated assignment (the model's validate() sees the candidate; a
// rejected value leaves the model unchanged). Shared by the runnable wrappers.
template <class M>
std::vector<ParameterInfo> parameter_infos(const std::vector<ParamSpec<M>>& params, const M& model) {
  std::vector<ParameterInfo> out;
  M copy = model;
  for (const auto& p : params) out.push_back({p.name, p.ref(copy), p.description, p.choices});
  return out;
}

// Assigns one parameter of `model` without the model's validation (the
// caller validates: one value, or a whole set at once).
template <class M>
void assign_model_parameter(const std::vector<ParamSpec<M>>& params, M& model, const std::string& model_name,
                            const std::string& pname, double value) {
  for (const auto& p : params) {
    if (pname != p.name) continue;
    if (!std::isfinite(value)) {
      throw InvalidArgument("parameter " + pname + " = " + std::to_string(value) + " is not finite");
    }
    if (!p.choices.empty() &&
        (value < 0 || value >= static_cast<double>(p.choices.size()) || value != std::floor(value))) {
      throw InvalidArgument("parameter " + pname + " = " + std::to_string(value) + " is not a valid choice index");
    }
    p.ref(model) = value;
    return;
  }
  std::string known;
  for (const auto& p : params) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw InvalidArgument("model " + model_name + " has no parameter '" + pname + "'" +
                        (known.empty() ? " (it has none)" : " (known: " + known + ")"));
}

template <class M>
void set_model_parameter(const std::vector<ParamSpec<M>>& params, M& model, const std::string& model_name,
                         const std::string& pname, double value) {
  M candidate = model;
  assign_model_parameter(params, candidate, model_name, pname, value);
  if constexpr (SelfValidating<M>) candidate.validate();
  model = candidate;
}

// A model whose C or D reads a component past its state would read out of
// bounds during simulation: refused when the runnable model is built.
template <class M>
void require_sets_fit(const M& model, int dim, const std::string& model_name) {
  model.flow_set().require_components(dim, "model " + model_name + ": flow set C");
  model.jump_set().require_components(dim, "model " + model_name + ": jump set D");
}

// What every catalogue wrapper of a model struct M shares: its name and
// summary, its parameter table over M's members, its default initial state
// and the configured M. The derived wrappers add how M is simulated.
template <class M>
class CatalogueModel : public RunnableModel {
 public:
  CatalogueModel(std::string name, std::string summary, std::vector<ParamSpec<M>> params,
                 std::vector<double> default_x0, M model)
      : name_(std::move(name)),
        summary_(std::move(summary)),
        params_(std::move(params)),
        x0_(std::move(default_x0)),
        model_(model) {
    require_sets_fit(model_, M::dim, name_);
  }

  const std::string& name() const override { return name_; }
  const std::string& summary() const override { return summary_; }
  int dim() const override { return M::dim; }
  std::vector<ParameterInfo> parameters() const override { return parameter_infos(params_, model_); }
  void set_parameter(const std::string& pname, double value) override {
    set_model_parameter(params_, model_, name_, pname, value);
  }
  void set_parameters(const std::vector<std::pair<std::string, std::string>>& assignments) override {
    M candidate = model_;
    for (const auto& [pname, text] : assignments) {
      assign_model_parameter(params_, candidate, name_, pname, this->parameter_value(pname, text));
    }
    if constexpr (SelfValidating<M>) candidate.validate();
    model_ = candidate;
  }
  std::vector<double> default_initial_state() const override { return x0_; }
  std::optional<PiecewiseAffine> piecewise_affine() const override {
    if constexpr (requires(const M& m) {
                    { m.piecewise_affine() } -> std::convertible_to<std::optional<PiecewiseAffine>>;
                  }) {
      return model_.piecewise_affine();
    } else {
      return std::nullopt;
    }
  }
  const M& model() const { return model_; }

 private:
  std::string name_, summary_;
  std::vector<ParamSpec<M>> params_;
  std::vector<double> x0_;
  M model_;
};

template <HybridModel M>
class RunnableModelT final : public CatalogueModel<M> {
 public:
  RunnableModelT(std::string name, std::string summary, std::vector<ParamSpec<M>> params,
                 std::vector<double> default_x0, M model = {})
      : CatalogueModel<M>(std::move(name), std::move(summary), std::move(params), std::move(default_x0), model) {}

  std::vector<std::string> component_names() const override { return hybrid::component_names<M>(); }
  SimulationResult simulate(std::span<const double> x0, const Horizon& horizon, const SimulationOptions& options,
                            FlowIntegrator& integrator) const override {
    if (static_cast<int>(x0.size()) != M::dim) {
      throw InvalidArgument("model " + this->name() + " has " + std::to_string(M::dim) + " state components, x0 has " +
                            std::to_string(x0.size()));
    }
    return simulate_erased(erase(this->model()), x0, horizon, options, integrator);
  }
  ErasedModel erased() const override { return erase(this->model()); }
  std::optional<Priority> default_priority() const override {
    if constexpr (requires { M::default_priority; }) return M::default_priority;
    return std::nullopt;
  }
};

}  // namespace hybrid
