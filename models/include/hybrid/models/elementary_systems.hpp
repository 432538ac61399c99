#pragma once
// Scalar hybrid systems whose solutions are known in closed form: the
// semantic corner cases of hybrid inclusions (priority on C ∩ D, no flow
// possible, empty sets, pure jumps, pure flows, finite escape time). Each is
// a test of the simulator's semantics, not of its accuracy.
#include <array>
#include <string_view>

#include "hybrid/state_set.hpp"
#include "hybrid/vec.hpp"

namespace hybrid::models {

// C = D = ℝ, f = 0, g = 0. Jump priority: J jumps at t = t0. Flow priority:
// stays put until T, never jumps.
struct ResetOnEverything {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Zero(); }
  Vec<1> jump(const Vec<1>&) const { return Vec<1>::Zero(); }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return everywhere(); }
};

// C = { x ≤ ceiling }, D = ℝ, f = 1, g = 0. Under flow priority from
// x0 = ceiling no flow is possible (f points out of C): jump to 0, flow for
// `ceiling` time units, jump again, ...
struct RampWithReset {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double ceiling = 1.5;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  Vec<1> jump(const Vec<1>&) const { return Vec<1>::Zero(); }
  StateSet flow_set() const { return at_most<dim>(0, ceiling); }
  StateSet jump_set() const { return everywhere(); }
};

// C = D = ∅: every solution is the single point (t0, j0, x0).
struct EmptySets {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Zero(); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return nowhere(); }
  StateSet jump_set() const { return nowhere(); }
};

// C = ∅, D = ℝ, g(x) = −x: a purely discrete system, x_j = (−1)ʲ x0 at t0.
struct SignFlip {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Zero(); }
  Vec<1> jump(const Vec<1>& x) const { return -x; }
  StateSet flow_set() const { return nowhere(); }
  StateSet jump_set() const { return everywhere(); }
};

// C = ℝ, D = ∅, f = rate: x(t) = x0 + rate·(t − t0).
struct ConstantFlow {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double rate = 2.0;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Constant(rate); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

// C = ℝ, D = ∅, f = x²: x(t) = x0 / (1 − x0 t) escapes at t = 1/x0 (x0 > 0).
struct QuadraticBlowup {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  Vec<1> flow(const Vec<1>& x) const { return Vec<1>::Constant(x[0] * x[0]); }
  Vec<1> jump(const Vec<1>& x) const { return x; }
  StateSet flow_set() const { return everywhere(); }
  StateSet jump_set() const { return nowhere(); }
};

// A set-valued jump map: x' = 1 on C = {x ≤ 1}, D = {x = 1}, G(x) = {0, far}
// with far > 1. Successor 0 flows back to x = 1 after one time unit; the
// successor `far` is in neither C nor D, so that branch ends. With J jumps
// allowed there are J + 1 maximal solutions.
struct BranchingReset {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double far = 2.0;
  Vec<1> flow(const Vec<1>&) const { return Vec<1>::Ones(); }
  std::array<Vec<1>, 2> jump(const Vec<1>&) const { return {Vec<1>::Constant(0.0), Vec<1>::Constant(far)}; }
  StateSet flow_set() const { return at_most<dim>(0, 1.0); }
  StateSet jump_set() const { return equal_to<dim>(0, 1.0); }
};

}  // namespace hybrid::models
