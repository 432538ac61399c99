// A plugin in one registration line (HYBRID_REGISTER_MODEL): x' = rate,
// jump x → 0 at x ≥ 1. From x0 = 0 the k-th jump is at t = k / rate exactly.
#include "hybrid/models/plugin.hpp"

struct Counter {
  static constexpr int dim = 1;
  static constexpr std::array<std::string_view, dim> components{"x"};
  double rate = 1.0;
  hybrid::Vec<1> flow(const hybrid::Vec<1>&) const { return hybrid::Vec<1>{rate}; }
  hybrid::Vec<1> jump(const hybrid::Vec<1>&) const { return hybrid::Vec<1>{0.0}; }
  hybrid::Set<1> flow_set() const { return hybrid::at_most(0, 1.0); }
  hybrid::Set<1> jump_set() const { return hybrid::at_least(0, 1.0); }
  void validate() const {
    if (!(rate > 0.0)) throw hybrid::InvalidArgument("rate must be > 0");
  }
};

HYBRID_REGISTER_MODEL(Counter, "test-counter", "x' = rate, x -> 0 at x >= 1", {{"rate", &Counter::rate, "slope"}},
                      {0.0})
