#include "hybridsim/summary_json.hpp"

#include <cmath>

#include "hybrid/model_error.hpp"
#include "hybrid/verification/convergence_metrics.hpp"

namespace hybridsim {

nlohmann::json summary_json(const hybrid::RunnableModel& model, const hybrid::SimulationResult& r,
                            double settle_threshold) {
  nlohmann::json j;
  j["model"] = model.name();
  nlohmann::json params = nlohmann::json::object();
  for (const auto& p : model.parameters()) {
    if (p.choices.empty()) {
      params[p.name] = p.value;
    } else {
      params[p.name] = p.text();
    }
  }
  j["parameters"] = params;
  j["termination"] = std::string(hybrid::to_string(r.cause));
  j["message"] = r.message;
  const auto end = r.arc.end_time();
  j["t_end"] = end.t;
  j["j_end"] = end.j;
  j["jumps"] = r.arc.jump_count();
  j["jump_times"] = r.arc.jump_times();
  // The limit of the jump times of a run that ended zeno_suspected; null
  // for any other run (NaN in the result: JSON has no NaN).
  j["zeno_time_estimate"] =
      std::isnan(r.zeno_time_estimate) ? nlohmann::json(nullptr) : nlohmann::json(r.zeno_time_estimate);
  nlohmann::json x_end = nlohmann::json::object();
  const auto names = r.arc.component_names();
  const auto x = r.arc.x(r.arc.size() - 1);
  for (std::size_t i = 0; i < names.size(); ++i) x_end[names[i]] = x[i];
  j["x_end"] = x_end;
  // |x|_A is the model's code (a plugin's relay distance), run after the
  // solution and outside the engine's containment: a throw here leaves the
  // solution and its termination as they are, and the summary says why it
  // has no |x|_A (null, and the message as "dist_A_error").
  try {
    if (const auto d = model.distance_to_attractor(x)) {
      j["dist_A_end"] = *d;
      // First time after which |x|_A stays at or below the threshold (on the
      // stored samples); null when it has not settled within the horizon.
      const double t_settle = hybrid::verification::settling_time(
          r.arc, [&model](std::span<const double> y) { return *model.distance_to_attractor(y); }, settle_threshold);
      j["settling_threshold"] = settle_threshold;
      j["settling_time"] = std::isfinite(t_settle) ? nlohmann::json(t_settle) : nlohmann::json(nullptr);
    }
  } catch (...) {
    j["dist_A_end"] = nullptr;
    j["settling_time"] = nullptr;
    j["dist_A_error"] = hybrid::current_exception_message();
  }
  j["samples"] = r.arc.recorded_samples();
  j["stats"] = {{"steps", r.stats.steps},
                {"rhs_evaluations", r.stats.rhs_evaluations},
                {"guard_evaluations", r.stats.guard_evaluations},
                {"error_test_failures", r.stats.error_test_failures},
                {"segments", r.stats.segments},
                {"located_events", r.stats.located_events},
                {"integrator_roots", r.stats.integrator_roots}};
  return j;
}

hybrid::ArcWatch settling_watch(const hybrid::RunnableModel& model, double settle_threshold) {
  // Whether the model has an attractor, asked at its default x0. A |x|_A
  // that throws there gets no watch: the summary reports its error.
  try {
    if (!model.distance_to_attractor(model.default_initial_state())) return {};  // no attractor: no settling time
  } catch (...) {
    return {};
  }
  // settling_time's test, negated: NaN counts as not settled.
  return [&model, settle_threshold](std::span<const double> x) {
    return !(*model.distance_to_attractor(x) <= settle_threshold);
  };
}

}  // namespace hybridsim
