#pragma once
// A semidefinite program in the dual form of SDPA (the format CSDP, SDPA
// and DSDP read):
//
//   minimise aᵀy   over free y ∈ ℝᵐ   subject to   Σ_i y_i F_i − F_0 ⪰ 0,
//
// F_i block diagonal: a block of size s > 0 is a symmetric s × s matrix
// (⪰ 0), of size s < 0 a diagonal of |s| entries (each ≥ 0, linear
// constraints). Built by certificate_synthesis.cpp, solved outside
// (hybridsim's csdp_solver.cpp).
#include <ostream>
#include <utility>
#include <vector>

namespace hybrid::verification {

struct SdpProblem {
  int variables = 0;
  std::vector<double> objective{};  // a, one per variable
  std::vector<int> blocks{};
  struct Entry {
    int matrix;    // 0: F_0, i: F_i (1-based, as in SDPA)
    int block;     // 1-based
    int row, col;  // 1-based, row ≤ col
    double value;
  };
  std::vector<Entry> entries{};

  int add_variable(double cost = 0.0) {
    objective.push_back(cost);
    return ++variables;
  }
  int add_block(int size) {
    blocks.push_back(size);
    return static_cast<int>(blocks.size());
  }
  // Adds v to entry (r, c) of F_matrix in `block` (0-based r, c, either order).
  void add(int matrix, int block, int r, int c, double v) {
    if (v == 0.0) return;
    if (r > c) std::swap(r, c);
    entries.push_back({matrix, block, r + 1, c + 1, v});
  }
};

// The problem as an SDPA sparse file (repeated entries summed first: SDPA
// readers differ on whether they add or overwrite them).
void write_sdpa(const SdpProblem& p, std::ostream& out);

}  // namespace hybrid::verification
