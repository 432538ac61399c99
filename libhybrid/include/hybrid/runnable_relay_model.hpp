#pragma once
// A relay inclusion in the catalogue (the paper's closed loops): parameters
// by name like RunnableModelT, simulated by the Moreau solver through
// relay(); the event-driven simulate() refuses with a message that says so.
#include <functional>

#include "hybrid/runnable_model.hpp"

namespace hybrid {

template <RelayModel M>
class RunnableRelayModelT final : public CatalogueModel<M> {
 public:
  using Distance = std::function<double(const M&, std::span<const double>)>;
  RunnableRelayModelT(std::string name, std::string summary, std::vector<ParamSpec<M>> params,
                      std::vector<double> default_x0, M model = {}, Distance distance = {})
      : CatalogueModel<M>(std::move(name), std::move(summary), std::move(params), std::move(default_x0), model),
        distance_(std::move(distance)) {}

  std::vector<std::string> component_names() const override { return erase_relay(this->model()).component_names; }
  SimulationResult simulate(std::span<const double>, const Horizon&, const SimulationOptions&,
                            FlowIntegrator&) const override {
    throw InvalidArgument("model " + this->name() +
                          " is a differential inclusion with set-valued friction: simulate it with --solver moreau");
  }
  ErasedModel erased() const override {
    throw InvalidArgument("model " + this->name() + " is a relay inclusion; it has no single-valued flow map");
  }
  std::optional<ErasedRelayModel> relay() const override { return erase_relay(this->model()); }
  std::optional<double> distance_to_attractor(std::span<const double> x) const override {
    if (!distance_) return std::nullopt;
    return distance_(this->model(), x);
  }

 private:
  Distance distance_;
};

}  // namespace hybrid
