#pragma once
// Event location: the time at which a guard's truth changes, bracketed on
// the dense output of the last step.
//
// The truth of an atom is g(t) ≥ 0 (g measured from the atom's threshold, so
// 0 is the boundary). locate_change(g, lo, hi, before) takes a bracket whose
// ends have truth `before` at lo and its negation at hi and shrinks it, with
// that invariant kept, to the root-time resolution. The engine takes hi, the
// after-crossing end, as the event time (docs/numerics.md: a state stored
// before the crossing would re-detect it after the restart).
//
// A template on the guard callable, so the engine's dense-output lambda is
// inlined into the iteration.
#include <algorithm>
#include <cmath>
#include <limits>

namespace hybrid::engine {

// Root-time resolution, as CVODE's (docs/numerics.md): it degrades with |t|.
inline double time_resolution(double t, double width) {
  return 100.0 * std::numeric_limits<double>::epsilon() * (std::abs(t) + std::abs(width));
}

struct Bracket {
  double lo, hi;
  bool lo_moved;  // some point after the initial lo still had the old truth
};

// Anderson–Björck (regula falsi that scales the retained end's value by
// m = 1 − g_new/g_replaced when the same end is retained twice, so both ends
// converge superlinearly). Bisection only when a value is exactly zero or not
// finite, or when two iterations did not halve the bracket (Illinois with a
// forced bisection every fourth step spent about 36 dense-output evaluations
// per event). At most 200 iterations: bisection alone reaches the resolution
// from any double bracket well before that.
template <class Guard>
Bracket locate_change(Guard&& g, double lo, double hi, bool before) {
  const double res = time_resolution(hi, hi - lo);
  double ghi = g(hi);
  double glo = g(lo);
  int side = 0;  // which end the last iteration replaced: −1 lo, +1 hi
  bool lo_moved = false;
  // Bracket widths one and two iterations back.
  double width1 = std::numeric_limits<double>::infinity(), width2 = width1;
  for (int it = 0; it < 200 && hi - lo > res; ++it) {
    const double width = hi - lo;
    double t = 0.5 * (lo + hi);
    const bool stalled = width > 0.5 * width2;
    const bool secant_ok =
        !stalled && std::isfinite(glo) && std::isfinite(ghi) && glo != 0.0 && ghi != 0.0 && (glo < 0.0) != (ghi < 0.0);
    if (secant_ok) {
      t = hi - ghi * (hi - lo) / (ghi - glo);
      const double margin = 0.5 * res;
      t = std::clamp(t, lo + margin, hi - margin);
    }
    const double gt = g(t);
    if ((gt >= 0.0) == before) {
      if (side == -1) {  // lo replaced again: scale the retained g(hi)
        const double m = 1.0 - gt / glo;
        ghi *= m > 0.0 ? m : 0.5;
      }
      lo = t;
      glo = gt;
      lo_moved = true;
      side = -1;
    } else {
      if (side == +1) {
        const double m = 1.0 - gt / ghi;
        glo *= m > 0.0 ? m : 0.5;
      }
      hi = t;
      ghi = gt;
      side = +1;
    }
    width2 = width1;
    width1 = width;
  }
  return {lo, hi, lo_moved};
}

// The cubic Hermite interpolant of u on σ ∈ [0, 1] from u(0) = u0, u(1) = u1
// and the derivatives u'(0) = d0, u'(1) = d1 (rates times the interval's
// width): H(σ) = u0 + c1 σ + c2 σ² + c3 σ³. Returns σ of an interior maximum
// of H with H(σ) ≥ 0 (the first, if two), or NaN. The engine's grazing check
// probes the guard there when its rate has the same sign at both ends (a
// maximum and a minimum inside); H is exact when u is a cubic in time.
inline double hermite_maximum(double u0, double u1, double d0, double d1) {
  const double c1 = d0, c2 = 3.0 * (u1 - u0) - 2.0 * d0 - d1, c3 = 2.0 * (u0 - u1) + d0 + d1;
  // H'(σ) = c1 + 2 c2 σ + 3 c3 σ²: its roots, a maximum where H'' = 2 c2 + 6 c3 σ < 0.
  const double a = 3.0 * c3, b = 2.0 * c2, disc = b * b - 4.0 * a * c1;
  if (a == 0.0 || !(disc > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double root = std::sqrt(disc);
  for (const double sigma : {(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)}) {
    if (!(sigma > 0.0 && sigma < 1.0) || !(2.0 * c2 + 6.0 * c3 * sigma < 0.0)) continue;
    if (u0 + sigma * (c1 + sigma * (c2 + sigma * c3)) >= 0.0) return sigma;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace hybrid::engine
