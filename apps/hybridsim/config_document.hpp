#pragma once
// The parsed text of a `hybridsim run --config FILE`: one tree for TOML and
// JSON alike, every node with the place in the file it came from, so that
// the schema (run_config.cpp) is written once and every error it reports
// names the file, the line, the column and the key.
//
// The parsers only check syntax; which keys exist and what type they have is
// the schema's business. Both parsers reject duplicate keys (TOML by its
// specification, JSON by us: nlohmann/json would silently keep the last one,
// and a repeated key is as much a typo as a misspelt one).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hybridsim {

// 1-based; 0 when unknown.
struct SourcePos {
  long line = 0;
  long column = 0;
};

struct ConfigEntry;

struct ConfigNode {
  enum class Kind { table, array, string, integer, floating, boolean, other };
  Kind kind = Kind::other;
  SourcePos pos;              // where the value starts (array items) or its key (table entries, see below)
  std::string text;           // string
  std::int64_t integer = 0;   // integer
  bool out_of_range = false;  // an integer beyond int64 (JSON only; `text` holds its digits)
  double number = 0.0;        // floating
  bool boolean = false;
  std::string other_name;  // Kind::other: what it is ("date", "time", "null", ...), for messages
  // Kind::table: entries in file order; an entry's node has `pos` of its key.
  // (A struct, not std::pair: a pair cannot hold the incomplete ConfigNode.)
  std::vector<ConfigEntry> entries;
  std::vector<ConfigNode> items;  // Kind::array

  const ConfigNode* find(std::string_view key) const;
};

struct ConfigEntry {
  std::string key;
  ConfigNode value;
};

// "string", "integer", "array", ... (for "t must be a number, got string").
std::string kind_name(const ConfigNode& node);

// "FILE:LINE:COLUMN: " (or "FILE:LINE: ", "FILE: ") for messages.
std::string location_prefix(const std::string& file, SourcePos pos);

// `text` with control characters written as escapes (\n, \xNN): keys and
// strings of a file go into one-line messages.
std::string one_line(std::string_view text);

// Throw hybrid::InvalidArgument with a one-line message naming the file
// (the path as given) and the line and column of a syntax error.
ConfigNode parse_toml_document(std::string_view text, const std::string& file);
ConfigNode parse_json_document(std::string_view text, const std::string& file);

// Deeper nesting is refused (the tree is walked and destroyed recursively;
// a hostile file must not exhaust the stack). TOML: toml++'s own limit is 256.
inline constexpr int kMaxConfigNesting = 64;

}  // namespace hybridsim
