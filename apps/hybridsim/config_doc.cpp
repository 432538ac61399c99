#include "hybridsim/config_doc.hpp"

#include "hybrid/errors.hpp"
#include "hybridsim/run_option_schema.hpp"

namespace hybridsim {

std::string config_key_table() {
  std::string t = "| key | type | default | command line |\n|---|---|---|---|\n";
  visit_run_options([&t](const OptionInfo& o, const auto& field) {
    if (o.key.empty()) return;
    const std::string key = !o.doc_key.empty() ? o.doc_key : o.table.empty() ? o.key : o.table + "." + o.key;
    std::string type = o.type;
    for (const auto& c : field.choice_texts()) type += (type.empty() ? "`" : ", `") + c + "`";
    const std::string default_text = !o.default_text.empty() ? o.default_text : default_text_of(field);
    const std::string cli = !o.cli_doc.empty() ? o.cli_doc : "`" + o.flag + "`";
    t += "| `" + key + "` | " + type + " | " + default_text + " | " + cli + " |\n";
  });
  return t;
}

std::string with_current_key_table(const std::string& doc) {
  const auto begin = doc.find(kConfigTableBegin);
  const auto end = doc.find(kConfigTableEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) {
    throw hybrid::InvalidArgument("the markers of the generated key table are missing");
  }
  const auto from = begin + kConfigTableBegin.size();
  return doc.substr(0, from) + config_key_table() + doc.substr(end);
}

}  // namespace hybridsim
