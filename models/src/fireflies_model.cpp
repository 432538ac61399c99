// The two coupled fireflies (fireflies.hpp) in the catalogue: an
// interconnection, rebuilt whenever its coupling changes.
#include <string>

#include "builtin_models.hpp"
#include "hybrid/models/fireflies.hpp"

namespace hybrid::models::builtin {

void register_fireflies(plugin::Registrar& r) {
  const std::string name = "fireflies";
  const std::string summary =
      "two coupled fireflies (interconnection): tau' = 1, flash at 1, push the other by (1+eps)";
  r.add_factory(name, summary,
                [=] {
                  return std::make_unique<RunnableInterconnection>(
                      name, summary,
                      std::vector<ParameterInfo>{
                          {"eps", 0.3, "coupling: a flash pushes the other timer to (1+eps) tau (> 0)", {}}},
                      std::vector<double>{0.5, 0.0}, [](const std::map<std::string, double>& p) {
                        const double eps = p.at("eps");
                        if (!(eps > 0.0))
                          throw InvalidArgument("eps = " + std::to_string(eps) + " is invalid: must be > 0");
                        return make_fireflies(eps);
                      });
                })
      .with_description(
          "interconnection of two identical subsystems: tau_k' = 1 on C = {tau_k <= 1}; at tau_k = 1 firefly k flashes "
          "(tau_k+ = 0)\n"
          "and pushes the other to min((1 + eps) tau, 1) (reset if it reaches 1), both in one composite jump;\n"
          "one jump counter j_<name> per subsystem in the state\n");
}

}  // namespace hybrid::models::builtin
