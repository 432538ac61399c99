#pragma once
// The key table of docs/config.md, written from the option declarations
// (run_option_schema.hpp), so the reference cannot drift from the reader:
// tests/apps/config_doc_tool.cpp rewrites it (--write) and CTest
// docs.config_keys_are_current checks it (--check).
#include <string>
#include <string_view>

namespace hybridsim {

// "| key | type | default | command line |", the separator and one row
// per run-file key, in the schema's order; each line ends in '\n'. The
// default is the declaration's default_text, else the bound field's
// default value (default_text_of in option_field.hpp).
std::string config_key_table();

// The markers around the generated table in docs/config.md.
inline constexpr std::string_view kConfigTableBegin =
    "<!-- generated from apps/hybridsim/run_option_schema.hpp: config_doc_tool --write docs/config.md -->\n";
inline constexpr std::string_view kConfigTableEnd = "<!-- end of the generated table -->\n";

// `doc` with the text between the markers replaced by config_key_table();
// throws hybrid::InvalidArgument when the markers are missing.
std::string with_current_key_table(const std::string& doc);

}  // namespace hybridsim
