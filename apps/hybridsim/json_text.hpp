#pragma once
// The JSON text of a result file. Names in a result (a plugin's model,
// state and parameter names) are whatever bytes the plugin returns, and
// nlohmann::json::dump() throws on a string that is not UTF-8, after the
// whole simulation. Such bytes are written as U+FFFD instead: the numbers
// stay exact, a name may read differently from the plugin's bytes.
#include <nlohmann/json.hpp>
#include <string>

namespace hybridsim {

inline std::string json_text(const nlohmann::json& j, int indent = 2) {
  return j.dump(indent, ' ', /*ensure_ascii=*/false, nlohmann::json::error_handler_t::replace);
}

}  // namespace hybridsim
