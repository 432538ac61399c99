#include "hybridsim/run_options.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "hybrid/errors.hpp"
#include "hybridsim/run_option_schema.hpp"
#include "hybridsim/strict_options.hpp"

namespace hybridsim {

namespace {

// One CLI11 option per declaration with a flag (run_option_schema.hpp),
// each value read by the one parser (strict_options.hpp), given at most
// once (--param and --x0 are lists). CLI11 writes a variable only when its
// option is given, which is what makes the override rule work
// (merge_command_line below).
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
      add_boolean_flag(run, o.flag, value, o.help);
    } else if constexpr (std::is_same_v<T, ProgressMode>) {
      add_progress_flag(o, value);
    } else if constexpr (is_optional_number_v<T>) {
      // Given: that value; not given: left unset (its own rule).
      run.add_option_function<std::string>(
             o.flag, [&value, flag = o.flag](const std::string& text) { value = option_number(text, flag, true); },
             o.help)
          ->type_name("FLOAT")
          ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
    } else if constexpr (std::is_enum_v<typename F::choice_type>) {
      throw std::logic_error("the option " + o.flag + " holds an enum: declare its choices");
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      if (o.flag == "--param") {
        // NAME=VALUE with each name once, refused as soon as the words are read.
        run.add_option_function<std::vector<std::string>>(
               o.flag,
               [&value, flag = o.flag](const std::vector<std::string>& texts) {
                 parameter_assignments(texts, flag);
                 value = texts;
               },
               o.help)
            ->type_name("TEXT");
        return;
      }
      CLI::Option* opt = run.add_option(o.flag, value, o.help);
      // One value per flag: `--x0 1,0 MODEL` still reads MODEL as the model.
      if (o.one_value) opt->allow_extra_args(false);
    } else if constexpr (std::is_same_v<T, std::string>) {
      // Texts: the model, the spans (parsed later, with the model) and the
      // paths, whose empty name is refused here.
      if (o.flag == "model" || o.flag == "--tspan" || o.flag == "--jspan") {
        add_value_option(run, o.flag, value, o.help);
      } else {
        add_path_option(run, o.flag, value, o.help);
      }
    } else {
      add_value_option(run, o.flag, value, o.help, F::checked_by_library);
    }
  }

  // --progress / --no-progress: one flag of two names (CLI11 sums their
  // counts: +1, −1). No value (`--progress=abc` would reach std::stoll)
  // and no repetition: `--progress --no-progress` has no meaning.
  void add_progress_flag(const OptionInfo& o, ProgressMode& value) {
    run.add_flag_function(
           o.flag,
           [&value](std::int64_t n) { value = n > 0   ? ProgressMode::always
                                              : n < 0 ? ProgressMode::never
                                                      : value; },
           o.help)
        ->disable_flag_override()
        ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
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
    // The file's parameters that the command line does not name, then the
    // command line's: every name once (configured_model refuses a repeat).
    std::vector<std::string> kept;
    const auto named = parameter_assignments(from_file.params, "--param");
    for (const auto& assignment : parameter_assignments(file_params, "--param")) {
      // (Not a structured binding: clang 14, the fuzz build's compiler,
      // cannot capture one in a lambda.)
      const std::string& name = assignment.first;
      const bool overridden = std::any_of(named.begin(), named.end(), [&](const auto& n) { return n.first == name; });
      if (!overridden) kept.push_back(name + "=" + assignment.second);
    }
    from_file.params.insert(from_file.params.begin(), kept.begin(), kept.end());
  }
  return from_file;
}

}  // namespace hybridsim
