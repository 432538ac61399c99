#include "hybridsim/paper_arc_measures.hpp"

#include <cmath>

#include "hybrid/arc_operations.hpp"

namespace hybridsim::paper {

double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

double dist_A(std::span<const double> x) { return hybrid::models::distance_to_attractor(x[0], x[1], x[2], 1.0); }

double dist_at(const HybridArc& arc, double t) {
  const Eigen::VectorXd x = arc.at(t, arc.J(t));
  return dist_A(std::span<const double>(x.data(), 3));
}

long resets_before(const HybridArc& arc, double t) {
  long n = 0;
  for (double tj : arc.jump_times()) n += tj <= t ? 1 : 0;
  return n;
}

HybridArc derived(const HybridArc& arc, std::vector<std::string> names,
                  const std::function<void(std::span<const double>, std::span<double>)>& f) {
  const int n = static_cast<int>(names.size());
  return hybrid::transform(arc, n, std::move(names), f);
}

// m = 1, alpha_v = 0: u_PID = −kp(s − r) − ki x_c − kd v = φ − kd v, and
// s − r = −σ/k_i.
HybridArc physical(const HybridArc& arc, const hybrid::models::FrictionPidParameters& p) {
  return derived(arc, {"s_minus_r", "v", "u_pid"}, [&](std::span<const double> x, std::span<double> y) {
    y[0] = -x[0] / p.ki;
    y[1] = x[2];
    y[2] = p.m * (x[1] - p.kd * x[2]);
  });
}

HybridArc inter_reset_arc(const std::vector<double>& times) {
  HybridArc a(1, {"inter_reset_time"});
  for (std::size_t k = 1; k < times.size(); ++k) {
    const double g = times[k] - times[k - 1];
    a.push_back(times[k], 0, &g);
  }
  if (a.empty()) {  // the plot script needs one sample
    const double z = 0.0;
    a.push_back(0.0, 0, &z);
  }
  return a;
}

json inter_reset_json(const std::vector<double>& jt) {
  json gaps = json::array();
  for (std::size_t k = 1; k < jt.size(); ++k) gaps.push_back(jt[k] - jt[k - 1]);
  return gaps;
}

HybridArc tail_from(const HybridArc& arc, std::size_t k0) {
  HybridArc out(arc.dim(), arc.component_names());
  if (k0 >= arc.size()) return out;
  const long j0 = arc.j(k0);
  for (std::size_t k = k0; k < arc.size(); ++k) out.push_back(arc.t(k), arc.j(k) - j0, arc.x(k).data());
  return out;
}

LogFit fit_log_decay(const HybridArc& arc, const std::function<double(std::span<const double>)>& V, double t_from,
                     double floor) {
  double st = 0, sl = 0, stt = 0, stl = 0;
  LogFit fit;
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const double t = arc.t(k);
    if (t < t_from) continue;
    const double v = V(arc.x(k));
    if (!(v > floor)) continue;
    const double l = std::log(v);
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
    if (fit.samples++ == 0) fit.t_from = t;  // samples are in time order
    fit.t_to = t;
  }
  const double n = static_cast<double>(fit.samples);
  if (fit.samples >= 3) fit.slope = (n * stl - st * sl) / (n * stt - st * st);
  return fit;
}

}  // namespace hybridsim::paper
