#include "hybridsim/paper_certificate_values.hpp"

#include "hybrid/models/paper_certificates.hpp"
#include "hybridsim/paper_arc_measures.hpp"

namespace hybridsim::paper {

namespace {

namespace hm = hybrid::models;

const hm::FrictionPidParameters& table1() {
  static const hm::FrictionPidParameters pa;
  return pa;
}
const hm::HdeltaLyapunov27& v27() {
  static const hm::HdeltaLyapunov27 v{table1()};
  return v;
}
const hm::HdeltaLyapunov27& v37() {
  static const hm::HdeltaLyapunov27 v{table1(), true};
  return v;
}

}  // namespace

double V25(std::span<const double> x) {
  static const hm::PidLyapunov25 v{table1()};
  return v.value(hybrid::Vec<3>(x[0], x[1], x[2]));
}

double V27(std::span<const double> x) { return v27().value(Eigen::Map<const hybrid::Vec<5>>(x.data())); }

double V35(std::span<const double> x) {
  static const hm::ShiftedLyapunov35 v{table1()};
  return v.value(Eigen::Map<const hybrid::Vec<6>>(x.data()));
}

double V37(std::span<const double> x) { return v37().value(Eigen::Map<const hybrid::Vec<5>>(x.data())); }

double V47(std::span<const double> x) {
  static const hm::ResetStribeckLyapunov47 v{table1()};
  return v.value(Eigen::Map<const hybrid::Vec<6>>(x.data()));
}

double Vinf_of_loop(std::span<const double> x) { return v37().value(hybrid::Vec<5>(x[0], x[1], x[2], sgn(x[2]), 0.0)); }

double V27_of_44(std::span<const double> x) { return v27().value(hybrid::Vec<5>(x[0], x[1], x[2], x[4], x[5])); }

void V25_gradient(std::span<const double> x, std::span<double> g) {
  static const hm::PidLyapunov25 v{table1()};
  const hybrid::Vec<3> d = v.gradient(hybrid::Vec<3>(x[0], x[1], x[2]));
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = i < 3 ? d[static_cast<int>(i)] : 0.0;
}

// q = sign v is constant on each piece, so only (σ, φ, v) have a gradient.
void Vinf_of_loop_gradient(std::span<const double> x, std::span<double> g) {
  const hybrid::Vec<5> d = v37().gradient(hybrid::Vec<5>(x[0], x[1], x[2], sgn(x[2]), 0.0));
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = i < 3 ? d[static_cast<int>(i)] : 0.0;
}

}  // namespace hybridsim::paper
