#include "hybridsim/option_field.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

namespace hybridsim {

namespace {

// "1e-08" → "1e-8", "1e+20" → "1e20": the exponent as a reader writes it.
std::string unpadded_exponent(std::string s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);
  std::string sign;
  if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) {
    if (exponent[0] == '-') sign = "-";
    exponent.erase(0, 1);
  }
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return s.substr(0, e + 1) + sign + exponent;
}

}  // namespace

std::string shortest_text(double v) {
  if (std::isinf(v)) return v > 0 ? "∞" : "-∞";
  // to_chars with a format and no precision: the shortest digits that
  // round-trip, in that format.
  char buf[512];  // fixed form of DBL_MAX: 309 digits
  const auto fixed_end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed).ptr;
  const std::string fixed(buf, fixed_end);
  const auto sci_end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific).ptr;
  const std::string scientific = unpadded_exponent(std::string(buf, sci_end));
  return scientific.size() < fixed.size() ? scientific : fixed;
}

}  // namespace hybridsim
