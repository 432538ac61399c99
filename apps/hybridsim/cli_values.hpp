#pragma once
// Parsing of the command line's values: numbers, NAME=VALUE pairs, spans and
// initial states. Every failure throws hybrid::InvalidArgument with a
// one-line message that names the option and the bad text.
#include <string>
#include <utility>
#include <vector>

namespace hybridsim {

// The one reader of a number's text: every flag of every command, the
// spans, the states and --param go through it, so a text means the same
// everywhere. Surrounding blanks are ignored; "inf" is a number (some
// options take it, their checks decide); NaN, trailing garbage and a
// finite text beyond the largest double (1e400) are not: a run file
// cannot hold them either (TOML and JSON refuse 1e400 as a syntax error).
// A text below the smallest double reads as the nearest double (0 or a
// subnormal), as TOML and JSON read it.
enum class NumberProblem { none, empty, not_a_number, nan, overflow };
struct NumberText {
  double value = 0.0;
  NumberProblem problem = NumberProblem::none;
};
NumberText read_number(const std::string& text);

// "WHAT: 'TEXT' is not a number", "WHAT: NaN is not allowed", "WHAT: 'TEXT'
// is out of range", "WHAT: empty value".
double parse_number(const std::string& text, const std::string& what);
long parse_integer(const std::string& text, const std::string& what);

// An option's value (FLAG is "--rtol"): one-line messages that quote the
// text as "FLAG = TEXT", so CLI11's old "Could not convert: FLAG = TEXT"
// keeps its words.
// NaN is refused unless `nan_to_the_check`: then the option's own check
// (a library struct's validate()) refuses it with its message.
double option_number(const std::string& text, const std::string& flag, bool nan_to_the_check = false);
// An integer within [lo, hi] (the range of the option's type); a negative
// text for lo = 0 says "must be an integer >= 0".
long long option_integer(const std::string& text, const std::string& flag, long long lo, long long hi);
// A path: any text but the empty one (an empty name would be the current
// folder, or nothing at all, depending on who opens it).
std::string option_path(const std::string& text, const std::string& flag);
// "NAME=VALUE"
std::pair<std::string, double> parse_assignment(const std::string& text, const std::string& what);
// NAME=VALUE texts (--param of run, check, compare) as (name, value text)
// pairs, in order. A name given twice is refused: one of the two values
// would be dropped without a word. `what` is the option ("--param").
std::vector<std::pair<std::string, std::string>> parameter_assignments(const std::vector<std::string>& texts,
                                                                       const std::string& what);
// "A,B" → {A, B}
std::pair<double, double> parse_time_span(const std::string& text);
std::pair<long, long> parse_jump_span(const std::string& text);
// "v1,v2,..." (all components, in order) or "name=value,..." (components
// not named keep `defaults`).
std::vector<double> parse_initial_state(const std::string& text, const std::vector<std::string>& names,
                                        const std::vector<double>& defaults);

}  // namespace hybridsim
