#pragma once
// Fixed-size state vectors. Hot loops take the dimension as a template
// parameter so that Eigen keeps states on the stack (no allocation per step).
#include <Eigen/Core>

namespace hybrid {

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

}  // namespace hybrid
