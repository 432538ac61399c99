#pragma once
// Parsing of the command line's values: numbers, NAME=VALUE pairs, spans and
// initial states. Every failure throws hybrid::InvalidArgument with a
// one-line message that names the option and the bad text.
#include <string>
#include <utility>
#include <vector>

namespace hybridsim {

// A finite or infinite number; "nan" and trailing garbage are errors.
double parse_number(const std::string& text, const std::string& what);
long parse_integer(const std::string& text, const std::string& what);
// "NAME=VALUE"
std::pair<std::string, double> parse_assignment(const std::string& text, const std::string& what);
// "A,B" → {A, B}
std::pair<double, double> parse_time_span(const std::string& text);
std::pair<long, long> parse_jump_span(const std::string& text);
// "v1,v2,..." (all components, in order) or "name=value,..." (components
// not named keep `defaults`).
std::vector<double> parse_initial_state(const std::string& text, const std::vector<std::string>& names,
                                        const std::vector<double>& defaults);

}  // namespace hybridsim
