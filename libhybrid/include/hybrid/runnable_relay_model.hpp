#pragma once
// A relay inclusion in the catalogue (the paper's closed loops): parameters
// by name like RunnableModelT, simulated by the Moreau solver through
// relay(); the event-driven simulate() refuses with a message that says so.
#include <functional>

#include "hybrid/runnable_model.hpp"

namespace hybrid {

template <RelayModel M>
class RunnableRelayModelT final : public RunnableModel {
 public:
  using Distance = std::function<double(const M&, std::span<const double>)>;
  RunnableRelayModelT(std::string name, std::string summary, std::vector<ParamSpec<M>> params,
                      std::vector<double> default_x0, M model = {}, Distance distance = {})
      : name_(std::move(name)),
        summary_(std::move(summary)),
        params_(std::move(params)),
        x0_(std::move(default_x0)),
        model_(model),
        distance_(std::move(distance)) {
    require_sets_fit(model_, M::dim, name_);
  }

  const std::string& name() const override { return name_; }
  const std::string& summary() const override { return summary_; }
  int dim() const override { return M::dim; }
  std::vector<std::string> component_names() const override { return erase_relay(model_).component_names; }
  std::vector<ParameterInfo> parameters() const override { return parameter_infos(params_, model_); }
  void set_parameter(const std::string& pname, double value) override {
    set_model_parameter(params_, model_, name_, pname, value);
  }
  std::vector<double> default_initial_state() const override { return x0_; }
  SimulationResult simulate(std::span<const double>, const Horizon&, const SimulationOptions&,
                            FlowIntegrator&) const override {
    throw InvalidArgument("model " + name_ +
                          " is a differential inclusion with set-valued friction: simulate it with --solver moreau");
  }
  ErasedModel erased() const override {
    throw InvalidArgument("model " + name_ + " is a relay inclusion; it has no single-valued flow map");
  }
  std::optional<ErasedRelayModel> relay() const override { return erase_relay(model_); }
  std::optional<double> distance_to_attractor(std::span<const double> x) const override {
    if (!distance_) return std::nullopt;
    return distance_(model_, x);
  }
  const M& model() const { return model_; }

 private:
  std::string name_, summary_;
  std::vector<ParamSpec<M>> params_;
  std::vector<double> x0_;
  M model_;
  Distance distance_;
};

}  // namespace hybrid
