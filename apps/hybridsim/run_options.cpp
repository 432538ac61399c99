#include "hybridsim/run_options.hpp"

#include <optional>
#include <stdexcept>
#include <type_traits>

#include "hybrid/errors.hpp"
#include "hybridsim/run_option_schema.hpp"

namespace hybridsim {

namespace {

// One CLI11 option per declaration with a flag (run_option_schema.hpp).
// CLI11 writes a variable only when its option is given, which is what
// makes the override rule work (merge_command_line below).
struct CliBinder {
  CLI::App& run;
  RunArguments& a;

  template <class F>
  void operator()(const OptionInfo& o, const F& field) {
    using T = typename F::value_type;
    if (o.flag.empty()) return;
    T& value = field.of(a);
    if (field.is_choice()) {
      // The command line's text, checked against the declared texts, then
      // the value it stands for (CLI11 writes it only when given).
      run.add_option_function<std::string>(
             o.flag, [&value, field](const std::string& text) { value = *field.value_of(text); }, o.help)
          ->check(CLI::IsMember(field.choice_texts()));
    } else if constexpr (std::is_same_v<T, bool>) {
      run.add_flag(o.flag, value, o.help);
    } else if constexpr (std::is_same_v<T, ProgressMode>) {
      run.add_flag_function(
          o.flag,
          [&value](std::int64_t n) { value = n > 0   ? ProgressMode::always
                                             : n < 0 ? ProgressMode::never
                                                     : value; },
          o.help);
    } else if constexpr (is_optional_number_v<T>) {
      // Given: that value; not given: left unset (its own rule).
      run.add_option_function<double>(
          o.flag, [&value](double v) { value = v; }, o.help);
    } else if constexpr (std::is_enum_v<typename F::choice_type>) {
      throw std::logic_error("the option " + o.flag + " holds an enum: declare its choices");
    } else {
      CLI::Option* opt = run.add_option(o.flag, value, o.help);
      // One value per flag: `--x0 1,0 MODEL` still reads MODEL as the model.
      if (o.one_value) opt->allow_extra_args(false);
      if constexpr (std::is_same_v<T, std::uint64_t>) opt->check(non_negative());
    }
  }

  static CLI::Validator non_negative() {
    return CLI::Validator(
        [](std::string& text) {
          // CLI11 would wrap "-1" around to 2^64 - 1.
          return text.find('-') == std::string::npos ? std::string() : "must be an integer >= 0, got '" + text + "'";
        },
        "UINT");
  }
};

}  // namespace

void add_run_options(CLI::App& run, RunArguments& a) { visit_run_options(CliBinder{run, a}); }

std::vector<std::string> declared_choices(const std::string& flag) {
  std::optional<std::vector<std::string>> found;
  visit_run_options([&](const OptionInfo& o, const auto& field) {
    if (o.flag == flag && field.is_choice()) found = field.choice_texts();
  });
  if (!found) throw std::logic_error("no run option is declared as a choice " + flag);
  return *found;
}

RunArguments merge_command_line(RunArguments from_file, const std::vector<std::string>& run_args) {
  const std::vector<std::string> file_params = from_file.params;
  // Parse the same words again, this time into the file's values: only
  // the options actually given overwrite them. The first parse (in
  // hybridsim_main) has already accepted these words.
  CLI::App again{"hybridsim run"};
  add_run_options(again, from_file);
  std::vector<std::string> reversed(run_args.rbegin(), run_args.rend());
  again.parse(reversed);
  if (again.get_option("--param")->count() > 0) {
    from_file.params.insert(from_file.params.begin(), file_params.begin(), file_params.end());
  }
  return from_file;
}

}  // namespace hybridsim
