#include "hybridsim/run_config.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <type_traits>

#include "hybrid/errors.hpp"
#include "hybrid/models/registry.hpp"
#include "hybridsim/config_document.hpp"
#include "hybridsim/input_limits.hpp"
#include "hybridsim/output_paths.hpp"
#include "hybridsim/run_option_schema.hpp"

namespace hybridsim {

namespace {

using Kind = ConfigNode::Kind;

// The keys of each table, in the schema's order (run_option_schema.hpp,
// also the order docs/config.md lists them). A table's name is a key of
// the top level where its first key is declared.
struct TableSpec {
  std::string name;  // "" for the top level
  std::vector<std::string> keys;
};

std::vector<TableSpec> table_specs() {
  std::vector<TableSpec> tables{{"", {}}};
  visit_run_options([&](const OptionInfo& o, auto) {
    if (o.key.empty()) return;
    auto it = std::find_if(tables.begin(), tables.end(), [&](const TableSpec& t) { return t.name == o.table; });
    if (it == tables.end()) {
      tables[0].keys.push_back(o.table);
      tables.push_back({o.table, {}});
      it = tables.end() - 1;
    }
    if (std::find(it->keys.begin(), it->keys.end(), o.key) == it->keys.end()) it->keys.push_back(o.key);
  });
  return tables;
}

const std::vector<TableSpec>& kTables() {
  static const std::vector<TableSpec> tables = table_specs();
  return tables;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string joined(const std::vector<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

// Shortest round-trip text of a double: the command line's parser
// (strtod) reads back the very same value, so a file and its command line
// give the same bits.
std::string exact_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Reads the tree against the schema; every failure names file, place and key.
class Schema {
 public:
  explicit Schema(const std::string& file) : file_(file) {}

  RunArguments read(const ConfigNode& root) {
    if (root.kind != Kind::table) fail(root.pos, "the file must hold a table of keys, got " + kind_name(root));
    check_key_names(root);
    RunArguments a;
    read_model(root, a);
    if (const auto* t = root.find("threads")) {
      const long n = integer(*t, "threads", std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
      if (n < 0) fail(t->pos, "threads = " + std::to_string(n) + " is invalid: must be >= 0 (0: one per core)");
      a.threads = static_cast<int>(n);
    }
    if (const auto* p = root.find("progress")) {
      a.progress = boolean(*p, "progress") ? ProgressMode::always : ProgressMode::never;
    }
    if (const auto* h = root.find("horizon")) read_horizon(table(*h, "horizon"), a);
    if (const auto* s = root.find("solver")) read_declared(table(*s, "solver"), "solver", a);
    if (const auto* e = root.find("explore")) read_declared(table(*e, "explore"), "explore", a);
    if (const auto* o = root.find("output")) read_output(table(*o, "output"), a);
    return a;
  }

 private:
  [[noreturn]] void fail(SourcePos pos, const std::string& message) const {
    // Keys and strings from the file are in the message: keep it one line.
    throw hybrid::InvalidArgument(location_prefix(file_, pos) + one_line(message));
  }
  [[noreturn]] void wrong_type(const ConfigNode& n, const std::string& key, const std::string& expected) const {
    fail(n.pos, key + " must be " + expected + ", got " + kind_name(n));
  }
  // A library check (SimulationOptions::validate(), ...): its message, the
  // command line's, with the key's place in front.
  template <class F>
  void check(const ConfigNode& n, const std::string& key, F&& f) const {
    try {
      f();
    } catch (const hybrid::InvalidArgument& e) {
      fail(n.pos, key + ": " + e.what());
    }
  }

  template <class F>
  void located(const ConfigNode& n, F&& f) const {
    try {
      f();
    } catch (const hybrid::InvalidArgument& e) {
      fail(n.pos, e.what());
    }
  }

  // ----- key names: every table, before any value is read -----

  void check_key_names(const ConfigNode& root) const {
    check_table_keys(root, kTables()[0]);
    for (const auto& spec : kTables()) {
      if (spec.name.empty()) continue;
      if (const auto* t = root.find(spec.name); t && t->kind == Kind::table) check_table_keys(*t, spec);
    }
  }
  void check_table_keys(const ConfigNode& table, const TableSpec& spec) const {
    for (const auto& [key, node] : table.entries) {
      if (std::find(spec.keys.begin(), spec.keys.end(), key) != spec.keys.end()) continue;
      const std::string where = spec.name.empty() ? "" : spec.name + ".";
      std::string hint;
      std::size_t best = 3;  // suggest a key at most 2 edits away
      for (const auto& k : spec.keys) {
        const std::size_t d = edit_distance(key, k);
        if (d < best) {
          best = d;
          hint = "did you mean '" + where + k + "'? ";
        }
      }
      for (const auto& other : kTables()) {
        if (!hint.empty() || other.name == spec.name) continue;
        if (std::find(other.keys.begin(), other.keys.end(), key) != other.keys.end()) {
          hint = !other.name.empty() ? "it belongs in [" + other.name + "]; " : "it belongs at the top level; ";
        }
      }
      fail(node.pos, "unknown key '" + where + key + "' (" + hint + "keys" +
                         (!spec.name.empty() ? " of [" + spec.name + "]" : std::string(" at the top level")) + ": " +
                         joined(spec.keys) + ")");
    }
  }

  // ----- typed values -----

  const ConfigNode& table(const ConfigNode& n, const std::string& key) const {
    if (n.kind != Kind::table) wrong_type(n, key, "a table");
    return n;
  }
  std::string string(const ConfigNode& n, const std::string& key) const {
    if (n.kind != Kind::string) wrong_type(n, key, "a string");
    return n.text;
  }
  // A file or folder name, as the command line's path options: not empty.
  std::string path(const ConfigNode& n, const std::string& key) const {
    const std::string p = string(n, key);
    if (p.empty()) fail(n.pos, key + ": an empty file name");
    return p;
  }
  bool boolean(const ConfigNode& n, const std::string& key) const {
    if (n.kind != Kind::boolean) wrong_type(n, key, "true or false");
    return n.boolean;
  }
  // An integer or a float (TOML and JSON write 10 and 10.0 differently).
  // NaN is refused here, like on the command line; infinities pass to the
  // checks that know whether they make sense (t = inf does).
  double number(const ConfigNode& n, const std::string& key) const {
    if (n.kind == Kind::integer && !n.out_of_range) return static_cast<double>(n.integer);
    if (n.kind == Kind::integer) return std::strtod(n.text.c_str(), nullptr);
    if (n.kind != Kind::floating) wrong_type(n, key, "a number");
    if (std::isnan(n.number)) fail(n.pos, key + ": NaN is not allowed");
    return n.number;
  }
  long integer(const ConfigNode& n, const std::string& key, long lo = std::numeric_limits<long>::min(),
               long hi = std::numeric_limits<long>::max()) const {
    if (n.kind != Kind::integer) wrong_type(n, key, "an integer");
    if (n.out_of_range || n.integer < lo || n.integer > hi) {
      fail(n.pos, key + ": '" + (n.out_of_range ? n.text : std::to_string(n.integer)) + "' is out of range");
    }
    return static_cast<long>(n.integer);
  }
  std::string choice(const ConfigNode& n, const std::string& key, const std::vector<std::string>& choices) const {
    const std::string v = string(n, key);
    if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
      fail(n.pos, key + ": '" + v + "' is not one of " + joined(choices));
    }
    return v;
  }

  // ----- the sections -----

  void read_model(const ConfigNode& root, RunArguments& a) {
    const ConfigNode* m = root.find("model");
    if (!m) fail(root.pos, "missing key 'model' (the model to run; see 'hybridsim list')");
    a.model = string(*m, "model");
    check(*m, "model", [&] { model_ = hybrid::models::make_model(a.model); });
    if (const auto* p = root.find("parameters")) read_parameters(table(*p, "parameters"), a);
    if (const auto* x = root.find("x0")) read_x0(*x, a);
  }

  // Every parameter's text first, then the model's validation of the whole
  // set once (RunnableModel::set_parameters): the verdict does not depend on
  // the keys' order, and it is the command line's for the same values.
  void read_parameters(const ConfigNode& table, RunArguments& a) {
    std::vector<std::pair<std::string, std::string>> assignments;
    for (const auto& [name, value] : table.entries) {
      const std::string key = "parameters." + name;
      std::string text;
      if (value.kind == Kind::string) {
        text = value.text;
        if (text == "nan" || text == "NaN" || text == "NAN") fail(value.pos, key + ": NaN is not allowed");
      } else if (value.kind == Kind::integer || value.kind == Kind::floating) {
        text = exact_text(number(value, key));
      } else {
        wrong_type(value, key, "a number or a string");
      }
      assignments.emplace_back(name, text);
      a.params.push_back(name + "=" + text);
    }
    try {
      model_->set_parameters(assignments);
    } catch (const hybrid::InvalidArgument& e) {
      // At the first key the message names (a bad value, an unknown name, a
      // condition on several); at the table when it names none.
      const std::string m = e.what();
      for (const auto& [name, value] : table.entries) {
        if (names_word(m, name)) fail(value.pos, "parameters." + name + ": " + m);
      }
      fail(table.pos, "parameters: " + m);
    }
  }
  static bool names_word(const std::string& message, const std::string& word) {
    if (word.empty()) return false;
    auto is_name_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (auto at = message.find(word); at != std::string::npos; at = message.find(word, at + 1)) {
      const std::size_t after = at + word.size();
      if ((at == 0 || !is_name_char(message[at - 1])) && (after == message.size() || !is_name_char(message[after])))
        return true;
    }
    return false;
  }

  // x0 = [v1, v2, ...] or {name = v, ...}: one state; a list of those:
  // several solutions.
  void read_x0(const ConfigNode& x, RunArguments& a) {
    const bool one = x.kind == Kind::table || (x.kind == Kind::array && !x.items.empty() &&
                                               x.items[0].kind != Kind::array && x.items[0].kind != Kind::table);
    if (x.kind != Kind::array && x.kind != Kind::table) {
      wrong_type(x, "x0", "an array of numbers, a table {component = number}, or a list of those");
    }
    if (x.kind == Kind::array && x.items.empty())
      fail(x.pos, "x0 is empty: give a state, or leave x0 out for the model's");
    if (one) {
      a.x0.push_back(state_text(x, "x0"));
      return;
    }
    for (std::size_t k = 0; k < x.items.size(); ++k) {
      const ConfigNode& s = x.items[k];
      const std::string key = "x0[" + std::to_string(k) + "]";
      if (s.kind != Kind::array && s.kind != Kind::table) {
        wrong_type(s, key, "an array of numbers or a table {component = number} (x0 is a list of states)");
      }
      a.x0.push_back(state_text(s, key));
    }
  }
  // One state, checked against the model, as the text --x0 takes.
  std::string state_text(const ConfigNode& s, const std::string& key) const {
    const auto names = model_->component_names();
    auto component = [&](const ConfigNode& v, const std::string& vkey, const std::string& name) {
      if (v.kind == Kind::floating && std::isnan(v.number))
        fail(v.pos, vkey + ": component " + name + ": NaN is not allowed");
      const double x = number(v, vkey);
      if (!std::isfinite(x)) fail(v.pos, vkey + ": x0 component " + name + " = " + exact_text(x) + " is not finite");
      return x;
    };
    std::vector<double> x = model_->default_initial_state();
    std::string text;
    if (s.kind == Kind::array) {
      if (s.items.size() != names.size()) {
        fail(s.pos, key + ": the model has " + std::to_string(names.size()) + " components, got " +
                        std::to_string(s.items.size()) + " values");
      }
      for (std::size_t i = 0; i < s.items.size(); ++i) {
        x[i] = component(s.items[i], key + "[" + std::to_string(i) + "]", names[i]);
        text += (i ? "," : "") + exact_text(x[i]);
      }
    } else {
      if (s.entries.empty()) fail(s.pos, key + " is empty: name at least one component");
      for (const auto& [name, v] : s.entries) {
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end())
          fail(v.pos, key + ": unknown component '" + name + "' (components: " + joined(names) + ")");
        const auto i = static_cast<std::size_t>(it - names.begin());
        x[i] = component(v, key + "." + name, name);
        text += (text.empty() ? "" : ",") + name + "=" + exact_text(x[i]);
      }
    }
    // The model's own refusal (an automaton's Ξ̄), as `run` checks it.
    if (!model_->relay()) {
      const auto erased = model_->erased();
      if (erased.check_initial) check(s, key, [&] { erased.check_initial(erased.context, x.data()); });
    }
    return text;
  }

  void read_horizon(const ConfigNode& h, RunArguments& a) const {
    hybrid::Horizon hz{.t0 = 0, .t = 10, .j0 = 0, .j = 1000};
    const ConfigNode* t0 = h.find("t0");
    const ConfigNode* t = h.find("t");
    const ConfigNode* j0 = h.find("j0");
    const ConfigNode* j = h.find("j");
    if (t0) hz.t0 = number(*t0, "horizon.t0");
    if (t) hz.t = number(*t, "horizon.t");
    if (j0) hz.j0 = integer(*j0, "horizon.j0");
    if (j) hz.j = integer(*j, "horizon.j");
    try {
      hz.validate();
    } catch (const hybrid::InvalidArgument& e) {
      // Which key to point at: the one the message is about.
      const std::string m = e.what();
      const ConfigNode* at = m.rfind("tspan start", 0) == 0   ? t0
                             : m.rfind("jspan start", 0) == 0 ? j0
                             : m.rfind("jspan", 0) == 0       ? (j ? j : j0)
                                                              : (t ? t : t0);
      const std::string key = at == t0 ? "t0" : at == t ? "t" : at == j0 ? "j0" : "j";
      fail(at ? at->pos : h.pos, "horizon" + (at ? "." + key : std::string()) + ": " + m);
    }
    a.tspan = exact_text(hz.t0) + "," + exact_text(hz.t);
    a.jspan = std::to_string(hz.j0) + "," + std::to_string(hz.j);
  }

  // A table of declared options (not `by_hand`), in file order: the value
  // with its declared type and choices, then the library's check of the
  // struct it belongs to, on default options holding only this value (the
  // command line's check and message for the same value).
  void read_declared(const ConfigNode& table, const std::string& table_name, RunArguments& a) const {
    for (const auto& entry : table.entries) {
      visit_run_options([&](const OptionInfo& o, const auto& field) {
        if (o.by_hand || o.table != table_name || o.key != entry.key) return;
        RunArguments alone;
        const std::string key = table_name + "." + o.key;
        field.of(a) = field.of(alone) = value_of(entry.value, key, field);
        check(entry.value, key, [&] { field.validate(alone); });
      });
    }
  }
  template <class F>
  typename F::value_type value_of(const ConfigNode& n, const std::string& key, const F& field) const {
    using T = typename F::value_type;
    if (field.is_choice()) return *field.value_of(choice(n, key, field.choice_texts()));
    if constexpr (std::is_same_v<T, double> || is_optional_number_v<T>) {
      return number(n, key);
    } else if constexpr (std::is_same_v<T, int>) {
      return static_cast<int>(integer(n, key, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    } else if constexpr (std::is_same_v<T, long>) {
      return integer(n, key);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      const long v = integer(n, key);
      if (v < 0) fail(n.pos, key + ": must be an integer >= 0, got " + std::to_string(v));
      return static_cast<std::uint64_t>(v);
    } else if constexpr (std::is_same_v<T, bool>) {
      return boolean(n, key);
    } else if constexpr (std::is_same_v<T, std::string>) {
      return string(n, key);
    } else {
      fail(n.pos, "internal: a declared option of this type must be read by hand");
    }
  }

  void read_output(const ConfigNode& o, RunArguments& a) const {
    const ConfigNode* dir = o.find("dir");
    const ConfigNode* csv = o.find("csv");
    const ConfigNode* summary = o.find("summary");
    if (dir) a.out_dir = path(*dir, "output.dir");
    if (csv) a.out_csv = path(*csv, "output.csv");
    if (summary) a.summary = path(*summary, "output.summary");
    if (dir) {
      // The folder is created just before the run; here only what can
      // already be known to fail.
      std::error_code ec;
      if (std::filesystem::exists(a.out_dir, ec) && !std::filesystem::is_directory(a.out_dir, ec)) {
        fail(dir->pos, "output.dir: '" + a.out_dir + "' exists and is not a directory");
      }
    } else {
      // check_writable's message starts with the key it is given.
      if (csv) located(*csv, [&] { check_writable("output.csv", a.out_csv); });
      if (summary) located(*summary, [&] { check_writable("output.summary", a.summary); });
    }
    if (const auto* v = o.find("settle_threshold")) {
      a.settle_threshold = number(*v, "output.settle_threshold");
      if (!(a.settle_threshold > 0.0) || !std::isfinite(a.settle_threshold)) {
        fail(v->pos, "output.settle_threshold: settle_threshold = " + exact_text(a.settle_threshold) +
                         " is invalid: must be a finite number > 0");
      }
    }
  }

  const std::string& file_;
  std::unique_ptr<hybrid::RunnableModel> model_;  // the file's model, with the file's parameters
};

}  // namespace

ConfigFormat config_format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".toml") return ConfigFormat::toml;
  if (ext == ".json") return ConfigFormat::json;
  throw hybrid::InvalidArgument("--config: '" + path + "' must end in .toml or .json (the extension says the format)");
}

RunArguments parse_run_config(std::string_view text, ConfigFormat format, const std::string& file) {
  const ConfigNode root =
      format == ConfigFormat::toml ? parse_toml_document(text, file) : parse_json_document(text, file);
  return Schema(file).read(root);
}

RunArguments load_run_config(const std::string& path, std::uint64_t max_bytes) {
  const ConfigFormat format = config_format_of(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw hybrid::InvalidArgument("--config: '" + path + "' is a directory");
  check_input_file(path, InputLimits{.max_bytes = max_bytes}, "--config: ");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw hybrid::InvalidArgument("--config: cannot open '" + path + "' for reading");
  const std::string text{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  if (f.bad()) throw hybrid::InvalidArgument("--config: cannot read '" + path + "'");
  RunArguments a = parse_run_config(text, format, path);
  a.config = path;
  return a;
}

}  // namespace hybridsim
