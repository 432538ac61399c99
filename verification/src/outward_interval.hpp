#pragma once
// Intervals with outward rounding for the region proofs (region_prover.cpp,
// certificate_proof.cpp), on Boost.Interval with a rounding policy that
// needs no change of the FPU's rounding mode (so no -frounding-math, and
// nothing else in the thread is affected): it assumes the default
// round-to-nearest, under which the exact value of each operation is within
// one ulp of the computed one.
#include <cmath>
#include <limits>

#include <boost/numeric/interval.hpp>

namespace hybrid::verification::detail {

// Each result is the rounded-to-nearest one, kept as a bound where it is
// exact (an error-free transformation says so: TwoSum for sums, FMA for
// products and quotients) and moved one ulp outward on the side the exact
// value lies otherwise. Exact zeros stay exact, so a coefficient that is 0
// in the data stays 0 in the condition (and a constraint on one component
// stays one).
struct NextafterRounding {
  static double down(double v) { return std::nextafter(v, -std::numeric_limits<double>::infinity()); }
  static double up(double v) { return std::nextafter(v, std::numeric_limits<double>::infinity()); }
  // r is the rounded result, err the sign of (exact − r).
  static double lower(double r, double err) {
    return !std::isfinite(r) || !std::isfinite(err) ? down(r) : err < 0 ? down(r) : r;
  }
  static double upper(double r, double err) {
    return !std::isfinite(r) || !std::isfinite(err) ? up(r) : err > 0 ? up(r) : r;
  }
  static double sum_error(double x, double y, double s) {  // TwoSum: exact − s
    const double bb = s - x;
    return (x - (s - bb)) + (y - bb);
  }
  static double product_error(double x, double y, double p) { return std::fma(x, y, -p); }
  // x / y = r + e / y with e = x − r y exactly (FMA): the sign of e / y.
  static double quotient_error(double x, double y, double r) {
    const double e = std::fma(-r, y, x);
    return y > 0 ? e : -e;
  }
  void init() {}
  template <class U>
  double conv_down(const U& v) {
    return static_cast<double>(v);
  }
  template <class U>
  double conv_up(const U& v) {
    return static_cast<double>(v);
  }
  double add_down(double x, double y) {
    const double s = x + y;
    return lower(s, sum_error(x, y, s));
  }
  double add_up(double x, double y) {
    const double s = x + y;
    return upper(s, sum_error(x, y, s));
  }
  double sub_down(double x, double y) { return add_down(x, -y); }
  double sub_up(double x, double y) { return add_up(x, -y); }
  double mul_down(double x, double y) {
    const double p = x * y;
    return lower(p, product_error(x, y, p));
  }
  double mul_up(double x, double y) {
    const double p = x * y;
    return upper(p, product_error(x, y, p));
  }
  double div_down(double x, double y) {
    const double r = x / y;
    return lower(r, quotient_error(x, y, r));
  }
  double div_up(double x, double y) {
    const double r = x / y;
    return upper(r, quotient_error(x, y, r));
  }
  double median(double x, double y) { return (x + y) / 2; }
  double sqrt_down(double x) { return x == 0.0 ? 0.0 : down(std::sqrt(x)); }
  double sqrt_up(double x) { return x == 0.0 ? 0.0 : up(std::sqrt(x)); }
  double int_down(double x) { return std::floor(x); }
  double int_up(double x) { return std::ceil(x); }
};

using Interval = boost::numeric::interval<
    double,
    boost::numeric::interval_lib::policies<NextafterRounding, boost::numeric::interval_lib::checking_base<double>>>;

inline Interval hull(double lo, double hi) { return Interval(lo, hi); }

}  // namespace hybrid::verification::detail
