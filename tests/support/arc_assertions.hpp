#pragma once
// Test helper: every arc a test produces is checked against the solution
// invariants of hybrid/verification/arc_invariants.hpp.
#include <gtest/gtest.h>

#include "hybrid/verification/arc_invariants.hpp"

namespace hybrid::test_support {

template <class M>
void expect_arc_invariants(const SimulationResult& r, const M& model, Priority priority = Priority::jump,
                           double set_tolerance = 1e-9) {
  const auto report = verification::check_arc_invariants(
      r.arc, model, {.priority = priority, .set_tolerance = set_tolerance, .jump_tolerance = 0.0});
  EXPECT_TRUE(report.ok()) << report.summary();
}

inline void expect_arc_invariants(const SimulationResult& r, const ErasedModel& model,
                                  Priority priority = Priority::jump, double set_tolerance = 1e-9) {
  const auto report = verification::check_arc_invariants(
      r.arc, model, {.priority = priority, .set_tolerance = set_tolerance, .jump_tolerance = 0.0});
  EXPECT_TRUE(report.ok()) << report.summary();
}

}  // namespace hybrid::test_support
