#include "hybridsim/paper_format.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace hybridsim::paper {

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string fmt(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string fmt_vec(std::span<const double> x, int digits) {
  std::string s = "(";
  for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + fmt(x[i], digits);
  return s + ")";
}

std::string fmt_json_vec(const json& x, int digits) {
  if (!x.is_array()) return "—";
  std::vector<double> v;
  for (const auto& e : x) v.push_back(e.is_number() ? e.get<double>() : NAN);
  return fmt_vec(v, digits);
}

std::string json_num(const json& v, int digits) {
  return v.is_number() ? fmt(v.get<double>(), digits) : (v.is_string() ? v.get<std::string>() : v.dump());
}

std::string fmt3_or_dash(const json& v) { return v.is_number() ? fmt(v.get<double>(), 3) : std::string("—"); }

}  // namespace hybridsim::paper
