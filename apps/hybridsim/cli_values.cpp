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
// A component of --x0: a finite number. A text beyond the largest double
// (1e999) says what it would be, inf, and that x0 must be finite.
double state_component(const std::string& text, const std::string& what, const std::string& name) {
  const NumberText n = read_number(text);
  if (n.problem == NumberProblem::overflow) throw InvalidArgument("--" + not_finite(name, n.value));
  const double v = parse_number(text, what + name);
  if (!std::isfinite(v)) throw InvalidArgument("--" + not_finite(name, v));
  return v;
}
}  // namespace

NumberText read_number(const std::string& raw) {
  const std::string text = trim(raw);
  if (text.empty()) return {0.0, NumberProblem::empty};
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return {0.0, NumberProblem::not_a_number};
  if (std::isnan(v)) return {v, NumberProblem::nan};
  // ERANGE with an infinite result: the text was finite ("1e400"); with a
  // finite one it underflowed, and v is the nearest double.
  if (errno == ERANGE && std::isinf(v)) return {v, NumberProblem::overflow};
  return {v, NumberProblem::none};
}

double parse_number(const std::string& raw, const std::string& what) {
  const NumberText n = read_number(raw);
  const std::string text = trim(raw);
  switch (n.problem) {
    case NumberProblem::none:
      return n.value;
    case NumberProblem::empty:
      throw InvalidArgument(what + ": empty value");
    case NumberProblem::not_a_number:
      throw InvalidArgument(what + ": '" + text + "' is not a number");
    case NumberProblem::nan:
      throw InvalidArgument(what + ": NaN is not allowed");
    case NumberProblem::overflow:
      break;
  }
  throw InvalidArgument(what + ": '" + text + "' is out of range (beyond the largest double; inf is written inf)");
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

double option_number(const std::string& raw, const std::string& flag, bool nan_to_the_check) {
  const NumberText n = read_number(raw);
  const std::string text = trim(raw);
  switch (n.problem) {
    case NumberProblem::none:
      return n.value;
    case NumberProblem::empty:
      throw InvalidArgument(flag + ": empty value, expected a number");
    case NumberProblem::not_a_number:
      throw InvalidArgument(flag + " = " + text + " is not a number");
    case NumberProblem::nan:
      // A library field's validate() names the field ("rtol = nan is
      // invalid"), as it does for a NaN from C++.
      if (nan_to_the_check) return n.value;
      throw InvalidArgument(flag + ": NaN is not allowed");
    case NumberProblem::overflow:
      break;
  }
  throw InvalidArgument(flag + " = " + text + " is out of range (beyond the largest double; inf is written inf)");
}

long long option_integer(const std::string& raw, const std::string& flag, long long lo, long long hi) {
  const std::string text = trim(raw);
  if (text.empty()) throw InvalidArgument(flag + ": empty value, expected an integer");
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size()) throw InvalidArgument(flag + " = " + text + " is not an integer");
  if (lo == 0 && text[0] == '-' && (v < 0 || errno == ERANGE)) {
    throw InvalidArgument(flag + ": must be an integer >= 0, got '" + text + "'");
  }
  if (errno == ERANGE || v < lo || v > hi) {
    throw InvalidArgument(flag + " = " + text + " is out of range: must be an integer from " + std::to_string(lo) +
                          " to " + std::to_string(hi));
  }
  return v;
}

std::string option_path(const std::string& text, const std::string& flag) {
  if (text.empty()) throw InvalidArgument(flag + ": an empty file name");
  return text;
}

std::pair<std::string, double> parse_assignment(const std::string& text, const std::string& what) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InvalidArgument(what + ": expected NAME=VALUE, got '" + text + "'");
  const std::string name = trim(text.substr(0, eq));
  return {name, parse_number(text.substr(eq + 1), what + " " + name)};
}

std::vector<std::pair<std::string, std::string>> parameter_assignments(const std::vector<std::string>& texts,
                                                                       const std::string& what) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& p : texts) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw InvalidArgument(what + ": expected NAME=VALUE, got '" + p + "'");
    std::string name = p.substr(0, eq), text = p.substr(eq + 1);
    if (text == "nan" || text == "NaN" || text == "NAN")
      throw InvalidArgument(what + " " + name + ": NaN is not allowed");
    for (const auto& [seen, seen_text] : out) {
      if (seen == name) {
        throw InvalidArgument(what + ": " + name + " is given twice (" + name + "=" + seen_text + ", then " + p +
                              "): give each parameter once");
      }
    }
    out.emplace_back(std::move(name), std::move(text));
  }
  return out;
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
    for (std::size_t i = 0; i < parts.size(); ++i) x.push_back(state_component(parts[i], "--x0 component ", names[i]));
    return x;
  }
  std::vector<double> x = defaults;
  for (const auto& part : parts) {
    const auto eq = part.find('=');
    if (eq == std::string::npos || eq == 0) throw InvalidArgument("--x0: expected NAME=VALUE, got '" + part + "'");
    const std::string name = trim(part.substr(0, eq));
    const double value = state_component(part.substr(eq + 1), "--x0 ", name);
    std::size_t i = 0;
    while (i < names.size() && names[i] != name) ++i;
    if (i == names.size()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw InvalidArgument("--x0: unknown component '" + name + "' (components: " + known + ")");
    }
    x[i] = value;
  }
  return x;
}

}  // namespace hybridsim
