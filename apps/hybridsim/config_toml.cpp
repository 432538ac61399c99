// TOML → ConfigNode with toml++ (3.x). toml++ checks the syntax (duplicate
// keys included) and keeps the source position of every key and value.
#include <toml++/toml.h>

#include <string>

#include "hybrid/errors.hpp"
#include "hybridsim/config_document.hpp"

namespace hybridsim {

namespace {

SourcePos position(const toml::source_region& r) {
  return {static_cast<long>(r.begin.line), static_cast<long>(r.begin.column)};
}

[[noreturn]] void too_deep(const std::string& file, SourcePos pos) {
  throw hybrid::InvalidArgument(location_prefix(file, pos) + "nesting deeper than " +
                                std::to_string(kMaxConfigNesting) + " levels");
}

ConfigNode convert(const toml::node& n, SourcePos pos, const std::string& file, int depth) {
  if (depth > kMaxConfigNesting) too_deep(file, pos);
  ConfigNode c;
  c.pos = pos;
  switch (n.type()) {
    case toml::node_type::table:
      c.kind = ConfigNode::Kind::table;
      for (auto&& [key, value] : *n.as_table()) {
        c.entries.push_back(
            ConfigEntry{std::string(key.str()), convert(value, position(key.source()), file, depth + 1)});
      }
      break;
    case toml::node_type::array:
      c.kind = ConfigNode::Kind::array;
      for (const auto& item : *n.as_array()) c.items.push_back(convert(item, position(item.source()), file, depth + 1));
      break;
    case toml::node_type::string:
      c.kind = ConfigNode::Kind::string;
      c.text = n.as_string()->get();
      break;
    case toml::node_type::integer:
      c.kind = ConfigNode::Kind::integer;
      c.integer = n.as_integer()->get();
      break;
    case toml::node_type::floating_point:
      c.kind = ConfigNode::Kind::floating;
      c.number = n.as_floating_point()->get();
      break;
    case toml::node_type::boolean:
      c.kind = ConfigNode::Kind::boolean;
      c.boolean = n.as_boolean()->get();
      break;
    case toml::node_type::date:
      c.other_name = "date";
      break;
    case toml::node_type::time:
      c.other_name = "time";
      break;
    case toml::node_type::date_time:
      c.other_name = "date-time";
      break;
    case toml::node_type::none:
      c.other_name = "nothing";
      break;
  }
  return c;
}

// toml++ builds a dotted key a.b.c… (in a key, a [table] header or an
// inline table) by recursion, one frame per part: 50000 parts overflow the
// stack inside toml::parse (found by the config fuzzer), before the tree
// can be measured. So the parts are counted first, on the text: the dots of
// a line outside quotes, except a dot between two digits (a float, a time's
// fraction). A line with as many as the nesting limit is refused; a false
// refusal needs 64 such dots in one line of a multi-line string.
void refuse_deep_keys(std::string_view text, const std::string& file) {
  long line = 1;
  std::size_t line_start = 0;
  int dots = 0;
  char quote = 0;  // the open quote, or 0
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\n') {
      ++line;
      line_start = k + 1;
      dots = 0;
      quote = 0;
    } else if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '.' && !(k > 0 && digit(text[k - 1]) && k + 1 < text.size() && digit(text[k + 1]))) {
      if (++dots >= kMaxConfigNesting) too_deep(file, SourcePos{line, static_cast<long>(k - line_start + 1)});
    }
  }
}

}  // namespace

ConfigNode parse_toml_document(std::string_view text, const std::string& file) {
  refuse_deep_keys(text, file);
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    // toml++'s descriptions say what went wrong ("Error while parsing
    // key-value pair: cannot redefine existing integer 'a'"), sometimes
    // quoting the text: one_line keeps the message on one line.
    throw hybrid::InvalidArgument(location_prefix(file, position(e.source())) +
                                  "TOML syntax error: " + one_line(e.description()));
  }
  return convert(root, {1, 1}, file, 0);
}

}  // namespace hybridsim
