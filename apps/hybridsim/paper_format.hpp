#pragma once
// How `hybridsim paper` writes numbers into report.md and numbers.json:
// 4 significant digits in the report (the full double stays in
// numbers.json), NaN/inf as JSON null ("not computed"), and "—" where a
// vector is missing.
#include <nlohmann/json.hpp>
#include <span>
#include <string>

namespace hybridsim::paper {

using nlohmann::json;

json finite_or_null(double v);

std::string fmt(double v, int digits = 4);
std::string fmt_vec(std::span<const double> x, int digits = 4);
std::string fmt_json_vec(const json& x, int digits = 4);
// A JSON number as fmt, a string as itself, anything else as its dump.
std::string json_num(const json& v, int digits = 4);
// Three digits, "—" for anything that is not a number (the check tables).
std::string fmt3_or_dash(const json& v);

}  // namespace hybridsim::paper
