#include "hybrid/verification/sdp_problem.hpp"

#include <iomanip>
#include <map>
#include <tuple>

namespace hybrid::verification {

void write_sdpa(const SdpProblem& p, std::ostream& out) {
  std::map<std::tuple<int, int, int, int>, double> summed;
  for (const auto& e : p.entries) summed[{e.matrix, e.block, e.row, e.col}] += e.value;
  out << std::setprecision(17);
  out << "\"libhybrid certificate search\n" << p.variables << "\n" << p.blocks.size() << "\n";
  for (std::size_t i = 0; i < p.blocks.size(); ++i) out << (i ? " " : "") << p.blocks[i];
  out << "\n";
  for (std::size_t i = 0; i < p.objective.size(); ++i) out << (i ? " " : "") << p.objective[i];
  out << "\n";
  for (const auto& [k, v] : summed) {
    if (v == 0.0) continue;
    out << std::get<0>(k) << " " << std::get<1>(k) << " " << std::get<2>(k) << " " << std::get<3>(k) << " " << v
        << "\n";
  }
}

}  // namespace hybrid::verification
