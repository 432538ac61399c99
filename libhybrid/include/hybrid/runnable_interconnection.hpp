#pragma once
// An interconnection in the catalogue: parameters by name, rebuilt by a
// builder whenever a parameter changes (interconnections hold closures, so
// "set a data member" does not apply).
#include <algorithm>
#include <functional>
#include <map>

#include "hybrid/interconnection.hpp"
#include "hybrid/runnable_model.hpp"

namespace hybrid {

class RunnableInterconnection final : public RunnableModel {
 public:
  using Builder = std::function<Interconnection(const std::map<std::string, double>&)>;

  // `parameters`: name, default value, description. `builder` throws
  // InvalidArgument for values it rejects. `default_x0` covers the
  // subsystems' states only (the jump counters start at 0).
  RunnableInterconnection(std::string name, std::string summary, std::vector<ParameterInfo> parameters,
                          std::vector<double> default_x0, Builder builder)
      : name_(std::move(name)),
        summary_(std::move(summary)),
        params_(std::move(parameters)),
        x0_(std::move(default_x0)),
        builder_(std::move(builder)) {
    rebuild();
  }
  RunnableInterconnection(const RunnableInterconnection&) = delete;  // erased_ points into net_
  RunnableInterconnection& operator=(const RunnableInterconnection&) = delete;

  const std::string& name() const override { return name_; }
  const std::string& summary() const override { return summary_; }
  int dim() const override { return net_.dim(); }
  std::vector<std::string> component_names() const override { return erased_.component_names; }
  std::vector<ParameterInfo> parameters() const override { return params_; }
  void set_parameter(const std::string& pname, double value) override { set_parameters_to({{pname, value}}); }
  // All values first, then one rebuild (the builder's checks see the whole set).
  void set_parameters(const std::vector<std::pair<std::string, std::string>>& assignments) override {
    std::vector<std::pair<std::string, double>> values;
    for (const auto& [pname, text] : assignments) values.emplace_back(pname, parameter_value(pname, text));
    set_parameters_to(values);
  }
  std::vector<double> default_initial_state() const override {
    std::vector<double> x = x0_;
    x.resize(net_.dim(), 0.0);
    return x;
  }
  SimulationResult simulate(std::span<const double> x0, const Horizon& horizon, const SimulationOptions& options,
                            FlowIntegrator& integrator) const override {
    if (static_cast<int>(x0.size()) != net_.dim()) {
      throw InvalidArgument("model " + name_ + " has " + std::to_string(net_.dim()) + " state components, x0 has " +
                            std::to_string(x0.size()));
    }
    return simulate_erased(erased_, x0, horizon, options, integrator);
  }
  ErasedModel erased() const override { return erased_; }

 private:
  void set_parameters_to(const std::vector<std::pair<std::string, double>>& values) {
    const std::vector<ParameterInfo> old = params_;
    for (const auto& assignment : values) {
      // (Not a structured binding: clang 14, the fuzz build's compiler,
      // cannot capture one in a lambda.)
      const std::string& pname = assignment.first;
      const double value = assignment.second;
      auto p = std::find_if(params_.begin(), params_.end(), [&](const ParameterInfo& q) { return q.name == pname; });
      if (p == params_.end()) {
        params_ = old;
        std::string known;
        for (const auto& q : params_) known += (known.empty() ? "" : ", ") + q.name;
        throw InvalidArgument("model " + name_ + " has no parameter '" + pname + "' (known: " + known + ")");
      }
      if (!std::isfinite(value)) {
        params_ = old;
        throw InvalidArgument("parameter " + pname + " = " + std::to_string(value) + " is not finite");
      }
      p->value = value;
    }
    try {
      rebuild();
    } catch (...) {
      params_ = old;
      rebuild();
      throw;
    }
  }
  void rebuild() {
    std::map<std::string, double> values;
    for (const auto& p : params_) values[p.name] = p.value;
    net_ = builder_(values);
    erased_ = net_.model();
  }

  std::string name_, summary_;
  std::vector<ParameterInfo> params_;
  std::vector<double> x0_;
  Builder builder_;
  Interconnection net_;
  ErasedModel erased_;
};

}  // namespace hybrid
