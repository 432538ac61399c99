#include "hybridsim/config_document.hpp"

#include <cstdio>

namespace hybridsim {

const ConfigNode* ConfigNode::find(std::string_view key) const {
  for (const auto& [k, v] : entries) {
    if (k == key) return &v;
  }
  return nullptr;
}

std::string kind_name(const ConfigNode& node) {
  switch (node.kind) {
    case ConfigNode::Kind::table:
      return "table";
    case ConfigNode::Kind::array:
      return "array";
    case ConfigNode::Kind::string:
      return "string";
    case ConfigNode::Kind::integer:
      return "integer";
    case ConfigNode::Kind::floating:
      return "float";
    case ConfigNode::Kind::boolean:
      return "boolean";
    case ConfigNode::Kind::other:
      return node.other_name.empty() ? "unsupported value" : node.other_name;
  }
  return "unsupported value";
}

std::string one_line(std::string_view text) {
  std::string s;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      s += "\\n";
    } else if (c == '\t') {
      s += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    } else {
      s += ch;
    }
  }
  return s;
}

std::string location_prefix(const std::string& file, SourcePos pos) {
  // (Appended piece by piece: GCC 12 warns, wrongly, -Wrestrict on ":" + std::to_string(...).)
  std::string s = one_line(file);
  if (pos.line > 0) {
    s += ':';
    s += std::to_string(pos.line);
    if (pos.column > 0) {
      s += ':';
      s += std::to_string(pos.column);
    }
  }
  s += ": ";
  return s;
}

}  // namespace hybridsim
