#pragma once
// A linear continuous subsystem, a typed subsystem for make_subsystem:
//
//   x' = A x + B u   on C = ℝᴺ (everything)
//   x⁺ = x           on D = ∅ (it never jumps)
//   y  = C x         (no D term: an interconnection's outputs may not depend
//                     on its inputs, so there are no algebraic loops)
//
// with N states, M inputs and P outputs. A static gain K in a loop is folded
// into C (y = K C x).
#include <Eigen/Dense>

#include "hybrid/state_set.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::subsystems {

template <int N, int M, int P>
struct LinearSystem {
  static_assert(N > 0 && M >= 0 && P >= 0, "a linear subsystem needs N > 0 states, M, P >= 0");
  static constexpr int dim = N, inputs = M, outputs = P;

  Eigen::Matrix<double, N, N> A = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, M> B = Eigen::Matrix<double, N, M>::Zero();
  Eigen::Matrix<double, P, N> C = Eigen::Matrix<double, P, N>::Zero();

  Vec<N> flow(const Vec<N>& x, const Eigen::Matrix<double, M, 1>& u) const {
    if constexpr (M > 0) {
      return A * x + B * u;
    } else {
      return A * x;
    }
  }
  Vec<N> jump(const Vec<N>& x, const Eigen::Matrix<double, M, 1>&) const { return x; }
  Eigen::Matrix<double, P, 1> output(const Vec<N>& x) const { return C * x; }
  StateSet flow_set() const { return StateSet::everything(); }
  StateSet jump_set() const { return StateSet::nothing(); }
};

}  // namespace hybrid::subsystems
