// The user guide's one-line plugin: a model registered with
// HYBRID_REGISTER_MODEL, built as a module next to hybridsim and run by
// `hybridsim --plugin libexample_counter_plugin.so run counter`.
//
//   x' = rate on C = {x <= 1},  x+ = 0 on D = {x >= 1}
//
// From x0 = 0 the k-th reset is at t = k / rate exactly (CTest checks the
// first three for rate = 4: 0.25, 0.5, 0.75).
#include "hybrid/models/plugin.hpp"

using namespace hybrid;

struct Counter {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double rate = 1.0;

  Vec<1> flow(const Vec<1>&) const { return Vec<1>{rate}; }
  Vec<1> jump(const Vec<1>&) const { return Vec<1>{0.0}; }
  Set<1> flow_set() const { return at_most(0, 1.0); }
  Set<1> jump_set() const { return at_least(0, 1.0); }
};

HYBRID_REGISTER_MODEL(Counter, "counter", "x' = rate, reset at 1", {{"rate", &Counter::rate, "slope"}}, {0.0})
