#include "hybridsim/paper_moreau_orders.hpp"

#include <algorithm>
#include <cmath>

#include "hybrid/models/pid_loops.hpp"
#include "hybrid/verification/coulomb_reference.hpp"
#include "hybridsim/paper_format.hpp"

namespace hybridsim::paper {

namespace {

// Sup error over the nodes of pid-coulomb from (2, 0, 0) over [0, 20] at step h.
double sup_error(const hybrid::verification::CoulombPidReference& ref, hybrid::MoreauVariant v, double h) {
  const auto r = hybrid::simulate_moreau(hybrid::models::PidLoop{}, hybrid::Vec<3>{2.0, 0.0, 0.0},
                                         hybrid::Horizon{.t = 20.0}, {.h = h, .variant = v});
  double worst = 0.0;
  for (std::size_t q = 0; q < r.simulation.arc.size(); ++q) {
    const Eigen::Vector3d ex = ref.state_at(std::min(r.simulation.arc.t(q), 20.0));
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(r.simulation.arc.x(q)[c] - ex[c]));
  }
  return worst;
}

}  // namespace

void moreau_orders_section(PaperRun& run) {
  run.rep.progress("Moreau orders");
  const hybrid::verification::CoulombPidReference ref({}, Eigen::Vector3d(2.0, 0.0, 0.0), 20.0);
  json orders;
  for (auto v : {hybrid::MoreauVariant::algorithm1, hybrid::MoreauVariant::prox, hybrid::MoreauVariant::theta}) {
    const double e2 = sup_error(ref, v, 1e-2), e3 = sup_error(ref, v, 1e-3);
    orders[std::string(hybrid::to_string(v))] = {{"model", "pid-coulomb"}, {"x0", {2.0, 0.0, 0.0}},
                                                 {"horizon", 20.0},        {"error_h1e-2", e2},
                                                 {"error_h1e-3", e3},      {"order", std::log10(e2 / e3)}};
  }
  run.numbers["moreau_orders_pid_coulomb"] = orders;
  auto& md = run.md();
  md << "## Moreau orders\n\npid-coulomb from (2, 0, 0) over [0, 20], sup error at the nodes against the semi-analytic "
        "solution (verification/coulomb_reference.hpp), observed order log10(e(1e-2)/e(1e-3)):\n\n"
     << "| variant | error h = 1e-2 | error h = 1e-3 | order |\n|---|---|---|---|\n";
  for (const auto& [k, v] : orders.items()) {
    md << "| " << k << " | " << json_num(v["error_h1e-2"]) << " | " << json_num(v["error_h1e-3"]) << " | "
       << json_num(v["order"]) << " |\n";
  }
  md << "\n";
}

}  // namespace hybridsim::paper
