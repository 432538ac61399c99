#pragma once
// Membership of a StateSet at a fixed tolerance, with the constant sets
// (ℝⁿ: everywhere(), ∅: nowhere()) decided once, when the test is built:
// the time-stepping loop asks "x ∈ D?" and "x ∈ C?" at every step, and for
// most models one of the two is constant (a PID loop has C = ℝ³, D = ∅), so
// the formula walk and its std::function atoms are skipped entirely.
// StateSet folds constants when formulas are combined (state_set.cpp), so a
// set that is constant is exactly one whose root is `all` or `none`.
#include "hybrid/state_set.hpp"

namespace hybrid::detail {

class SetMembership {
 public:
  SetMembership(const StateSet& set, double tol)
      : set_(set),
        tol_(tol),
        kind_(set.is_everything() ? Kind::everywhere
              : set.is_nothing()  ? Kind::nowhere
                                  : Kind::formula) {}

  bool everywhere() const { return kind_ == Kind::everywhere; }
  bool nowhere() const { return kind_ == Kind::nowhere; }
  bool contains(const double* x) const { return kind_ == Kind::formula ? set_.contains(x, tol_) : everywhere(); }

 private:
  enum class Kind { everywhere, nowhere, formula };
  const StateSet& set_;
  double tol_;
  Kind kind_;
};

}  // namespace hybrid::detail
