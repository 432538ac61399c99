#include "hybridsim/paper_table2.hpp"

#include <Eigen/Eigenvalues>

#include "hybridsim/paper_format.hpp"

namespace hybridsim::paper {

const std::vector<Table2Gains>& table2_gains() {
  static const std::vector<Table2Gains> g{{"a", {3.0, 4.0, 6.4}}, {"b", {5.94, 2.16, 4.5}}, {"c", {11.4, 5.4, 4.6}}};
  return g;
}

void eigenvalue_section(PaperRun& run) {
  run.rep.progress("Table 2 eigenvalues");
  auto& md = run.md();
  md << "## Table 2: eigenvalues of A in (17)\n\n";
  for (const auto& [name, g] : table2_gains()) {
    hybrid::models::FrictionPidParameters p{.kp = g[0], .ki = g[1], .kd = g[2]};
    const Eigen::EigenSolver<Eigen::Matrix3d> es(p.A());
    json ev = json::array();
    md << "- (" << name << ") kp = " << g[0] << ", ki = " << g[1] << ", kd = " << g[2] << ":";
    for (int i = 0; i < 3; ++i) {
      ev.push_back({{"re", es.eigenvalues()[i].real()}, {"im", es.eigenvalues()[i].imag()}});
      md << " " << fmt(es.eigenvalues()[i].real()) << (es.eigenvalues()[i].imag() >= 0 ? "+" : "")
         << fmt(es.eigenvalues()[i].imag()) << "i";
    }
    md << "\n";
    run.numbers["eigenvalues_A"][name] = ev;
  }
  md << "\n(Eigen::EigenSolver on A of (17); paper: (a) -6.01, -0.19 ± 0.79i; (b) -2.4, -1.5, -0.6; (c) -2 ± 2.24i, "
        "-0.6.)\n\n";
}

}  // namespace hybridsim::paper
