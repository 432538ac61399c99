#include "hybridsim/check_refinement.hpp"

#include <algorithm>
#include <limits>

namespace hybridsim {

namespace hv = hybrid::verification;

namespace {

bool in_box(const hv::Box& box, const std::vector<double>& x) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= box.lo[i] && x[i] <= box.hi[i])) return false;
  }
  return true;
}

}  // namespace

nlohmann::json refined_counterexample(const hv::CheckReport& report, const RefinementSetting& s, double& value) {
  value = -std::numeric_limits<double>::infinity();
  if (report.worst_samples.empty() || !report.model_error.empty()) return nullptr;
  hv::RefinedCounterexample best;
  bool first = true;
  for (const auto& x : report.worst_samples) {
    // A sample a plugin's projection put outside the box is no start: the
    // search stays in box ∩ set.
    if (!in_box(s.box, x)) continue;
    std::vector<int> held = hv::held_components(s.set, s.box, x, s.discrete);
    if (s.surface_component >= 0 && x[static_cast<std::size_t>(s.surface_component)] == 0.0) {
      held.push_back(s.surface_component);
    }
    hv::RefinedCounterexample r = hv::refine_counterexample(s.violation, s.set, s.box, x, held);
    if (first || r.value > best.value || !r.model_error.empty()) {
      best = std::move(r);
      first = false;
    }
    if (!best.model_error.empty()) break;
  }
  if (first) return nullptr;  // no start in the box
  value = best.value;
  nlohmann::json mode = nlohmann::json::object();
  for (const int i : best.held) mode[s.names[static_cast<std::size_t>(i)]] = best.x[static_cast<std::size_t>(i)];
  nlohmann::json active = nlohmann::json::array(), holding = nlohmann::json::array();
  // An atom may stand in several places of a formula: each name once.
  const auto add = [](nlohmann::json& list, const std::string& name) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  for (const auto& a : hv::atoms_at(s.set, best.x, s.names)) {
    if (a.active) add(active, a.name);
    if (a.holds) add(holding, a.name);
  }
  nlohmann::json j{{"state", best.x},
                   {"value", best.value},
                   {"sample_value", best.start_value},
                   {"from", best.start},
                   {"evaluations", best.evaluations},
                   {"mode", mode},
                   {"active_atoms", active},
                   {"holding_atoms", holding}};
  if (!best.model_error.empty()) j["model_error"] = best.model_error;
  return j;
}

}  // namespace hybridsim
