#pragma once
// The vertices of a certificate's (generalized) gradient at a state, for
// the checks of lyapunov_check.cpp and the allowances of arc_allowances.cpp.
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "hybrid/errors.hpp"
#include "hybrid/model_error.hpp"
#include "hybrid/verification/lyapunov_check.hpp"

namespace hybrid::verification::detail {

// User code (the model's maps and sets, V, its gradient, W): whatever it
// throws becomes a ModelError, which the checks tell apart from their own
// InvalidArgument (hybrid/model_error.hpp).
template <class F>
decltype(auto) user_code(F&& f) {
  try {
    return f();
  } catch (...) {
    throw ModelError(current_exception_message());
  }
}

// The vertices of ∂V(x) (one for a smooth V), dim values each.
class GradientSource {
 public:
  GradientSource(const Certificate& c, int dim) : c_(c), dim_(dim), xp_(dim) {
    if (!c.V) throw InvalidArgument("certificate '" + c.name + "' has no V");
  }
  const std::vector<double>& at(std::span<const double> x) {
    v_.clear();
    if (c_.generalized_gradient) {
      user_code([&] { c_.generalized_gradient(x, v_); });
      if (v_.empty() || v_.size() % static_cast<std::size_t>(dim_) != 0) {
        throw InvalidArgument("certificate '" + c_.name + "': generalized_gradient gave " + std::to_string(v_.size()) +
                              " values (need a positive multiple of " + std::to_string(dim_) + ")");
      }
      return v_;
    }
    v_.assign(static_cast<std::size_t>(dim_), 0.0);
    if (c_.gradient) {
      user_code([&] { c_.gradient(x, std::span<double>(v_)); });
      return v_;
    }
    xp_.assign(x.begin(), x.end());
    for (int i = 0; i < dim_; ++i) {
      const double h = 1e-6 * (1.0 + std::abs(x[i]));
      xp_[i] = x[i] + h;
      const double up = user_code([&] { return c_.V(xp_); });
      xp_[i] = x[i] - h;
      const double down = user_code([&] { return c_.V(xp_); });
      xp_[i] = x[i];
      v_[i] = (up - down) / (2.0 * h);
    }
    return v_;
  }
  std::string kind() const {
    if (c_.generalized_gradient) return "Clarke generalized gradient (max over the active pieces' gradients)";
    if (c_.gradient) return "analytic gradient";
    return "gradient by central finite differences, step 1e-6 (1 + |x_i|)";
  }

 private:
  const Certificate& c_;
  int dim_;
  std::vector<double> xp_, v_;
};

}  // namespace hybrid::verification::detail
