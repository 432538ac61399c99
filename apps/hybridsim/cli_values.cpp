#include "hybridsim/cli_values.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybridsim {

using hybrid::InvalidArgument;

namespace {
std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream is(text);
  while (std::getline(is, cur, sep)) parts.push_back(cur);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}
// The library's wording (simulate(): "x0 component NAME = VALUE is not finite").
std::string not_finite(const std::string& name, double value) {
  return "x0 component " + name + " = " + std::to_string(value) + " is not finite";
}
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}
}  // namespace

double parse_number(const std::string& raw, const std::string& what) {
  const std::string text = trim(raw);
  if (text.empty()) throw InvalidArgument(what + ": empty value");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) throw InvalidArgument(what + ": '" + text + "' is not a number");
  if (std::isnan(v)) throw InvalidArgument(what + ": NaN is not allowed");
  if (errno == ERANGE && std::isfinite(v) && v != 0.0) throw InvalidArgument(what + ": '" + text + "' is out of range");
  return v;
}

long parse_integer(const std::string& raw, const std::string& what) {
  const std::string text = trim(raw);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw InvalidArgument(what + ": '" + text + "' is not an integer");
  }
  if (errno == ERANGE) throw InvalidArgument(what + ": '" + text + "' is out of range");
  return v;
}

std::pair<std::string, double> parse_assignment(const std::string& text, const std::string& what) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InvalidArgument(what + ": expected NAME=VALUE, got '" + text + "'");
  const std::string name = trim(text.substr(0, eq));
  return {name, parse_number(text.substr(eq + 1), what + " " + name)};
}

std::pair<double, double> parse_time_span(const std::string& text) {
  const auto parts = split(text, ',');
  if (parts.size() != 2) throw InvalidArgument("--tspan: expected T0,T1, got '" + text + "'");
  return {parse_number(parts[0], "--tspan start"), parse_number(parts[1], "--tspan end")};
}

std::pair<long, long> parse_jump_span(const std::string& text) {
  const auto parts = split(text, ',');
  if (parts.size() != 2) throw InvalidArgument("--jspan: expected J0,J1, got '" + text + "'");
  return {parse_integer(parts[0], "--jspan start"), parse_integer(parts[1], "--jspan end")};
}

std::vector<double> parse_initial_state(const std::string& text, const std::vector<std::string>& names,
                                        const std::vector<double>& defaults) {
  const auto parts = split(text, ',');
  const bool named = text.find('=') != std::string::npos;
  if (!named) {
    if (parts.size() != names.size()) {
      throw InvalidArgument("--x0: the model has " + std::to_string(names.size()) + " components, got " +
                            std::to_string(parts.size()) + " values");
    }
    std::vector<double> x;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      x.push_back(parse_number(parts[i], "--x0 component " + names[i]));
      if (!std::isfinite(x.back())) throw InvalidArgument("--" + not_finite(names[i], x.back()));
    }
    return x;
  }
  std::vector<double> x = defaults;
  for (const auto& part : parts) {
    const auto [name, value] = parse_assignment(part, "--x0");
    std::size_t i = 0;
    while (i < names.size() && names[i] != name) ++i;
    if (i == names.size()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw InvalidArgument("--x0: unknown component '" + name + "' (components: " + known + ")");
    }
    if (!std::isfinite(value)) throw InvalidArgument("--" + not_finite(name, value));
    x[i] = value;
  }
  return x;
}

}  // namespace hybridsim
